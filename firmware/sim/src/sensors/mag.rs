//! Magnetometer: a fixed world field seen in body axes, plus a hard-iron offset and white noise.
//!
//! ```text
//! m = qᵀ·B_world + b_hard + n,   n ~ N(0, σ²) per axis   [gauss]
//! ```

use super::channel::SensorModel;
use super::timing::SensorTiming;
use crate::noise::{NoiseSource, NoiseStream};
use crate::truth::{Truth, vec3_f32};
use cyb_core::types::MagSample;
use nalgebra::Vector3;

/// Magnetometer settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MagConfig {
    /// Rate and latency (default 50 Hz, no latency).
    pub timing: SensorTiming,
    /// Earth field, world ENU [gauss] (default: mid-latitude Europe, 0.21 G north, 0.43 G down).
    pub field_world_gauss: Vector3<f64>,
    /// Constant offset in body axes [gauss].
    pub hard_iron_gauss: Vector3<f64>,
    /// White-noise 1-σ per axis [gauss].
    pub noise_std_gauss: f64,
}

impl Default for MagConfig {
    fn default() -> Self {
        Self {
            timing: SensorTiming::new(50.0, 0.0),
            field_world_gauss: Vector3::new(0.0, 0.21, -0.43),
            hard_iron_gauss: Vector3::zeros(),
            noise_std_gauss: 0.005,
        }
    }
}

/// The magnetometer model.
#[derive(Clone, Debug)]
pub struct Mag {
    config: MagConfig,
    noise: NoiseStream,
}

impl Mag {
    /// A magnetometer with the mag stream of `seed`.
    pub fn new(config: &MagConfig, seed: u64) -> Self {
        Self { config: *config, noise: NoiseStream::new(seed, NoiseSource::Mag) }
    }
}

impl SensorModel for Mag {
    type Sample = MagSample;

    fn measure(&mut self, truth: &Truth) -> MagSample {
        let c = &self.config;
        let m = truth.attitude.inverse_transform_vector(&c.field_world_gauss)
            + c.hard_iron_gauss
            + self.noise.gaussian3_iso(c.noise_std_gauss);
        MagSample { time: truth.time, field_gauss: vec3_f32(&m) }
    }
}
