//! Handing the outer step out, so that the inner loop can pre-empt it.
//!
//! On the board one MPCTC solve takes about a millisecond, as long as the inner loop's whole
//! period. Run inside [`FlightStack::tick`] it would delay the next IMU sample, INDI and the
//! motor frame every 10 ms. With offloading on ([`FlightStack::set_outer_offload`]) the stack
//! *lends* its outer controller to an [`OuterJob`] instead, which a task of lower priority solves
//! while the flight task keeps ticking the inner loop on the last command:
//!
//! 1. [`FlightStack::tick`] runs the outer step as always (failsafes, sampler, supervisor), except
//!    the controller's update: it marks a job due.
//! 2. Right after the tick, [`FlightStack::take_outer_job`] moves the controller out, with the
//!    state, the reference and a copy of the plan.
//! 3. Elsewhere, [`OuterJob::solve`] runs the update.
//! 4. Before a later tick, [`FlightStack::return_outer_job`] takes the controller back; the
//!    command flies from that tick on, as the emulated solve delay's does
//!    ([`StackConfig::emulate_solve_delay`], which offloading replaces: the delay is real).
//!
//! Invariants:
//! - At most one controller is out, and the stack never waits for it. An outer step that finds
//!   the job still out is an overrun ([`ControlFault::Overrun`]): the geometric fallback flies
//!   that step from the newest state, the job's command is not wanted any more (its controller
//!   is), and `FS_OUTER_FAULTS` overruns in a row raise the outer-failure failsafe, which lands
//!   on geometric. So a solver task that stops answering lands the vehicle.
//! - While the controller is out, `arm` and re-selecting it (its reset) and `retune` are kept
//!   and applied when it comes back; selecting another outer loop replaces it at once, and the
//!   lent one is dropped on return ([`StackCounters::outer_jobs_discarded`]).
//! - A job whose command is no longer wanted (disarm, kill, idle, touchdown's spool-down, a
//!   failsafe descent: everything that drops a delayed command) gives back its controller only.
//! - The geometric controller is never lent: it costs less than handing it out.
//!
//! [`StackConfig::emulate_solve_delay`]: super::StackConfig::emulate_solve_delay
//! [`StackCounters::outer_jobs_discarded`]: crate::scheduler::StackCounters::outer_jobs_discarded

use super::FlightStack;
use crate::graph::{ControlFault, OuterDiagnostics, ReferenceSampling};
use crate::scheduler::counters::bump;
use crate::time::TimeUs;
use crate::trajectory::PiecewisePolynomial;
use crate::types::{Reference, ThrustRates, VehicleState};
use crate::variants::{OuterKind, OuterVariant};

/// One outer update handed out: the controller and everything its update reads.
///
/// Large (the controller and a plan: about 55 kB with MPCTC), so move it as few times as
/// possible; it is meant to go from [`FlightStack::take_outer_job`] into one static slot.
#[derive(Clone, Debug)]
pub struct OuterJob {
    ticket: u32,
    issued: TimeUs,
    controller: OuterVariant,
    state: VehicleState,
    reference: Reference,
    plan: PiecewisePolynomial,
}

impl OuterJob {
    /// When the stack handed it out (the outer step's time).
    pub fn issued(&self) -> TimeUs {
        self.issued
    }
    /// The outer loop it runs.
    pub fn kind(&self) -> OuterKind {
        self.controller.kind()
    }
    /// Runs the update (the MPC solve), for [`FlightStack::return_outer_job`].
    pub fn solve(self) -> SolvedOuterJob {
        let Self { ticket, mut controller, state, reference, plan, .. } = self;
        let outcome = controller.as_dyn_mut().update(&state, &reference, &plan);
        SolvedOuterJob { ticket, controller, outcome }
    }
}

/// A solved [`OuterJob`]: the controller on its way back, with its command or its fault.
#[derive(Clone, Debug)]
pub struct SolvedOuterJob {
    ticket: u32,
    controller: OuterVariant,
    outcome: Result<ThrustRates, ControlFault>,
}

impl SolvedOuterJob {
    /// The command, or why there is none.
    pub fn outcome(&self) -> Result<ThrustRates, ControlFault> {
        self.outcome
    }
}

/// Where the outer controller is.
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)] // the controller lives here; the core has no heap
pub(super) enum OuterSlot {
    /// In the stack.
    Here(OuterVariant),
    /// Out in a job.
    Lent(Lent),
}

/// What the stack keeps of a lent controller.
#[derive(Clone, Copy, Debug)]
pub(super) struct Lent {
    ticket: u32,
    kind: OuterKind,
    sampling: ReferenceSampling,
    /// Its figures as it left (the previous solve's).
    diagnostics: Option<OuterDiagnostics>,
    /// The state the job flies from, for the fallback if it fails.
    state: VehicleState,
    /// The stack still wants the job's command.
    wanted: bool,
    /// Reset it when it comes back.
    reset: bool,
    /// Give it the stack's tuning when it comes back.
    retune: bool,
}

impl OuterSlot {
    pub(super) fn kind(&self) -> OuterKind {
        match self {
            Self::Here(c) => c.kind(),
            Self::Lent(l) => l.kind,
        }
    }
    pub(super) fn sampling(&self) -> ReferenceSampling {
        match self {
            Self::Here(c) => c.as_dyn().sampling(),
            Self::Lent(l) => l.sampling,
        }
    }
    pub(super) fn diagnostics(&self) -> Option<OuterDiagnostics> {
        match self {
            Self::Here(c) => c.as_dyn().diagnostics(),
            Self::Lent(l) => l.diagnostics,
        }
    }
    pub(super) fn here(&self) -> Option<&OuterVariant> {
        match self {
            Self::Here(c) => Some(c),
            Self::Lent(_) => None,
        }
    }
    /// Resets the controller, now or when it comes back.
    pub(super) fn reset(&mut self) {
        match self {
            Self::Here(c) => c.as_dyn_mut().reset(),
            Self::Lent(l) => l.reset = true,
        }
    }
    /// The MPC tuning, now or (the stack's, then) when it comes back. `Err` names a field the
    /// solver refused.
    pub(super) fn set_mpc_tuning(
        &mut self,
        mpc: &crate::control::outer::MpcTuning,
    ) -> Result<(), &'static str> {
        match self {
            Self::Here(c) => c.set_mpc_tuning(mpc),
            Self::Lent(l) => {
                l.retune = true;
                Ok(())
            }
        }
    }
    /// The geometric gains, now or (the stack's, then) when it comes back.
    pub(super) fn set_geometric_gains(&mut self, gains: crate::control::outer::GeometricGains) {
        match self {
            Self::Here(c) => c.set_geometric_gains(gains),
            Self::Lent(l) => l.retune = true,
        }
    }
    /// The lent job's command is no longer wanted.
    pub(super) fn unwant(&mut self) {
        if let Self::Lent(l) = self {
            l.wanted = false;
        }
    }
}

impl FlightStack {
    /// Hands every outer update but the geometric controller's out as an [`OuterJob`] (module
    /// docs); off by default, when the update runs inside [`FlightStack::tick`]. Turning it off
    /// while a job is out still takes that job back.
    pub fn set_outer_offload(&mut self, enabled: bool) {
        self.offload = enabled;
        if !enabled {
            self.job_due = None;
        }
    }

    /// True when this outer step's update goes out as a job.
    pub(super) fn offloads(&self) -> bool {
        self.offload && self.outer.kind() != OuterKind::Geometric
    }

    /// The update of the outer step at `now` from `state` goes out as a job, or, with the last job
    /// still out, is an overrun that the fallback flies.
    pub(super) fn offload_update(&mut self, now: TimeUs, state: &VehicleState) {
        match &mut self.outer {
            OuterSlot::Here(_) => self.job_due = Some(*state),
            OuterSlot::Lent(l) => {
                l.wanted = false;
                self.failsafe.note_outer_step(true);
                self.fly_fallback(now, state, ControlFault::Overrun);
            }
        }
    }

    /// The job the last tick made due, if any: the controller moves into it (module docs). Call
    /// it right after [`FlightStack::tick`].
    pub fn take_outer_job(&mut self) -> Option<OuterJob> {
        let state = self.job_due.take()?;
        let plan = super::plan_of(self.active, &self.onboard, &self.loaded)?.clone();
        let OuterSlot::Here(controller) = &self.outer else { return None };
        self.job_ticket = self.job_ticket.wrapping_add(1);
        let lent = Lent {
            ticket: self.job_ticket,
            kind: controller.kind(),
            sampling: controller.as_dyn().sampling(),
            diagnostics: controller.as_dyn().diagnostics(),
            state,
            wanted: true,
            reset: false,
            retune: false,
        };
        let OuterSlot::Here(controller) = core::mem::replace(&mut self.outer, OuterSlot::Lent(lent)) else {
            return None;
        };
        bump(&mut self.counters.outer_jobs);
        Some(OuterJob {
            ticket: self.job_ticket,
            issued: self.reference.time,
            controller,
            state,
            reference: self.reference,
            plan,
        })
    }

    /// Takes a solved job back (module docs): the controller goes home, and its command flies
    /// from the next tick on, if the stack still wants it; a fault is served by the fallback as
    /// inside the tick. A job from a controller the stack no longer has is dropped.
    pub fn return_outer_job(&mut self, solved: SolvedOuterJob, now: TimeUs) {
        let lent = match &self.outer {
            OuterSlot::Lent(l) if l.ticket == solved.ticket => *l,
            _ => {
                bump(&mut self.counters.outer_jobs_discarded);
                return;
            }
        };
        let SolvedOuterJob { mut controller, outcome, .. } = solved;
        if lent.reset {
            controller.as_dyn_mut().reset();
        }
        if lent.retune {
            let _ = controller.set_mpc_tuning(&self.config.mpc);
            controller.set_geometric_gains(self.config.geometric_gains_for(self.inner.kind()));
        }
        self.outer = OuterSlot::Here(controller);
        if !lent.wanted || !self.supervisor.mode().is_armed() {
            return;
        }
        self.failsafe.note_outer_step(outcome.is_err());
        match outcome {
            Ok(cmd) => self.thrust_rates = cmd,
            Err(fault) => self.fly_fallback(now, &lent.state, fault),
        }
    }
}

#[cfg(all(test, feature = "outer-mpctc", feature = "outer-geometric"))]
mod tests {
    use super::*;
    use crate::scheduler::{Selection, StackConfig};
    use crate::supervisor::FlightMode;
    use crate::variants::{EstimatorKind, InnerKind};
    use crate::vehicle::VehicleParams;

    const OVERRUN: usize = 3;

    fn at_rest(time: TimeUs) -> VehicleState {
        VehicleState { time, ..VehicleState::default() }
    }

    /// An MPCTC stack over PID on the truth estimator, offloading, armed and taking off to 1 m.
    fn offloading() -> FlightStack {
        let sel =
            Selection { outer: OuterKind::Mpctc, inner: InnerKind::Pid, estimator: EstimatorKind::Truth };
        let mut s = FlightStack::new(VehicleParams::reference(), StackConfig::default(), sel).unwrap();
        s.set_outer_offload(true);
        s.on_ground_truth(&at_rest(TimeUs(0)));
        s.arm(TimeUs(0)).unwrap();
        s.takeoff(TimeUs(0), Some(1.0)).unwrap();
        s
    }

    fn tick(s: &mut FlightStack, t_us: u64) {
        s.on_ground_truth(&at_rest(TimeUs(t_us)));
        s.tick(TimeUs(t_us));
    }

    /// The tick leaves the update to a job; the controller is out until it comes back, and its
    /// command flies from then on.
    #[test]
    fn an_offloaded_update_flies_once_its_job_is_back() {
        let mut s = offloading();
        tick(&mut s, 0);
        assert_eq!(s.thrust_rates().collective_thrust_n, 0.0, "not solved in the tick");
        let job = s.take_outer_job().expect("a job is due");
        assert_eq!((job.kind(), job.issued()), (OuterKind::Mpctc, TimeUs(0)));
        assert!(s.outer().is_none(), "the controller is out");
        assert_eq!(s.selection().outer, OuterKind::Mpctc, "still the selection while out");
        assert!(s.take_outer_job().is_none(), "one job per outer step");
        tick(&mut s, 1000);
        assert_eq!(s.thrust_rates().collective_thrust_n, 0.0, "the inner loop ticks on the last command");
        assert!(s.take_outer_job().is_none(), "no outer step at 1 ms");
        let solved = job.solve();
        let cmd = solved.outcome().expect("a solve");
        s.return_outer_job(solved, TimeUs(1500));
        assert_eq!(*s.thrust_rates(), cmd);
        assert!(cmd.collective_thrust_n > 1.0, "{cmd:?}");
        assert!(s.outer().is_some(), "the controller is back");
        assert!(s.outer_diagnostics().is_some_and(|d| d.iterations == 1));
        assert_eq!(s.counters().outer_jobs, 1);
        assert_eq!(s.counters().outer_fallbacks, 0);
    }

    /// A job still out at the next outer step is an overrun: the fallback flies that step, and the
    /// late command is not flown when it comes back (its controller is kept).
    #[test]
    fn a_job_out_at_the_next_outer_step_is_an_overrun_the_fallback_flies() {
        let mut s = offloading();
        tick(&mut s, 0);
        let job = s.take_outer_job().unwrap();
        tick(&mut s, 10_000);
        assert_eq!(s.counters().outer_faults[OVERRUN], 1);
        assert_eq!(s.counters().outer_fallbacks, 1);
        let fallback = *s.thrust_rates();
        assert!(fallback.collective_thrust_n > 1.0, "the geometric fallback climbs: {fallback:?}");
        assert!(s.take_outer_job().is_none(), "no second job while one is out");
        s.return_outer_job(job.solve(), TimeUs(12_000));
        assert_eq!(*s.thrust_rates(), fallback, "the late command is dropped");
        assert!(s.outer().is_some(), "the controller is back");
        tick(&mut s, 20_000);
        assert!(s.take_outer_job().is_some(), "the next step hands a job out again");
        assert_eq!(s.counters().outer_fallbacks, 1);
    }

    /// A solver that never answers: `FS_OUTER_FAULTS` overruns in a row switch to geometric and
    /// land.
    #[test]
    fn a_solver_that_never_answers_raises_the_outer_failure_failsafe() {
        let mut s = offloading();
        let limit = s.config().failsafe.outer_fault_limit;
        assert!(limit > 0);
        tick(&mut s, 0);
        let _lost = s.take_outer_job().unwrap();
        for k in 1..=u64::from(limit) + 1 {
            tick(&mut s, k * 10_000);
        }
        assert_eq!(s.selection().outer, OuterKind::Geometric);
        assert_eq!(s.mode(), FlightMode::Land);
        assert!(s.outer().is_some(), "geometric is here, never lent");
        assert!(s.take_outer_job().is_none());
    }

    /// Selecting another outer loop while a job is out replaces the lent one at once; the job is
    /// dropped when it comes back.
    #[test]
    fn a_switch_while_out_replaces_the_lent_controller() {
        let mut s = offloading();
        tick(&mut s, 0);
        let job = s.take_outer_job().unwrap();
        s.select(OuterKind::Geometric, InnerKind::Pid).unwrap();
        assert!(matches!(s.outer(), Some(OuterVariant::Geometric(_))));
        s.return_outer_job(job.solve(), TimeUs(1000));
        assert_eq!(s.counters().outer_jobs_discarded, 1);
        assert!(matches!(s.outer(), Some(OuterVariant::Geometric(_))));
        assert_eq!(s.thrust_rates().collective_thrust_n, 0.0, "the dropped job's command never flew");
        tick(&mut s, 10_000);
        assert!(s.take_outer_job().is_none(), "geometric is never lent");
        assert!(s.thrust_rates().collective_thrust_n > 1.0, "geometric flies inside the tick");
    }

    /// A retune while out reaches the controller when it comes back.
    #[test]
    fn a_retune_while_out_is_applied_on_return() {
        let mut s = offloading();
        tick(&mut s, 0);
        let job = s.take_outer_job().unwrap();
        let mut config = *s.config();
        config.mpc.weights.contour *= 2.0;
        s.retune(&config).unwrap();
        s.return_outer_job(job.solve(), TimeUs(1000));
        let Some(OuterVariant::Mpctc(c)) = s.outer() else { panic!("MPCTC is back") };
        assert_eq!(c.tuning().weights.contour, config.mpc.weights.contour);
    }

    /// A job that comes back after the motors stopped brings its controller only.
    #[test]
    fn a_job_back_after_a_kill_brings_its_controller_only() {
        let mut s = offloading();
        tick(&mut s, 0);
        let job = s.take_outer_job().unwrap();
        s.kill(TimeUs(500));
        s.return_outer_job(job.solve(), TimeUs(1000));
        assert_eq!(s.thrust_rates().collective_thrust_n, 0.0);
        assert!(s.outer().is_some());
        assert_eq!(s.counters().outer_jobs_discarded, 0);
    }
}
