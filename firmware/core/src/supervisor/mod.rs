//! The supervisor: arming, flight modes, the vehicle's own plans and the end-of-flight auto-disarm.

mod command;
mod flight_mode;
pub mod plans;

pub use command::CommandRefusal;
pub use flight_mode::{ArmRefusal, FlightMode, Supervisor, SupervisorConfig};
pub use plans::PlanLimits;
