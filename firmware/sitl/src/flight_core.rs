//! [`FlightCore`]: where the flight stack of a flight runs, behind the one interface the flight
//! loop ([`crate::flight`]) drives: in this process ([`SitlCore`]) or on the emulated Cortex-M7
//! ([`crate::pil::PilCore`]).
//!
//! Both answer a physics step with the same function, [`cyb_pil_protocol::serve::step`], on their
//! own stack, so the loop, the metrics and the report are one code path whichever core flies.

use cyb_core::scheduler::FlightStack;
use cyb_endpoint::Vehicle;
use cyb_pil_protocol::serve;
use cyb_pil_protocol::{Step, StepReply, Summary};

/// A flight stack the loop can step (module docs).
pub trait FlightCore {
    /// One physics step: the samples in, the arm and trajectory start when asked, the tick, and the
    /// report's view of the stack after it.
    fn step(&mut self, step: &Step) -> Result<StepReply, String>;
    /// The counters and failsafes at the end of the flight.
    fn summary(&mut self) -> Result<Summary, String>;
    /// The in-process vehicle, for what only the SITL can read (the log's telemetry, the MPC
    /// problems); `None` when the stack runs elsewhere.
    fn vehicle(&mut self) -> Option<&mut Vehicle>;
}

/// The stack in this process, inside the endpoint's [`Vehicle`] (whose telemetry the log reads).
pub struct SitlCore {
    vehicle: Vehicle,
}

impl SitlCore {
    /// A core flying `vehicle`.
    pub fn new(vehicle: Vehicle) -> Self {
        Self { vehicle }
    }

    /// The stack.
    pub fn stack(&self) -> &FlightStack {
        self.vehicle.stack()
    }
}

impl FlightCore for SitlCore {
    fn step(&mut self, step: &Step) -> Result<StepReply, String> {
        // No parameter changes in flight, so `Vehicle::tick` would tick the stack exactly as this.
        Ok(serve::step(self.vehicle.stack_mut(), step))
    }

    fn summary(&mut self) -> Result<Summary, String> {
        Ok(serve::summary(self.vehicle.stack()))
    }

    fn vehicle(&mut self) -> Option<&mut Vehicle> {
        Some(&mut self.vehicle)
    }
}
