//! Barometer: pressure altitude above the power-on reference, with white noise and a drifting bias.
//!
//! ```text
//! h = (z − z₀) + b + n,   n ~ N(0, σ²),   b[k+1] = b[k] + N(0, (K·√Δt)²)
//! ```
//!
//! `z` is the world (ENU, up) height of the body origin, `z₀` its value at start-up, `Δt` the sample
//! period and `K` the drift density.

use super::channel::SensorModel;
use super::timing::SensorTiming;
use crate::noise::{NoiseSource, NoiseStream};
use crate::truth::Truth;
use cyb_core::types::BaroSample;

/// Barometer settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaroConfig {
    /// Rate and latency (default 50 Hz, 10 ms).
    pub timing: SensorTiming,
    /// White-noise 1-σ per sample [m].
    pub noise_std_m: f64,
    /// Bias drift density `K` [m/√s].
    pub drift_density_m_rts: f64,
}

impl Default for BaroConfig {
    fn default() -> Self {
        Self { timing: SensorTiming::new(50.0, 0.01), noise_std_m: 0.1, drift_density_m_rts: 0.01 }
    }
}

/// The barometer model and its drift state.
#[derive(Clone, Debug)]
pub struct Baro {
    reference_altitude_m: f64,
    noise_std_m: f64,
    drift_std_m: f64,
    bias_m: f64,
    noise: NoiseStream,
}

impl Baro {
    /// A barometer sampled every `period_s` that reads zero at `reference_altitude_m`.
    pub fn new(config: &BaroConfig, period_s: f64, reference_altitude_m: f64, seed: u64) -> Self {
        Self {
            reference_altitude_m,
            noise_std_m: config.noise_std_m,
            drift_std_m: config.drift_density_m_rts * period_s.sqrt(),
            bias_m: 0.0,
            noise: NoiseStream::new(seed, NoiseSource::Baro),
        }
    }

    /// Current bias [m].
    pub fn bias_m(&self) -> f64 {
        self.bias_m
    }
}

impl SensorModel for Baro {
    type Sample = BaroSample;

    fn measure(&mut self, truth: &Truth) -> BaroSample {
        let h = truth.position_m.z - self.reference_altitude_m
            + self.bias_m
            + self.noise.gaussian(self.noise_std_m);
        self.bias_m += self.noise.gaussian(self.drift_std_m);
        BaroSample { time: truth.time, altitude_m: h as f32 }
    }
}
