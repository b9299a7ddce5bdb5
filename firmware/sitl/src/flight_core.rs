//! [`FlightCore`]: where the flight stack of a flight runs, behind the one interface the flight
//! loop ([`crate::flight`]) drives: in this process ([`SitlCore`]) or on the emulated Cortex-M7
//! ([`crate::pil::PilCore`]).
//!
//! Both answer a physics step with the same function, [`cyb_pil_protocol::serve::step`], on their
//! own stack, so the loop, the metrics and the report are one code path whichever core flies.

use crate::outer_task::OuterTask;
use cyb_core::scheduler::FlightStack;
use cyb_core::time::TimeUs;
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
    /// The board's outer-loop task, when the stack hands its updates out.
    outer_task: Option<OuterTask>,
}

impl SitlCore {
    /// A core flying `vehicle`.
    pub fn new(vehicle: Vehicle) -> Self {
        Self { vehicle, outer_task: None }
    }

    /// A core flying `vehicle` with its outer updates handed out to `task`, as on the board
    /// ([`crate::outer_task`]).
    pub fn with_outer_task(mut vehicle: Vehicle, task: OuterTask) -> Self {
        vehicle.stack_mut().set_outer_offload(true);
        Self { vehicle, outer_task: Some(task) }
    }

    /// The stack.
    pub fn stack(&self) -> &FlightStack {
        self.vehicle.stack()
    }
}

impl FlightCore for SitlCore {
    fn step(&mut self, step: &Step) -> Result<StepReply, String> {
        // No parameter changes in flight, so `Vehicle::tick` would tick the stack exactly as this.
        let stack = self.vehicle.stack_mut();
        let now = TimeUs(step.time_us);
        if let Some(task) = &mut self.outer_task {
            task.before_tick(stack, now);
        }
        let reply = serve::step(stack, step);
        if let Some(task) = &mut self.outer_task {
            task.after_tick(stack, now);
        }
        Ok(reply)
    }

    fn summary(&mut self) -> Result<Summary, String> {
        Ok(serve::summary(self.vehicle.stack()))
    }

    fn vehicle(&mut self) -> Option<&mut Vehicle> {
        Some(&mut self.vehicle)
    }
}
