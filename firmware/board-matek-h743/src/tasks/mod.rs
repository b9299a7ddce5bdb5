//! The firmware's tasks, by priority.
//!
//! - [`flight`]: the inner loop on the high-priority interrupt executor.
//! - [`slow_sensors`], [`rc`], [`links`], [`status_leds`]: IO on the thread-mode executor, which
//!   the flight task pre-empts.

pub mod flight;
pub mod links;
pub mod rc;
pub mod slow_sensors;
pub mod status_leds;
