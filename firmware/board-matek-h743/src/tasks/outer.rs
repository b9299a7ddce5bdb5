//! The outer-loop task: solves the MPC updates the flight task hands out, in thread mode, so the
//! flight task (the inner loop, on the interrupt executor) pre-empts every solve.
//!
//! The flight stack lends its outer controller to an [`OuterJob`] when an outer step is due
//! (`FlightStack::set_outer_offload`, `cyb_core::scheduler`'s `outer_job.rs`): the flight task puts
//! the job in [`OuterSlots::job`] right after its tick and takes a solved one from
//! [`OuterSlots::solved`] before each tick. The stack never waits: a job not back by the next outer step is an overrun the geometric
//! fallback flies, and overruns in a row land the vehicle (`FS_OUTER_FAULTS`).
//!
//! Each slot holds one job by value (about 55 kB with MPCTC: the controller and a copy of the
//! plan); putting one in copies it inside a short critical section. The slots are built at boot in
//! a `StaticCell` (zeroed `.bss`): a `static` with `Signal::new()` would go to `.data` and cost
//! their whole size in flash too.

use cyb_core::scheduler::{OuterJob, SolvedOuterJob};
use embassy_sync::blocking_mutex::raw::CriticalSectionRawMutex;
use embassy_sync::signal::Signal;

/// The two slots between the flight task and the solver.
pub struct OuterSlots {
    /// The job handed out, waiting for the solver.
    pub job: Signal<CriticalSectionRawMutex, OuterJob>,
    /// The solved job, waiting for the flight task.
    pub solved: Signal<CriticalSectionRawMutex, SolvedOuterJob>,
}

impl OuterSlots {
    /// Both empty.
    pub const fn new() -> Self {
        Self { job: Signal::new(), solved: Signal::new() }
    }
}

impl Default for OuterSlots {
    fn default() -> Self {
        Self::new()
    }
}

/// The task (module docs).
#[embassy_executor::task]
pub async fn outer_solver(slots: &'static OuterSlots) {
    loop {
        let job = slots.job.wait().await;
        slots.solved.signal(job.solve());
    }
}
