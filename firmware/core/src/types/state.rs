//! The estimated vehicle state: what the estimator hands to the controllers.

use crate::frames::{Attitude, Body, Vec3, World};
use crate::time::TimeUs;

/// Kinematic state of the vehicle at `time`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct VehicleState {
    /// Time the state is valid at.
    pub time: TimeUs,
    /// Position of the body origin in the world [m].
    pub position_m: Vec3<World>,
    /// Velocity in the world [m/s].
    pub velocity_mps: Vec3<World>,
    /// Attitude (body→world).
    pub attitude: Attitude,
    /// Angular rate in body axes [rad/s] (bias-corrected gyro).
    pub body_rate_radps: Vec3<Body>,
    /// Acceleration in the world, gravity excluded (kinematic) [m/s²].
    pub acceleration_mps2: Vec3<World>,
}

impl VehicleState {
    /// True when every field is finite.
    pub fn is_finite(&self) -> bool {
        self.position_m.is_finite()
            && self.velocity_mps.is_finite()
            && self.attitude.is_finite()
            && self.body_rate_radps.is_finite()
            && self.acceleration_mps2.is_finite()
    }
}
