//! Sensor adapters: turn what a sensor reports, in its own conventions, into the flight core's
//! boundary types. Pure functions of their input and a little state; no IO.

pub mod battery_gauge;
mod gnss_adapter;

pub use battery_gauge::BatteryPack;
pub use gnss_adapter::{GnssAdapter, GnssAdapterConfig, GnssRejection};
