//! RTK GNSS, already in the local ENU frame (= the simulator's world): position and velocity of the
//! body origin with white noise and a fixed latency.
//!
//! ```text
//! p̂ = p + n_p,   n_p ~ N(0, σ_p²)     v̂ = v + n_v,   n_v ~ N(0, σ_v²)   per world axis
//! ```
//!
//! Produces an [`Odometry`] with `source = Gnss`, `velocity_mps = Some`, `attitude = None`, stamped
//! with the sample time.

use super::channel::SensorModel;
use super::timing::SensorTiming;
use crate::noise::{NoiseSource, NoiseStream};
use crate::truth::{Truth, vec3_f32};
use cyb_core::types::{Odometry, OdometrySource};

/// GNSS settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GnssConfig {
    /// Rate and latency (default 10 Hz, 50 ms; disabled in [`SensorsConfig::default`](super::SensorsConfig)).
    pub timing: SensorTiming,
    /// Position 1-σ per axis [m] (default 2 cm).
    pub position_std_m: f64,
    /// Velocity 1-σ per axis [m/s] (default 5 cm/s).
    pub velocity_std_mps: f64,
}

impl Default for GnssConfig {
    fn default() -> Self {
        Self { timing: SensorTiming::new(10.0, 0.05), position_std_m: 0.02, velocity_std_mps: 0.05 }
    }
}

/// The GNSS model.
#[derive(Clone, Debug)]
pub struct Gnss {
    config: GnssConfig,
    noise: NoiseStream,
}

impl Gnss {
    /// GNSS with the GNSS stream of `seed`.
    pub fn new(config: &GnssConfig, seed: u64) -> Self {
        Self { config: *config, noise: NoiseStream::new(seed, NoiseSource::Gnss) }
    }
}

impl SensorModel for Gnss {
    type Sample = Odometry;

    fn measure(&mut self, truth: &Truth) -> Odometry {
        let c = &self.config;
        let p = truth.position_m + self.noise.gaussian3_iso(c.position_std_m);
        let v = truth.velocity_mps + self.noise.gaussian3_iso(c.velocity_std_mps);
        Odometry {
            time: truth.time,
            source: OdometrySource::Gnss,
            position_m: vec3_f32(&p),
            position_std_m: c.position_std_m as f32,
            attitude: None,
            attitude_std_rad: 0.0,
            velocity_mps: Some(vec3_f32(&v)),
            velocity_std_mps: c.velocity_std_mps as f32,
        }
    }
}
