//! # cyb-missions: what the vehicle is asked to fly
//!
//! - [`Mission`]: a start point and timed waypoints in the world frame (ENU, metres, seconds).
//! - [`format`]: reading mission files, the upstream YAML format ([`format::parse_yaml_str`]) and our
//!   TOML format ([`format::parse_toml_str`], [`format::to_toml_string`]); [`load`] picks by extension.
//! - [`plan`]: the minimum-snap planner, timed points → degree-7 piecewise polynomial.
//! - [`flight_plan`]: takeoff, hover, mission, hover and landing as one core trajectory.
//! - [`reference_set`]: the attribution of the 25 upstream missions kept in `reference/`.
//! - [`upload`]: a trajectory for upload: polynomial files, a mission's segments, placement, the
//!   vehicle's checks run locally, and a summary.

pub mod error;
pub mod flight_plan;
pub mod format;
pub mod mission;
pub mod plan;
pub mod reference_set;
pub mod upload;

pub use error::MissionError;
pub use flight_plan::{FlightPlan, FlightPlanOptions, plan_flight};
pub use format::{load, parse_toml_str, parse_yaml_str};
pub use mission::{
    Attribution, Environment, MAX_MISSION_WAYPOINTS, Mission, RESERVED_SEGMENTS, TimedWaypoint,
};
pub use plan::{PlanError, TimedPoint, plan_rest_to_rest};
