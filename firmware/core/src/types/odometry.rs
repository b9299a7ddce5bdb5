//! External position updates. MoCap and GNSS adapters both produce an [`Odometry`], so the position
//! source can change without touching estimation or control.

use crate::frames::{Attitude, Vec3, World};
use crate::time::TimeUs;

/// Where an odometry update came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum OdometrySource {
    /// Motion capture: position and attitude.
    #[default]
    MoCap,
    /// RTK GNSS, already converted to the local ENU frame: position and velocity.
    Gnss,
}

/// A position (and optionally attitude / velocity) fix in the world frame.
///
/// `time` is the instant the measurement was *taken*, not when it arrived; a consumer compensates the
/// difference.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Odometry {
    /// Sample time (when the measurement was valid).
    pub time: TimeUs,
    /// Which adapter produced it.
    pub source: OdometrySource,
    /// Position of the body origin in the world [m].
    pub position_m: Vec3<World>,
    /// 1-σ position noise per axis [m].
    pub position_std_m: f32,
    /// Attitude, when the source measures it (MoCap).
    pub attitude: Option<Attitude>,
    /// 1-σ attitude noise [rad], meaningful when `attitude` is `Some`.
    pub attitude_std_rad: f32,
    /// Velocity in the world, when the source measures it (GNSS) [m/s].
    pub velocity_mps: Option<Vec3<World>>,
    /// 1-σ velocity noise per axis [m/s], meaningful when `velocity_mps` is `Some`.
    pub velocity_std_mps: f32,
}
