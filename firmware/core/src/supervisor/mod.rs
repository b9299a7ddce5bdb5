//! The supervisor: arming, flight modes, failsafes, the vehicle's own plans and the end-of-flight
//! auto-disarm.

mod command;
pub mod failsafe;
mod flight_mode;
pub mod plans;

pub use command::CommandRefusal;
pub use failsafe::{FailsafeAction, FailsafeConfig, FailsafeEvent, FailsafeKind};
pub use flight_mode::{ArmRefusal, FlightMode, Supervisor, SupervisorConfig};
pub use plans::PlanLimits;
