//! Counters of what happened to every input and every control step.

use crate::graph::{ControlFault, UpdateOutcome};

/// How many measurements of one kind ended in each outcome.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct OutcomeCounts {
    /// Fused.
    pub applied: u32,
    /// Refused by the gate.
    pub rejected: u32,
    /// Arrived before initialisation.
    pub not_initialised: u32,
    /// Singular or non-finite innovation.
    pub singular: u32,
    /// Not used by this estimator.
    pub ignored: u32,
}

impl OutcomeCounts {
    /// Counts one outcome.
    pub fn record(&mut self, o: UpdateOutcome) {
        let slot = match o {
            UpdateOutcome::Applied => &mut self.applied,
            UpdateOutcome::Rejected { .. } => &mut self.rejected,
            UpdateOutcome::NotInitialised => &mut self.not_initialised,
            UpdateOutcome::Singular => &mut self.singular,
            UpdateOutcome::Ignored => &mut self.ignored,
        };
        *slot = slot.saturating_add(1);
    }
}

/// Everything the stack counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct StackCounters {
    /// IMU samples.
    pub imu: OutcomeCounts,
    /// Odometry fixes.
    pub odometry: OutcomeCounts,
    /// Barometer samples.
    pub baro: OutcomeCounts,
    /// Magnetometer samples.
    pub mag: OutcomeCounts,
    /// Ground-truth samples (SITL only).
    pub truth: OutcomeCounts,
    /// Outer-loop steps that spooled the rotors down after touchdown at the end of the plan.
    pub spool_down_ticks: u32,
    /// Outer-loop steps run.
    pub outer_ticks: u32,
    /// Inner-loop steps run.
    pub inner_ticks: u32,
    /// Outer-loop faults, by kind: non-finite input, non-finite output, diverged, overrun, out of
    /// envelope.
    pub outer_faults: [u32; 5],
    /// Inner-loop faults, by kind (same order).
    pub inner_faults: [u32; 5],
    /// Outer steps served by a fallback: the geometric controller, or, when that fails too, the
    /// levelling hover command.
    pub outer_fallbacks: u32,
    /// Inner steps that fell back to a zero-torque, hover-thrust wrench.
    pub inner_fallbacks: u32,
    /// Allocations that hit a rotor limit.
    pub saturated_allocations: u32,
    /// Ticks that found no fresh estimate while armed (each stops the motors).
    pub missing_estimate: u32,
    /// Outer updates handed out as jobs (`FlightStack::take_outer_job`); the ones still out at the
    /// next outer step are counted as overruns in [`StackCounters::outer_faults`].
    pub outer_jobs: u32,
    /// Returned jobs whose controller the stack no longer had (another outer loop was selected
    /// while they were out).
    pub outer_jobs_discarded: u32,
}

/// Adds one, saturating (counters never wrap or panic).
pub(crate) fn bump(counter: &mut u32) {
    *counter = counter.saturating_add(1);
}

/// Index of a fault kind in the fault arrays.
pub(crate) fn fault_index(f: ControlFault) -> usize {
    match f {
        ControlFault::NonFiniteInput => 0,
        ControlFault::NonFiniteOutput => 1,
        ControlFault::Diverged => 2,
        ControlFault::Overrun => 3,
        ControlFault::OutOfEnvelope => 4,
    }
}
