//! ESC rotor-speed telemetry: mechanical speed → eRPM, quantised, → mechanical speed again.
//!
//! ```text
//! e   = ω · 60/(2π) · p + n,       n ~ N(0, σ_e²)     [eRPM], p = pole pairs
//! e_q = round(e / Δe) · Δe                            (Δe = quantisation step; 0 = none)
//! ω̂   = max(e_q, 0) · 2π/(60·p)                       [rad/s]
//! ```

use super::channel::SensorModel;
use super::timing::SensorTiming;
use crate::noise::{NoiseSource, NoiseStream};
use crate::truth::Truth;
use cyb_core::types::{MAX_ROTORS, RotorFeedback};
use std::f64::consts::TAU;

/// eRPM telemetry settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErpmConfig {
    /// Rate and latency (default 1 kHz, 1 ms).
    pub timing: SensorTiming,
    /// Motor pole pairs (eRPM = RPM · pole pairs); default 7 (14 poles).
    pub pole_pairs: u32,
    /// Quantisation step of the reported eRPM (default 100).
    pub quantisation_erpm: f64,
    /// White-noise 1-σ on the eRPM before quantisation (default 0).
    pub noise_std_erpm: f64,
}

impl Default for ErpmConfig {
    fn default() -> Self {
        Self {
            timing: SensorTiming::new(1000.0, 0.001),
            pole_pairs: 7,
            quantisation_erpm: 100.0,
            noise_std_erpm: 0.0,
        }
    }
}

/// The telemetry model.
#[derive(Clone, Debug)]
pub struct Erpm {
    erpm_per_radps: f64,
    quantisation_erpm: f64,
    noise_std_erpm: f64,
    noise: NoiseStream,
}

impl Erpm {
    /// Telemetry with the eRPM stream of `seed`.
    pub fn new(config: &ErpmConfig, seed: u64) -> Self {
        Self {
            erpm_per_radps: 60.0 / TAU * f64::from(config.pole_pairs.max(1)),
            quantisation_erpm: config.quantisation_erpm.max(0.0),
            noise_std_erpm: config.noise_std_erpm.max(0.0),
            noise: NoiseStream::new(seed, NoiseSource::Erpm),
        }
    }

    /// The reported mechanical speed for a true speed, without noise [rad/s].
    pub fn quantise_radps(&self, omega_radps: f64) -> f64 {
        self.reported_radps(omega_radps * self.erpm_per_radps)
    }

    fn reported_radps(&self, erpm: f64) -> f64 {
        let q = if self.quantisation_erpm > 0.0 {
            (erpm / self.quantisation_erpm).round() * self.quantisation_erpm
        } else {
            erpm
        };
        q.max(0.0) / self.erpm_per_radps
    }
}

impl SensorModel for Erpm {
    type Sample = RotorFeedback;

    fn measure(&mut self, truth: &Truth) -> RotorFeedback {
        let mut speed_radps = [0.0f32; MAX_ROTORS];
        for (out, omega) in speed_radps.iter_mut().zip(&truth.rotor_speed_radps).take(truth.rotor_count) {
            let erpm = omega * self.erpm_per_radps + self.noise.gaussian(self.noise_std_erpm);
            *out = self.reported_radps(erpm) as f32;
        }
        RotorFeedback { time: truth.time, speed_radps }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantisation_error_is_at_most_half_a_step() {
        let e = Erpm::new(&ErpmConfig::default(), 1);
        let step_radps = 100.0 / (60.0 / TAU * 7.0);
        for k in 0..1000 {
            let omega = 150.0 + 3.21 * f64::from(k);
            assert!((e.quantise_radps(omega) - omega).abs() <= 0.5 * step_radps + 1e-9);
        }
        assert_eq!(e.quantise_radps(0.0), 0.0);
    }
}
