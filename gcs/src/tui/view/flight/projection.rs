//! From the wire's local NED to the flight view's two canvases, and the canvas bounds that show
//! every point at one scale on both axes.
//!
//! | canvas | right (x) | up (y) |
//! |---|---|---|
//! | top-down XY | east = NED y | north = NED x |
//! | side XZ | north = NED x | up = −NED z |
//!
//! A terminal cell is about twice as tall as it is wide, so equal scales need
//! `span_x / span_y = cols / (2 · rows)`; [`fit`] widens the narrower span to that ratio, so a
//! circle flown looks round.

/// Smallest span a canvas shows [m], so a vehicle at rest is not magnified to its noise.
pub const MIN_SPAN_M: f64 = 2.0;
/// Room around the points, as a fraction of their span.
pub const MARGIN: f64 = 0.08;

/// One of the flight view's canvases (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Projection {
    /// Seen from above: east right, north up.
    TopDown,
    /// Seen from the east: north right, up up.
    Side,
}

impl Projection {
    /// The canvas coordinates (right, up) [m] of a local NED position [m].
    pub fn project(self, ned_m: [f32; 3]) -> (f64, f64) {
        let [n, e, d] = ned_m.map(f64::from);
        match self {
            Projection::TopDown => (e, n),
            Projection::Side => (n, -d),
        }
    }

    /// The canvas's title, naming its axes and their directions.
    pub fn title(self) -> &'static str {
        match self {
            Projection::TopDown => "top XY: east →, north ↑",
            Projection::Side => "side XZ: north →, up ↑",
        }
    }

    /// The title for a narrow canvas.
    pub fn short_title(self) -> &'static str {
        match self {
            Projection::TopDown => "XY: E→ N↑",
            Projection::Side => "XZ: N→ U↑",
        }
    }

    /// The letters of its axes (right, up).
    pub fn axes(self) -> (&'static str, &'static str) {
        match self {
            Projection::TopDown => ("E", "N"),
            Projection::Side => ("N", "U"),
        }
    }
}

/// The smallest box around some canvas points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extent {
    /// Lower-left corner.
    pub min: (f64, f64),
    /// Upper-right corner.
    pub max: (f64, f64),
}

impl Extent {
    /// The box of one point.
    pub fn of(p: (f64, f64)) -> Self {
        Self { min: p, max: p }
    }

    /// Grows to take in `p` (non-finite points are left out).
    pub fn include(&mut self, p: (f64, f64)) {
        if p.0.is_finite() && p.1.is_finite() {
            self.min = (self.min.0.min(p.0), self.min.1.min(p.1));
            self.max = (self.max.0.max(p.0), self.max.1.max(p.1));
        }
    }
}

/// Grows `extent` to take in every finite point of `points`.
pub fn extend(extent: &mut Option<Extent>, points: impl IntoIterator<Item = (f64, f64)>) {
    for p in points {
        if !(p.0.is_finite() && p.1.is_finite()) {
            continue;
        }
        match extent {
            Some(e) => e.include(p),
            None => *extent = Some(Extent::of(p)),
        }
    }
}

/// Canvas bounds (`x_bounds`, `y_bounds`) for a canvas of `cols` × `rows` cells that show all of
/// `extent` with a margin, at least [`MIN_SPAN_M`] across, at equal scales (module docs).
pub fn fit(extent: Option<Extent>, cols: u16, rows: u16) -> ([f64; 2], [f64; 2]) {
    let e = extent.unwrap_or(Extent::of((0.0, 0.0)));
    let centre = ((e.min.0 + e.max.0) / 2.0, (e.min.1 + e.max.1) / 2.0);
    let half = |lo: f64, hi: f64| ((hi - lo) * (1.0 + 2.0 * MARGIN)).max(MIN_SPAN_M) / 2.0;
    let (mut hx, mut hy) = (half(e.min.0, e.max.0), half(e.min.1, e.max.1));
    let ratio = f64::from(cols.max(1)) / (2.0 * f64::from(rows.max(1)));
    if hx / hy < ratio {
        hx = hy * ratio;
    } else {
        hy = hx / ratio;
    }
    ([centre.0 - hx, centre.0 + hx], [centre.1 - hy, centre.1 + hy])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn north_is_up_from_above_and_up_is_up_from_the_side() {
        // 1 m north, 2 m east, 3 m up (z = −3 down).
        let p = [1.0, 2.0, -3.0];
        assert_eq!(Projection::TopDown.project(p), (2.0, 1.0));
        assert_eq!(Projection::Side.project(p), (1.0, 3.0));
    }

    #[test]
    fn the_bounds_hold_every_point_at_equal_scales() {
        let mut e = None;
        extend(&mut e, [(-3.0, 1.0), (5.0, 2.0), (0.0, f64::NAN)]);
        for (cols, rows) in [(60, 20), (20, 30), (1, 1)] {
            let ([x0, x1], [y0, y1]) = fit(e, cols, rows);
            assert!(x0 < -3.0 && x1 > 5.0 && y0 < 1.0 && y1 > 2.0);
            // Metres per column equal metres per half row.
            let per_col = (x1 - x0) / f64::from(cols);
            let per_half_row = (y1 - y0) / (2.0 * f64::from(rows));
            assert!((per_col - per_half_row).abs() < 1e-9, "{cols}x{rows}: {per_col} vs {per_half_row}");
        }
        let ([x0, x1], [y0, y1]) = fit(None, 40, 10);
        assert!(x1 - x0 >= MIN_SPAN_M && y1 - y0 >= MIN_SPAN_M && x0 < 0.0 && y0 < 0.0);
    }
}
