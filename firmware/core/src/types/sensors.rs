//! Onboard sensor samples: IMU, barometer, magnetometer, rotor-speed feedback and the battery monitor.

use super::command::MAX_ROTORS;
use crate::frames::{Body, Vec3};
use crate::time::TimeUs;

/// One IMU sample, in the body frame.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ImuSample {
    /// Sample time.
    pub time: TimeUs,
    /// Angular rate of the body w.r.t. the world, in body axes [rad/s].
    pub gyro_radps: Vec3<Body>,
    /// Specific force (acceleration minus gravity) in body axes [m/s²]; reads `+g·e_z` at rest.
    pub accel_mps2: Vec3<Body>,
}

/// The estimator's IMU biases, body axes: subtracted from a raw sample they give the rate and
/// specific force the estimate believes in.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ImuBias {
    /// Gyro bias [rad/s].
    pub gyro_radps: Vec3<Body>,
    /// Accelerometer bias [m/s²].
    pub accel_mps2: Vec3<Body>,
}

/// One barometer sample.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct BaroSample {
    /// Sample time.
    pub time: TimeUs,
    /// Pressure altitude above the power-on reference [m] (world up).
    pub altitude_m: f32,
}

/// One magnetometer sample.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct MagSample {
    /// Sample time.
    pub time: TimeUs,
    /// Magnetic field in body axes [gauss].
    pub field_gauss: Vec3<Body>,
}

/// Rotor speeds as reported by the ESCs (eRPM telemetry converted to mechanical speed).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct RotorFeedback {
    /// Sample time.
    pub time: TimeUs,
    /// Mechanical rotor speed, rotor order of the vehicle description [rad/s]; unused slots are zero.
    pub speed_radps: [f32; MAX_ROTORS],
}

/// One battery-monitor sample: the pack's terminal voltage and current, and the charge drawn since
/// power-on as the monitor counts it (its current integrated over time).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct BatterySample {
    /// Sample time.
    pub time: TimeUs,
    /// Terminal voltage of the pack, under load [V].
    pub voltage_v: f32,
    /// Current drawn from the pack [A] (positive when discharging).
    pub current_a: f32,
    /// Charge drawn since power-on [mAh].
    pub consumed_mah: f32,
}
