//! # cyb-endpoint: the vehicle's MAVLink endpoint
//!
//! `no_std`, heap-free and IO-free, like the core it drives: the same code runs on the board and in
//! the SITL. A host owns a [`Vehicle`] (the flight stack and its parameter table) and an
//! [`Endpoint`], feeds received messages to [`Endpoint::handle`], calls [`Vehicle::tick`] and
//! [`Endpoint::poll`] every tick, and sends what they emit on every link.
//!
//! - [`endpoint`]: dispatch of received messages and what is due each tick.
//! - [`services`]: one state machine per microservice (parameters, streams, commands, upload,
//!   STATUSTEXT), each testable alone.
//! - [`telemetry`]: the streamed messages, built from the vehicle, in NED/FRD.
//! - [`modes`]: flight modes as MAVLink custom and standard modes.
#![no_std]
#![forbid(unsafe_code)]

#[cfg(test)]
extern crate std;

pub mod battery_gauge;
pub mod endpoint;
pub mod modes;
pub mod services;
pub mod telemetry;
pub mod vehicle;

#[cfg(test)]
mod endpoint_tests;

pub use endpoint::{Endpoint, EndpointConfig, EndpointCounters};
pub use vehicle::{Applied, Vehicle};

/// AUTOPILOT_VERSION's flight software version, one byte each of major, minor, patch and release
/// type (0x00 = development): 0.1.0-dev.
pub const FLIGHT_SW_VERSION: u32 = 0x0001_0000;
