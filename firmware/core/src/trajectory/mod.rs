//! Trajectories: what to fly, as flat outputs over trajectory time.
//!
//! - [`PiecewisePolynomial`]: polynomial segments in local time, the form the planner uploads.
//! - [`DiscreteTrajectory`]: time-stamped samples with interpolation, for streamed or logged paths.
//!
//! Both implement [`Trajectory`](crate::graph::Trajectory), use the world frame (ENU) and metres, and
//! refuse bad input with a [`TrajectoryError`] when they are built, so evaluation never fails.

mod discrete;
mod error;
mod polynomial;

pub use discrete::{DiscreteTrajectory, TrajectorySample};
pub use error::TrajectoryError;
pub use polynomial::{AXES, MAX_COEFFS, MAX_SEGMENTS, PiecewisePolynomial, PolySegment};
