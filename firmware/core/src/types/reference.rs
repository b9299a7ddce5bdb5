//! References: flat outputs sampled from a trajectory.

use crate::frames::{Vec3, World};
use crate::time::TimeUs;

/// The flat outputs of a quadrotor and their derivatives at one instant: position through snap in the
/// world frame, and yaw through its second derivative.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct FlatOutput {
    /// Position [m].
    pub position_m: Vec3<World>,
    /// Velocity [m/s].
    pub velocity_mps: Vec3<World>,
    /// Acceleration [m/s²].
    pub acceleration_mps2: Vec3<World>,
    /// Jerk [m/s³].
    pub jerk_mps3: Vec3<World>,
    /// Snap [m/s⁴].
    pub snap_mps4: Vec3<World>,
    /// Yaw: heading of the body x axis, from east, counter-clockwise [rad].
    pub yaw_rad: f32,
    /// Yaw rate [rad/s].
    pub yaw_rate_radps: f32,
    /// Yaw acceleration [rad/s²].
    pub yaw_accel_radps2: f32,
}

impl FlatOutput {
    /// A stationary point (everything above position is zero).
    pub fn hover(position_m: Vec3<World>, yaw_rad: f32) -> Self {
        Self { position_m, yaw_rad, ..Self::default() }
    }
    /// True when every field is finite.
    pub fn is_finite(&self) -> bool {
        self.position_m.is_finite()
            && self.velocity_mps.is_finite()
            && self.acceleration_mps2.is_finite()
            && self.jerk_mps3.is_finite()
            && self.snap_mps4.is_finite()
            && self.yaw_rad.is_finite()
            && self.yaw_rate_radps.is_finite()
            && self.yaw_accel_radps2.is_finite()
    }
}

/// A reference handed to the outer controller: a flat output plus where along the trajectory it was
/// taken.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Reference {
    /// Time the reference is for.
    pub time: TimeUs,
    /// Trajectory time the sample was taken at [s since the trajectory start].
    pub trajectory_time_s: f32,
    /// The sampled flat output.
    pub flat: FlatOutput,
}

impl Reference {
    /// True when the flat output and the trajectory time are finite.
    pub fn is_finite(&self) -> bool {
        self.flat.is_finite() && self.trajectory_time_s.is_finite()
    }
}
