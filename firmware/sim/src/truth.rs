//! The true state of the simulated vehicle, in `f64`, and its conversion to the core's
//! [`VehicleState`].
//!
//! Frames: position, velocity and acceleration in the world (ENU, z up); attitude body→world; angular
//! rate and specific force in body (FLU) axes. The kinematic acceleration is `p̈` (zero in hover and
//! at rest, `−g·e_z` in free fall); the specific force is what an ideal accelerometer reads,
//! `f = qᵀ·(p̈ + g·e_z)` (`+g·e_z` at rest, zero in free fall).

use crate::battery::BatteryState;
use cyb_core::frames::{Attitude, Vec3};
use cyb_core::time::TimeUs;
use cyb_core::types::{MAX_ROTORS, VehicleState};
use nalgebra::{UnitQuaternion, Vector3};

/// The true state at `time`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Truth {
    /// Time the state is valid at.
    pub time: TimeUs,
    /// Position of the centre of mass, world [m].
    pub position_m: Vector3<f64>,
    /// Velocity, world [m/s].
    pub velocity_mps: Vector3<f64>,
    /// Attitude, body→world.
    pub attitude: UnitQuaternion<f64>,
    /// Angular rate, body axes [rad/s].
    pub body_rate_radps: Vector3<f64>,
    /// Kinematic acceleration `p̈`, world [m/s²].
    pub acceleration_mps2: Vector3<f64>,
    /// Specific force `qᵀ·(p̈ + g·e_z)`, body axes [m/s²].
    pub specific_force_body_mps2: Vector3<f64>,
    /// Rotor speeds, rotor order [rad/s]; slots past `rotor_count` are zero.
    pub rotor_speed_radps: [f64; MAX_ROTORS],
    /// Rotors in use.
    pub rotor_count: usize,
    /// Collective rotor thrust along body +z [N].
    pub thrust_n: f64,
    /// Wind velocity at the vehicle, world [m/s].
    pub wind_mps: Vector3<f64>,
    /// The battery's voltage, current and charge drawn.
    pub battery: BatteryState,
}

impl Truth {
    /// The core's (f32) view of this state.
    pub fn to_vehicle_state(&self) -> VehicleState {
        VehicleState {
            time: self.time,
            position_m: vec3_f32(&self.position_m),
            velocity_mps: vec3_f32(&self.velocity_mps),
            attitude: attitude_f32(&self.attitude),
            body_rate_radps: vec3_f32(&self.body_rate_radps),
            acceleration_mps2: vec3_f32(&self.acceleration_mps2),
        }
    }
}

/// Narrows a vector to the core's frame-tagged `f32` type.
pub fn vec3_f32<F: cyb_core::frames::Frame>(v: &Vector3<f64>) -> Vec3<F> {
    Vec3::from_raw(v.cast::<f32>())
}

/// Narrows an attitude to the core's `f32` type (renormalised after rounding).
pub fn attitude_f32(q: &UnitQuaternion<f64>) -> Attitude {
    Attitude(UnitQuaternion::new_normalize(q.quaternion().cast::<f32>()))
}
