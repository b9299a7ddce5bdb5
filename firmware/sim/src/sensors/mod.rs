//! The sensor suite: each sensor samples the [`Truth`](crate::truth::Truth) at its own rate, adds its
//! noise, and delivers its sample after its latency.
//!
//! One file per sensor model ([`imu`], [`baro`], [`mag`], [`erpm`], [`mocap`], [`gnss`], [`battery_monitor`]); the shared
//! machinery is the sample clock ([`timing`]), the bounded delay queue ([`delay_line`]) and the
//! channel that ties a model to both ([`channel`]). Samples are stamped with the time they were
//! *taken*; they become visible to [`Simulator::poll_sensors`](crate::Simulator::poll_sensors) once
//! `sample time + latency` has been reached.

pub mod baro;
pub mod battery_monitor;
pub mod channel;
pub mod delay_line;
pub mod erpm;
pub mod events;
pub mod gnss;
pub mod imu;
pub mod mag;
pub mod mocap;
pub mod suite;
pub mod timing;

pub use baro::BaroConfig;
pub use battery_monitor::BatteryMonitorConfig;
pub use erpm::ErpmConfig;
pub use events::{SensorEvent, SensorEvents};
pub use gnss::GnssConfig;
pub use imu::ImuConfig;
pub use mag::MagConfig;
pub use mocap::MoCapConfig;
pub use suite::{SensorSuite, SensorsConfig};
pub use timing::SensorTiming;
