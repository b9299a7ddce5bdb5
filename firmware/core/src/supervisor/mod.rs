//! The supervisor: arming, flight modes and the end-of-flight auto-disarm.

mod flight_mode;

pub use flight_mode::{ArmRefusal, FlightMode, Supervisor, SupervisorConfig};
