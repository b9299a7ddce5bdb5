//! The contracts of the flight graph: one trait per node.
//!
//! ```text
//! Estimator ─> VehicleState ─┐
//! Trajectory ─> Sampler ─> Reference ─┴─> OuterController ─> ThrustRates
//!     ─> InnerController ─> InnerOutput (Wrench, SpinUp) ─> Allocation ─> RotorCommands
//! ```
//!
//! Nodes exchange values only. Every fallible step returns an outcome instead of dropping its input.

mod allocation;
mod controller;
mod estimator;
mod trajectory;

pub use allocation::{Allocated, Allocation, SpinUp};
pub use controller::{
    ControlFault, InnerController, InnerInputs, InnerOutput, OuterController, OuterDiagnostics,
    ReferenceSampling,
};
pub use estimator::{Estimator, PositionHealth, UpdateOutcome};
pub use trajectory::{Sampler, Trajectory};
