//! Why a plan could not be made.

use crate::error::MissionError;
use cyb_core::trajectory::TrajectoryError;
use thiserror::Error;

/// A planning failure.
#[derive(Debug, Error)]
pub enum PlanError {
    /// Fewer than two points: nothing to connect.
    #[error("a rest-to-rest plan needs at least 2 points, got {count}")]
    TooFewPoints {
        /// Points given.
        count: usize,
    },
    /// A NaN or infinite input.
    #[error("point {index}: field '{field}' must be finite")]
    NonFinite {
        /// Index of the point.
        index: usize,
        /// `t_s`, `position_m` or `yaw_rad`.
        field: &'static str,
    },
    /// A time not after the previous point's.
    #[error("point {index}: times must strictly increase (got {t_s} s after {previous_s} s)")]
    TimeNotIncreasing {
        /// Index of the point.
        index: usize,
        /// Its time [s].
        t_s: f64,
        /// The previous point's time [s].
        previous_s: f64,
    },
    /// More segments than the core trajectory holds.
    #[error("{count} segments are more than the core trajectory holds ({max})")]
    TooManySegments {
        /// Segments asked for.
        count: usize,
        /// Segments the core holds.
        max: usize,
    },
    /// The spline system has no unique solution (should not happen for increasing times).
    #[error("the spline system is singular")]
    Singular,
    /// The solution does not satisfy the system to the required accuracy.
    #[error("spline solve residual {residual:e} exceeds the tolerance {tolerance:e}")]
    Residual {
        /// Largest absolute residual.
        residual: f64,
        /// Allowed residual.
        tolerance: f64,
    },
    /// A flight-plan option outside its range.
    #[error("flight plan option '{field}' = {value}: {allowed}")]
    InvalidOption {
        /// The option.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// A mission point below the ground.
    #[error("mission '{mission}': {what} is at z = {z_m} m, below the ground at z = {ground_z_m} m")]
    BelowGround {
        /// Mission name.
        mission: String,
        /// `start` or `waypoint i`.
        what: String,
        /// Its height [m].
        z_m: f64,
        /// The ground height [m].
        ground_z_m: f64,
    },
    /// The mission breaks a rule of the mission model.
    #[error(transparent)]
    Mission(#[from] MissionError),
    /// The core trajectory refused a segment.
    #[error("core trajectory: {0}")]
    Trajectory(#[from] TrajectoryError),
}
