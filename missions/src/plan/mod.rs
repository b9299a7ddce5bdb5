//! Planning: timed points → a core [`PiecewisePolynomial`](cyb_core::trajectory::PiecewisePolynomial).
//!
//! - [`plan_rest_to_rest`]: the minimum-snap degree-7 spline through timed points, at rest at both ends.

mod error;
mod min_snap;

pub use error::PlanError;
pub use min_snap::{TimedPoint, plan_rest_to_rest, rest_to_rest_segments};
