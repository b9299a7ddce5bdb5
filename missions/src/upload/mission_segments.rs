//! A mission as the segments to upload: the mission alone, without takeoff or landing.
//!
//! The vehicle takes off, holds and lands by itself; what it is sent is only the mission: the
//! rest-to-rest minimum-snap spline ([`rest_to_rest_segments`]) from the mission's start at `t = 0`
//! through each waypoint at its arrival time, one segment per waypoint. Yaw is handled as in the
//! [`flight_plan`](crate::flight_plan) (the same points are planned): it starts at 0 and follows the
//! mission's resolved yaw, unwrapped so that consecutive targets differ by at most π.
//!
//! Positions are the mission's, world ENU [m]; see [`Placement`](super::Placement) to fly the
//! mission where the vehicle is.

use crate::flight_plan::mission_points;
use crate::mission::Mission;
use crate::plan::{PlanError, rest_to_rest_segments};
use cyb_core::trajectory::PolySegment;

/// The mission's segments for upload (module docs): `mission.waypoints.len()` segments lasting
/// [`Mission::duration_s`] together, at rest at the start and at the last waypoint.
///
/// Fails when the mission breaks a rule of the model or the solve fails.
pub fn mission_segments(mission: &Mission) -> Result<Vec<PolySegment>, PlanError> {
    mission.validate(&mission.name)?;
    rest_to_rest_segments(&mission_points(mission))
}
