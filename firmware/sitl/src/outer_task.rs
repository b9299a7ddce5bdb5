//! The board's outer-loop task, in lockstep: what `--offload-outer` flies.
//!
//! On the board the flight stack hands each MPC update out as a job
//! ([`FlightStack::take_outer_job`]) to a task the inner loop pre-empts, and takes the command
//! back when the solve is done (`docs/board.md`). Here the job is solved at once, in no simulated
//! time, and given back at the first physics step at or after `issued + delay`: the solve time
//! the board takes for the MPCs ([`cyb_core::control::outer::MpcTuning::solve_delay_us`] when
//! the solve delay is emulated), the next step for the other outer loops (as the stack's own
//! emulation, which delays the MPCs alone). So the SITL flies the board's scheduling path, with the
//! same timing as the stack's own emulated delay.

use cyb_core::scheduler::{FlightStack, SolvedOuterJob};
use cyb_core::time::TimeUs;
use cyb_core::variants::OuterKind;

/// The task (module docs): at most one solved job waiting to go back, and when it may.
#[derive(Debug, Default)]
pub struct OuterTask {
    /// How long an MPC solve takes here [µs].
    mpc_delay_us: u64,
    solved: Option<(TimeUs, Box<SolvedOuterJob>)>,
}

impl OuterTask {
    /// A task whose MPC solves take `mpc_delay_us`.
    pub fn new(mpc_delay_us: u64) -> Self {
        Self { mpc_delay_us, solved: None }
    }

    /// Before the tick at `now`: gives back the job whose solve time has passed.
    pub fn before_tick(&mut self, stack: &mut FlightStack, now: TimeUs) {
        if self.solved.as_ref().is_some_and(|(ready, _)| *ready <= now)
            && let Some((_, solved)) = self.solved.take()
        {
            stack.return_outer_job(*solved, now);
        }
    }

    /// After the tick: takes the job the tick made due and solves it. A job still waiting to go
    /// back is given back first, late (the stack has counted the overrun by then).
    pub fn after_tick(&mut self, stack: &mut FlightStack, now: TimeUs) {
        let Some(job) = stack.take_outer_job() else { return };
        if let Some((_, late)) = self.solved.take() {
            stack.return_outer_job(*late, now);
        }
        let delay_us = match job.kind() {
            OuterKind::Mpctc | OuterKind::Nmpc => self.mpc_delay_us,
            _ => 0,
        };
        let ready = TimeUs(job.issued().0.saturating_add(delay_us));
        self.solved = Some((ready, Box::new(job.solve())));
    }
}
