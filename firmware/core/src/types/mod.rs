//! Boundary types: the values that flow along the edges of the flight graph.
//!
//! Each carries a time stamp ([`TimeUs`](crate::time::TimeUs)) and states its frame in its vector
//! types and its units in its field names.

mod command;
mod gnss_fix;
mod odometry;
mod reference;
mod sensors;
mod state;

pub use command::{MAX_ROTORS, RotorCommands, ThrustRates, Wrench};
pub use gnss_fix::{GnssFix, GnssFixType};
pub use odometry::{Odometry, OdometrySource};
pub use reference::{FlatOutput, Reference};
pub use sensors::{BaroSample, BatterySample, ImuBias, ImuSample, MagSample, RotorFeedback};
pub use state::VehicleState;
