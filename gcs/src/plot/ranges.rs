//! Axis ranges: the data's extent with a margin, and the equal-aspect ranges of a path panel
//! (one metre is as many pixels across as up).

use std::ops::Range;

/// The extent of `values` (finite ones), `None` without any.
pub fn extent(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| Some(acc.map_or((v, v), |(lo, hi): (f64, f64)| (lo.min(v), hi.max(v)))))
}

/// `[lo, hi]` widened by `margin` of its span on each side; an empty span becomes ±`min_half`.
pub fn padded((lo, hi): (f64, f64), margin: f64, min_half: f64) -> Range<f64> {
    let span = hi - lo;
    if span <= 0.0 {
        return (lo - min_half)..(hi + min_half);
    }
    (lo - margin * span)..(hi + margin * span)
}

/// Ranges for `x` and `y` extents on a plotting area of `width_px` × `height_px` such that a
/// unit is as long across as up: the scale `s = max(Δx / w, Δy / h)·(1 + 2·margin)` [units per
/// pixel], each range centred on its data and `s·w` (resp. `s·h`) long. A zero extent in both
/// gets `min_span`.
pub fn equal_aspect(
    x: (f64, f64),
    y: (f64, f64),
    width_px: u32,
    height_px: u32,
    margin: f64,
    min_span: f64,
) -> (Range<f64>, Range<f64>) {
    let (w, h) = (f64::from(width_px.max(1)), f64::from(height_px.max(1)));
    let s = ((x.1 - x.0) / w).max((y.1 - y.0) / h).max(min_span / w.min(h)) * (1.0 + 2.0 * margin);
    let centred = |(lo, hi): (f64, f64), px: f64| {
        let c = 0.5 * (lo + hi);
        (c - 0.5 * s * px)..(c + 0.5 * s * px)
    };
    (centred(x, w), centred(y, h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_aspect_keeps_the_data_and_one_scale() {
        let (rx, ry) = equal_aspect((0.0, 10.0), (-1.0, 1.0), 400, 200, 0.05, 1.0);
        let (sx, sy) = ((rx.end - rx.start) / 400.0, (ry.end - ry.start) / 200.0);
        assert!((sx - sy).abs() < 1e-12, "{sx} {sy}");
        assert!(rx.start < 0.0 && rx.end > 10.0 && ry.start < -1.0 && ry.end > 1.0);
        assert!(((rx.start + rx.end) / 2.0 - 5.0).abs() < 1e-12);
        // Tall data on a wide area: y sets the scale.
        let (rx, ry) = equal_aspect((0.0, 1.0), (0.0, 8.0), 400, 200, 0.0, 0.1);
        assert!((ry.end - ry.start - 8.0).abs() < 1e-12 && (rx.end - rx.start - 16.0).abs() < 1e-12);
        // A single point gets the minimum span.
        let (rx, _) = equal_aspect((3.0, 3.0), (3.0, 3.0), 100, 100, 0.0, 2.0);
        assert!((rx.end - rx.start - 2.0).abs() < 1e-12);
    }

    #[test]
    fn extent_and_padding() {
        assert_eq!(extent([3.0, f64::NAN, -1.0, 2.0]), Some((-1.0, 3.0)));
        assert_eq!(extent([f64::NAN]), None);
        assert_eq!(padded((0.0, 10.0), 0.1, 1.0), -1.0..11.0);
        assert_eq!(padded((2.0, 2.0), 0.1, 0.5), 1.5..2.5);
    }
}
