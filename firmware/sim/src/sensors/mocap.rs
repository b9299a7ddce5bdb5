//! Motion capture: position and attitude of the body, with small noise and a fixed latency.
//!
//! ```text
//! p̂ = p + n_p,        n_p ~ N(0, σ_p²) per world axis   [m]
//! q̂ = q ⊗ exp(δθ),    δθ ~ N(0, σ_θ²) per body axis      [rad]
//! ```
//!
//! Produces an [`Odometry`] with `source = MoCap`, `attitude = Some`, `velocity_mps = None`, stamped
//! with the sample time.

use super::channel::SensorModel;
use super::timing::SensorTiming;
use crate::noise::{NoiseSource, NoiseStream};
use crate::truth::{Truth, attitude_f32, vec3_f32};
use cyb_core::types::{Odometry, OdometrySource};
use nalgebra::UnitQuaternion;

/// MoCap settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MoCapConfig {
    /// Rate and latency (default 200 Hz, 5 ms).
    pub timing: SensorTiming,
    /// Position 1-σ per axis [m] (default 1 mm).
    pub position_std_m: f64,
    /// Attitude 1-σ per axis [rad] (default 0.5°).
    pub attitude_std_rad: f64,
}

impl Default for MoCapConfig {
    fn default() -> Self {
        Self {
            timing: SensorTiming::new(200.0, 0.005),
            position_std_m: 0.001,
            attitude_std_rad: 0.5f64.to_radians(),
        }
    }
}

/// The MoCap model.
#[derive(Clone, Debug)]
pub struct MoCap {
    config: MoCapConfig,
    noise: NoiseStream,
}

impl MoCap {
    /// MoCap with the MoCap stream of `seed`.
    pub fn new(config: &MoCapConfig, seed: u64) -> Self {
        Self { config: *config, noise: NoiseStream::new(seed, NoiseSource::MoCap) }
    }
}

impl SensorModel for MoCap {
    type Sample = Odometry;

    fn measure(&mut self, truth: &Truth) -> Odometry {
        let c = &self.config;
        let p = truth.position_m + self.noise.gaussian3_iso(c.position_std_m);
        let dtheta = self.noise.gaussian3_iso(c.attitude_std_rad);
        let q = truth.attitude * UnitQuaternion::from_scaled_axis(dtheta);
        Odometry {
            time: truth.time,
            source: OdometrySource::MoCap,
            position_m: vec3_f32(&p),
            position_std_m: c.position_std_m as f32,
            attitude: Some(attitude_f32(&q)),
            attitude_std_rad: c.attitude_std_rad as f32,
            velocity_mps: None,
            velocity_std_mps: 0.0,
        }
    }
}
