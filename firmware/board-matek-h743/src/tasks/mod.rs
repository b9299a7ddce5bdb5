//! The firmware's tasks, by priority.
//!
//! - [`flight`]: the inner loop on the high-priority interrupt executor.
//! - [`outer`]: the MPC solves the flight task hands out, on the thread-mode executor.
//! - [`slow_sensors`], [`rc`], [`links`], [`status_leds`]: IO on the thread-mode executor too.
//!
//! The flight task pre-empts everything in thread mode.

pub mod flight;
pub mod links;
pub mod outer;
pub mod rc;
pub mod slow_sensors;
pub mod status_leds;
