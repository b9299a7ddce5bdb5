//! Speed → colour: the viridis map (perceptually uniform, readable in grey and by colour-blind
//! readers), linearly interpolated between nine of its published samples.

use plotters::style::RGBColor;

/// Viridis at 0, 1/8, …, 1.
const VIRIDIS: [(u8, u8, u8); 9] = [
    (0x44, 0x01, 0x54),
    (0x48, 0x28, 0x78),
    (0x3e, 0x49, 0x89),
    (0x31, 0x68, 0x8e),
    (0x26, 0x82, 0x8e),
    (0x1f, 0x9e, 0x89),
    (0x35, 0xb7, 0x79),
    (0x6e, 0xce, 0x58),
    (0xfd, 0xe7, 0x25),
];

/// A linear map of `[lo, hi]` onto viridis; values outside are clamped to its ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColourMap {
    /// The value drawn as the map's first colour.
    pub lo: f64,
    /// The value drawn as its last.
    pub hi: f64,
}

impl ColourMap {
    /// The map of `[lo, hi]`; an empty or reversed range draws everything as the first colour.
    pub fn new(lo: f64, hi: f64) -> Self {
        Self { lo, hi }
    }

    /// Where `v` falls, `(v − lo) / (hi − lo)` clamped to `[0, 1]` (0 for an empty range or NaN).
    pub fn fraction(&self, v: f64) -> f64 {
        let span = self.hi - self.lo;
        if span.is_nan() || span <= 0.0 || !v.is_finite() {
            return 0.0;
        }
        ((v - self.lo) / span).clamp(0.0, 1.0)
    }

    /// The colour of `v`.
    pub fn colour(&self, v: f64) -> RGBColor {
        at_fraction(self.fraction(v))
    }
}

/// Viridis at `f` in `[0, 1]`.
pub fn at_fraction(f: f64) -> RGBColor {
    let x = f.clamp(0.0, 1.0) * (VIRIDIS.len() - 1) as f64;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let t = x - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    let mix = |p: u8, q: u8| (f64::from(p) + t * (f64::from(q) - f64::from(p))).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_middle_and_clamping() {
        let m = ColourMap::new(0.0, 10.0);
        assert_eq!(m.colour(0.0), RGBColor(0x44, 0x01, 0x54));
        assert_eq!(m.colour(10.0), RGBColor(0xfd, 0xe7, 0x25));
        assert_eq!(m.colour(5.0), RGBColor(0x26, 0x82, 0x8e));
        assert_eq!(m.colour(-3.0), m.colour(0.0));
        assert_eq!(m.colour(99.0), m.colour(10.0));
        assert_eq!(m.colour(f64::NAN), m.colour(0.0));
        assert_eq!(ColourMap::new(2.0, 2.0).colour(7.0), m.colour(0.0), "an empty range");
        // Halfway between two samples is their mean.
        let c = at_fraction(1.0 / 16.0);
        assert_eq!(c, RGBColor(0x46, 0x15, 0x66));
    }
}
