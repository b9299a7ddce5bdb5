//! IMU: gyroscope and accelerometer in body (FLU) axes, with white noise and random-walk biases.
//!
//! At each sample (period `Δt = 1/rate`):
//!
//! ```text
//! gyro  = ω + b_g + n_g,        n_g ~ N(0, (N_g·√rate)²) per axis
//! accel = f + b_a + n_a,        n_a ~ N(0, (N_a·√rate)²),   f = qᵀ·(p̈ + g·e_z)
//! b[k+1] = b[k] + w,            w ~ N(0, (K·√Δt)²)
//! ```
//!
//! with `N` the noise densities and `K` the bias random-walk densities below. The accelerometer reads
//! the specific force including the floor's reaction: `+g·e_z` at rest, zero in free fall.

use super::channel::SensorModel;
use super::timing::SensorTiming;
use crate::noise::{NoiseSource, NoiseStream};
use crate::truth::{Truth, vec3_f32};
use cyb_core::types::ImuSample;
use nalgebra::Vector3;

/// IMU settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuConfig {
    /// Rate and latency (default 1 kHz, no latency; at most the physics rate).
    pub timing: SensorTiming,
    /// Gyro white-noise density `N_g` [rad/s/√Hz].
    pub gyro_noise_density_radps_rthz: f64,
    /// Gyro bias random walk `K_g` [rad/s²/√Hz].
    pub gyro_bias_walk_radps2_rthz: f64,
    /// 1-σ of the gyro turn-on bias per axis [rad/s].
    pub gyro_initial_bias_std_radps: f64,
    /// Accelerometer white-noise density `N_a` [m/s²/√Hz].
    pub accel_noise_density_mps2_rthz: f64,
    /// Accelerometer bias random walk `K_a` [m/s³/√Hz].
    pub accel_bias_walk_mps3_rthz: f64,
    /// 1-σ of the accelerometer turn-on bias per axis [m/s²] (default 0.05: a calibrated MEMS
    /// accelerometer's residual, the ESKF's prior).
    pub accel_initial_bias_std_mps2: f64,
}

impl Default for ImuConfig {
    fn default() -> Self {
        Self {
            timing: SensorTiming::new(1000.0, 0.0),
            gyro_noise_density_radps_rthz: 3.4e-4,
            gyro_bias_walk_radps2_rthz: 3.9e-5,
            gyro_initial_bias_std_radps: 0.0,
            accel_noise_density_mps2_rthz: 4.0e-3,
            accel_bias_walk_mps3_rthz: 6.0e-3,
            accel_initial_bias_std_mps2: 0.05,
        }
    }
}

impl ImuConfig {
    /// The same IMU without any noise or bias (an ideal sensor).
    pub fn ideal(self) -> Self {
        Self {
            gyro_noise_density_radps_rthz: 0.0,
            gyro_bias_walk_radps2_rthz: 0.0,
            gyro_initial_bias_std_radps: 0.0,
            accel_noise_density_mps2_rthz: 0.0,
            accel_bias_walk_mps3_rthz: 0.0,
            accel_initial_bias_std_mps2: 0.0,
            ..self
        }
    }
}

/// The IMU model and its bias state.
#[derive(Clone, Debug)]
pub struct Imu {
    gyro_std_radps: f64,
    gyro_walk_std_radps: f64,
    accel_std_mps2: f64,
    accel_walk_std_mps2: f64,
    gyro_bias_radps: Vector3<f64>,
    accel_bias_mps2: Vector3<f64>,
    noise: NoiseStream,
}

impl Imu {
    /// An IMU sampled every `period_s`, with the IMU stream of `seed`.
    pub fn new(config: &ImuConfig, period_s: f64, seed: u64) -> Self {
        let mut noise = NoiseStream::new(seed, NoiseSource::Imu);
        let gyro_bias_radps = noise.gaussian3_iso(config.gyro_initial_bias_std_radps);
        let accel_bias_mps2 = noise.gaussian3_iso(config.accel_initial_bias_std_mps2);
        let root_rate = (1.0 / period_s).sqrt();
        let root_dt = period_s.sqrt();
        Self {
            gyro_std_radps: config.gyro_noise_density_radps_rthz * root_rate,
            gyro_walk_std_radps: config.gyro_bias_walk_radps2_rthz * root_dt,
            accel_std_mps2: config.accel_noise_density_mps2_rthz * root_rate,
            accel_walk_std_mps2: config.accel_bias_walk_mps3_rthz * root_dt,
            gyro_bias_radps,
            accel_bias_mps2,
            noise,
        }
    }

    /// Current gyro bias, body [rad/s].
    pub fn gyro_bias_radps(&self) -> Vector3<f64> {
        self.gyro_bias_radps
    }

    /// Current accelerometer bias, body [m/s²].
    pub fn accel_bias_mps2(&self) -> Vector3<f64> {
        self.accel_bias_mps2
    }

    /// Discrete white-noise 1-σ per axis of gyro [rad/s] and accelerometer [m/s²].
    pub fn discrete_std(&self) -> (f64, f64) {
        (self.gyro_std_radps, self.accel_std_mps2)
    }
}

impl SensorModel for Imu {
    type Sample = ImuSample;

    fn measure(&mut self, truth: &Truth) -> ImuSample {
        let gyro =
            truth.body_rate_radps + self.gyro_bias_radps + self.noise.gaussian3_iso(self.gyro_std_radps);
        let accel = truth.specific_force_body_mps2
            + self.accel_bias_mps2
            + self.noise.gaussian3_iso(self.accel_std_mps2);
        self.gyro_bias_radps += self.noise.gaussian3_iso(self.gyro_walk_std_radps);
        self.accel_bias_mps2 += self.noise.gaussian3_iso(self.accel_walk_std_mps2);
        ImuSample { time: truth.time, gyro_radps: vec3_f32(&gyro), accel_mps2: vec3_f32(&accel) }
    }
}
