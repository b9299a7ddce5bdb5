//! Trajectories: what to fly, as flat outputs over trajectory time.
//!
//! - [`PiecewisePolynomial`]: polynomial segments in local time, the form the planner uploads.
//! - [`DiscreteTrajectory`]: time-stamped samples with interpolation, for streamed or logged paths.
//! - [`quintic`]: the boundary-value segment the vehicle's own plans are made of.
//!
//! Both implement [`Trajectory`](crate::graph::Trajectory), use the world frame (ENU) and metres, and
//! refuse bad input with a [`TrajectoryError`] when they are built, so evaluation never fails.

mod discrete;
mod error;
pub mod feasibility;
mod polynomial;
mod quintic;

pub use discrete::{DiscreteTrajectory, TrajectorySample};
pub use error::TrajectoryError;
pub use polynomial::{AXES, MAX_COEFFS, MAX_SEGMENTS, PiecewisePolynomial, PolySegment};
pub use quintic::{AxisState, PEAK_SPEED_FACTOR, quintic};
