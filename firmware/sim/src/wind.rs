//! Wind: a constant mean plus first-order Gauss–Markov gusts, in the world frame (ENU) [m/s].
//!
//! Each gust component `g` follows `ġ = −g/T + σ·√(2/T)·η` (η white, unit intensity): stationary
//! standard deviation `σ`, correlation time `T`. It is advanced with the exact discretisation over the
//! physics step `h`:
//!
//! ```text
//! g[k+1] = φ·g[k] + σ·√(1 − φ²)·n[k],   φ = e^{−h/T},   n ~ N(0, 1)
//! ```
//!
//! and starts from a draw of its stationary distribution. Off by default (mean and σ zero).

use crate::noise::{NoiseSource, NoiseStream};
use nalgebra::Vector3;

/// Wind settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindConfig {
    /// Mean wind velocity, world ENU [m/s].
    pub mean_mps: Vector3<f64>,
    /// Stationary 1-σ of the gusts per world axis [m/s]; zero disables gusts.
    pub gust_std_mps: Vector3<f64>,
    /// Gust correlation time `T` [s].
    pub gust_time_constant_s: f64,
}

impl Default for WindConfig {
    fn default() -> Self {
        Self { mean_mps: Vector3::zeros(), gust_std_mps: Vector3::zeros(), gust_time_constant_s: 2.0 }
    }
}

/// The wind process.
#[derive(Clone, Debug)]
pub struct WindModel {
    mean_mps: Vector3<f64>,
    gust_mps: Vector3<f64>,
    phi: f64,
    drive_std_mps: Vector3<f64>,
    gusty: bool,
    noise: NoiseStream,
}

impl WindModel {
    /// The wind of `config`, advanced in steps of `dt_s`, with the wind stream of `seed`.
    pub fn new(config: &WindConfig, dt_s: f64, seed: u64) -> Self {
        let mut noise = NoiseStream::new(seed, NoiseSource::Wind);
        let gusty = config.gust_std_mps.iter().any(|s| *s > 0.0) && config.gust_time_constant_s > 0.0;
        let phi = if gusty { (-dt_s / config.gust_time_constant_s).exp() } else { 0.0 };
        let gust_mps = if gusty { noise.gaussian3(&config.gust_std_mps) } else { Vector3::zeros() };
        Self {
            mean_mps: config.mean_mps,
            gust_mps,
            phi,
            drive_std_mps: config.gust_std_mps * (1.0 - phi * phi).sqrt(),
            gusty,
            noise,
        }
    }

    /// Advances the gusts by one physics step.
    pub fn advance(&mut self) {
        if self.gusty {
            self.gust_mps = self.gust_mps * self.phi + self.noise.gaussian3(&self.drive_std_mps);
        }
    }

    /// Current wind velocity, world [m/s].
    pub fn velocity_mps(&self) -> Vector3<f64> {
        self.mean_mps + self.gust_mps
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn off_by_default_and_constant_without_gusts() {
        let mut w = WindModel::new(&WindConfig::default(), 1e-3, 1);
        w.advance();
        assert_eq!(w.velocity_mps(), Vector3::zeros());
        let cfg = WindConfig { mean_mps: Vector3::new(2.0, -1.0, 0.0), ..Default::default() };
        let mut w = WindModel::new(&cfg, 1e-3, 1);
        w.advance();
        assert_eq!(w.velocity_mps(), cfg.mean_mps);
    }

    #[test]
    fn gusts_have_the_configured_spread() {
        let cfg = WindConfig {
            gust_std_mps: Vector3::new(1.5, 1.5, 0.5),
            gust_time_constant_s: 0.05,
            ..Default::default()
        };
        let mut w = WindModel::new(&cfg, 1e-3, 3);
        let n = 200_000;
        let mut sum_sq = Vector3::zeros();
        for _ in 0..n {
            w.advance();
            sum_sq += w.velocity_mps().component_mul(&w.velocity_mps());
        }
        let std = (sum_sq / n as f64).map(f64::sqrt);
        for (got, want) in std.iter().zip(cfg.gust_std_mps.iter()) {
            assert!((got / want - 1.0).abs() < 0.1, "gust std {got} vs {want}");
        }
    }
}
