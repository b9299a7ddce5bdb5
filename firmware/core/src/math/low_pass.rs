//! A first-order low-pass filter on 3-vectors.

use nalgebra::Vector3;

/// Discrete first-order low-pass: `y ← y + α (x − y)`, with `α = dt / (dt + 1/(2π f_c))`.
///
/// The first sample initialises the output (no start-up transient). A non-finite input is refused
/// and leaves the state unchanged; [`update`](Self::update) then returns `false`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct LowPass3 {
    cutoff_hz: f32,
    y: Vector3<f32>,
    primed: bool,
}

impl LowPass3 {
    /// A filter with cut-off `cutoff_hz` (≤ 0 or non-finite passes the input through).
    pub fn new(cutoff_hz: f32) -> Self {
        Self { cutoff_hz, y: Vector3::zeros(), primed: false }
    }
    /// Feeds one sample taken `dt_s` after the previous one. Returns `false` if `x` was refused.
    pub fn update(&mut self, x: &Vector3<f32>, dt_s: f32) -> bool {
        if !x.iter().all(|c| c.is_finite()) {
            return false;
        }
        if !self.primed || self.cutoff_hz.is_nan() || self.cutoff_hz <= 0.0 || dt_s.is_nan() || dt_s <= 0.0 {
            self.y = *x;
            self.primed = true;
            return true;
        }
        let rc = 1.0 / (2.0 * core::f32::consts::PI * self.cutoff_hz);
        let alpha = dt_s / (dt_s + rc);
        self.y += (x - self.y) * alpha;
        true
    }
    /// The filtered value.
    pub fn output(&self) -> Vector3<f32> {
        self.y
    }
    /// Forgets the state; the next sample re-initialises it.
    pub fn reset(&mut self) {
        self.primed = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_reaches_63_percent_after_one_time_constant() {
        let mut f = LowPass3::new(10.0);
        f.update(&Vector3::zeros(), 1e-3);
        let tau = 1.0 / (2.0 * core::f32::consts::PI * 10.0);
        let n = (tau / 1e-3).round() as usize;
        for _ in 0..n {
            f.update(&Vector3::new(1.0, 1.0, 1.0), 1e-3);
        }
        assert!((f.output().x - 0.632).abs() < 0.02, "{}", f.output().x);
    }

    #[test]
    fn non_finite_input_is_refused() {
        let mut f = LowPass3::new(10.0);
        f.update(&Vector3::new(1.0, 2.0, 3.0), 1e-3);
        assert!(!f.update(&Vector3::new(f32::NAN, 0.0, 0.0), 1e-3));
        assert_eq!(f.output(), Vector3::new(1.0, 2.0, 3.0));
    }
}
