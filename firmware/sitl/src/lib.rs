//! # cyb-sitl: software in the loop
//!
//! The real flight core ([`cyb_core::scheduler::FlightStack`]) flies against the quadrotor simulator
//! ([`cyb_sim`]) in lockstep, as fast as the CPU allows. The SITL only supplies sensor samples and a
//! clock and applies the rotor commands; it forks none of the flight logic.

pub mod demonstrations;
pub mod flight;
pub mod flight_core;
pub mod flight_log;
pub mod fly_flags;
pub mod metrics;
pub mod model_errors;
pub mod odometry_faults;
pub mod outer_task;
pub mod param_flags;
pub mod pil;
pub mod rate_step;
pub mod report;
pub mod run;
pub mod selection;
pub mod sensor_feed;
pub mod truth_noise;

pub use flight::{FlightError, FlightOptions, FlightOutcome, PositionSource, TraceSample, fly, fly_file};
pub use report::{BatteryReport, FlightEvent, FlightReport, PlantErrorsReport};
