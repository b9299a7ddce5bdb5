//! The contracts of the flight graph: one trait per node.
//!
//! ```text
//! Estimator ─> VehicleState ─┐
//! Trajectory ─> Sampler ─> Reference ─┴─> OuterController ─> ThrustRates
//!     ─> InnerController ─> Wrench ─> Allocation ─> RotorCommands
//! ```
//!
//! Nodes exchange values only. Every fallible step returns an outcome instead of dropping its input.

mod allocation;
mod controller;
mod estimator;
mod trajectory;

pub use allocation::{Allocated, Allocation};
pub use controller::{ControlFault, InnerController, InnerInputs, OuterController};
pub use estimator::{Estimator, UpdateOutcome};
pub use trajectory::{Sampler, Trajectory};
