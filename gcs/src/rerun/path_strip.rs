//! A path as a line strip: samples thinned to [`MIN_SPACING_M`], at most [`MAX_POINTS`] kept (the
//! newest), each segment coloured by the speed at its end.
//!
//! The colour runs blue → green → red over `[0, max]`, `max` the fastest sample kept (at least
//! [`MIN_FULL_SCALE_MPS`], so hovering is not all red).

use std::collections::VecDeque;

/// A sample closer than this to the last one kept is left out [m].
pub const MIN_SPACING_M: f32 = 0.02;
/// Samples kept; beyond it the oldest go (a long live session stays bounded).
pub const MAX_POINTS: usize = 20_000;
/// The colour scale's top is at least this [m/s].
pub const MIN_FULL_SCALE_MPS: f32 = 1.0;

/// The samples of one path (module docs).
#[derive(Clone, Debug, Default)]
pub struct PathStrip {
    /// Position in `world` (ENU) [m] and speed [m/s].
    points: VecDeque<([f32; 3], f32)>,
}

impl PathStrip {
    /// Adds a sample; `false` when it was left out (too close, or not finite).
    pub fn push(&mut self, p_enu_m: [f32; 3], speed_mps: f32) -> bool {
        if !p_enu_m.iter().all(|x| x.is_finite()) {
            return false;
        }
        if let Some((last, _)) = self.points.back() {
            let d2: f32 = (0..3).map(|i| (p_enu_m[i] - last[i]).powi(2)).sum();
            if d2 < MIN_SPACING_M * MIN_SPACING_M {
                return false;
            }
        }
        if self.points.len() == MAX_POINTS {
            self.points.pop_front();
        }
        let speed = if speed_mps.is_finite() { speed_mps.max(0.0) } else { 0.0 };
        self.points.push_back((p_enu_m, speed));
        true
    }

    /// Samples kept.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether no sample is kept.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The points, oldest first.
    pub fn points(&self) -> Vec<[f32; 3]> {
        self.points.iter().map(|(p, _)| *p).collect()
    }

    /// The segments between consecutive points, and each one's colour `[r, g, b]`.
    pub fn coloured_segments(&self) -> (Vec<[[f32; 3]; 2]>, Vec<[u8; 3]>) {
        let full = self.points.iter().map(|(_, v)| *v).fold(MIN_FULL_SCALE_MPS, f32::max);
        let pairs = self.points.iter().zip(self.points.iter().skip(1));
        pairs.map(|((a, _), (b, v))| ([*a, *b], speed_colour(*v / full))).unzip()
    }
}

/// Blue (0) → green (0.5) → red (1); `x` is clamped to `[0, 1]`.
pub fn speed_colour(x: f32) -> [u8; 3] {
    let x = if x.is_finite() { x.clamp(0.0, 1.0) } else { 0.0 };
    let c = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    if x < 0.5 { [0, c(2.0 * x), c(1.0 - 2.0 * x)] } else { [c(2.0 * x - 1.0), c(2.0 - 2.0 * x), 0] }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn close_and_non_finite_samples_are_left_out() {
        let mut s = PathStrip::default();
        assert!(s.push([0.0, 0.0, 1.0], 0.0));
        assert!(!s.push([0.01, 0.0, 1.0], 0.0), "1 cm from the last");
        assert!(!s.push([f32::NAN, 0.0, 1.0], 0.0));
        assert!(s.push([0.03, 0.0, 1.0], 2.0));
        assert_eq!(s.points(), [[0.0, 0.0, 1.0], [0.03, 0.0, 1.0]]);
    }

    #[test]
    fn segments_are_coloured_by_the_speed_at_their_end_over_the_fastest() {
        let mut s = PathStrip::default();
        for (i, v) in [0.0, 4.0, 2.0, 0.0].into_iter().enumerate() {
            s.push([i as f32, 0.0, 0.0], v);
        }
        let (segments, colours) = s.coloured_segments();
        assert_eq!(segments.len(), 3);
        assert_eq!(segments[1], [[1.0, 0.0, 0.0], [2.0, 0.0, 0.0]]);
        assert_eq!(colours, [[255, 0, 0], [0, 255, 0], [0, 0, 255]]);
    }

    #[test]
    fn the_oldest_samples_go_past_the_bound() {
        let mut s = PathStrip::default();
        for i in 0..MAX_POINTS + 10 {
            s.push([i as f32, 0.0, 0.0], 1.0);
        }
        assert_eq!(s.len(), MAX_POINTS);
        assert_eq!(s.points()[0], [10.0, 0.0, 0.0]);
    }
}
