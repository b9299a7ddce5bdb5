//! # cyb-sim: the Cybflight quadrotor simulator
//!
//! A `std`, `f64` plant for software-in-the-loop flight: it consumes the core's
//! [`RotorCommands`](cyb_core::types::RotorCommands) and produces the core's sensor samples and
//! odometry, with the same motor and rotor model the controllers assume
//! ([`cyb_core::vehicle::MotorModel`]), so that plant and controller differ only where noise, drag and
//! wind make them differ — and where [`PlantErrors`] (payload, centre-of-gravity offset, weak rotor,
//! torque disturbance) deliberately make the plant differ from the description the controllers use.
//!
//! Frames are the core's: world ENU (z up, gravity `−g·e_z`), body FLU (z along thrust), attitude
//! `q` = body→world. Time is [`TimeUs`](cyb_core::time::TimeUs), advanced by one fixed physics step per
//! [`Simulator::step`].
//!
//! ```text
//! RotorCommands ─> motor faults ─> rotors ─> wrench ─┐   wind + gust faults ─> aero ─┐
//!                                    │               └─> rigid body (RK4) ─> ground contact ─> Truth
//!                                    └─> shaft power ─> battery ──────────────────────────────> Truth
//! Truth ─> sensors ─> sensor faults ─> SensorEvents
//! ```
//! ```
#![forbid(unsafe_code)]

pub mod aero;
pub mod battery;
pub mod config;
pub mod fault_spec;
pub mod faults;
pub mod ground;
pub mod noise;
pub mod plant_errors;
pub mod rigid_body;
pub mod rotors;
pub mod sensors;
pub mod sim;
pub mod truth;
pub mod wind;

pub use battery::{Battery, BatteryConfig, BatteryState};
pub use config::{ConfigError, InitialState, SimConfig};
pub use fault_spec::{FaultSpec, FaultStart};
pub use faults::{Fault, FaultError, FaultKind, FaultNotice, FaultSet, NoticeKind, SensorId};
pub use ground::{Crash, CrashReason, GroundConfig, Touchdown};
pub use plant_errors::{PlantErrorField, PlantErrors, PlantErrorsError};
pub use sensors::{SensorEvent, SensorEvents, SensorsConfig};
pub use sim::Simulator;
pub use truth::Truth;
pub use wind::WindConfig;
