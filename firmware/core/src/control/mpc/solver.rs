//! The Gauss–Newton solver: linearise, sweep back, sweep forward, as many times as allowed.
//!
//! One iteration is [`linearize`] (rollout, Jacobians, cost model), [`backward_sweep`] (Riccati
//! gains, KKT residual; `μ` grows ×10 until `Q_uu` factorises) and [`forward_sweep`] (clamped
//! closed-loop rollout). The first iteration takes the full step, as a real-time iteration does,
//! unless it raises the cost by more than `divergence_ratio`; later ones backtrack (Armijo, halving
//! up to [`MAX_BACKTRACKS`] times) when `line_search` is on. A failed solve keeps the previous
//! inputs, so the caller can fly its shifted plan.
//!
//! The solver owns its [`Solution`], [`Cache`] and [`Workspace`], all fixed-size for the compile-time
//! maximum horizon `N`; nothing is allocated.

use super::cache::Cache;
use super::cost::Cost;
use super::dynamics::{Dynamics, StateJacobianShape};
use super::forward::forward_sweep;
use super::layout::{InputVec, StateVec};
use super::linearization::linearize;
use super::riccati::backward_sweep;
use super::settings::{SettingsError, SolverSettings};
use super::solution::{Solution, SolveReport, SolveStatus};
use super::workspace::Workspace;

/// Step halvings a line search tries before it gives up.
pub const MAX_BACKTRACKS: usize = 6;
/// Armijo's sufficient-decrease fraction of the predicted decrease.
const ARMIJO: f32 = 1e-4;

/// The solver for a horizon of at most `N` stages.
#[derive(Clone, Debug)]
pub struct Solver<const N: usize> {
    settings: SolverSettings,
    cache: Cache<N>,
    workspace: Workspace<N>,
    solution: Solution<N>,
}

impl<const N: usize> Solver<N> {
    /// A solver with `settings`, its inputs all zero (see [`Solver::set_inputs`]).
    pub fn new(settings: SolverSettings) -> Result<Self, SettingsError> {
        settings.validate(N)?;
        Ok(Self {
            settings,
            cache: Cache::default(),
            workspace: Workspace::default(),
            solution: Solution::new(settings.horizon),
        })
    }

    /// The settings in force.
    pub fn settings(&self) -> &SolverSettings {
        &self.settings
    }

    /// Replaces the settings between solves; a longer horizon repeats the last input. Refused
    /// settings change nothing.
    pub fn set_settings(&mut self, settings: SolverSettings) -> Result<(), SettingsError> {
        settings.validate(N)?;
        let old = self.solution.horizon;
        if settings.horizon > old && old > 0 {
            let last = self.solution.u[old - 1];
            for u in &mut self.solution.u[old..settings.horizon] {
                *u = last;
            }
        }
        self.solution.horizon = settings.horizon;
        self.settings = settings;
        Ok(())
    }

    /// Sets every input of the plan (a cold start, e.g. from the reference feed-forward).
    pub fn set_inputs(&mut self, mut input: impl FnMut(usize) -> InputVec) {
        for (k, u) in self.solution.u.iter_mut().enumerate() {
            *u = input(k);
        }
    }

    /// The time-shifted warm start: moves the plan `stages` stages (fractional) earlier,
    /// interpolating linearly between inputs, and fills the end with `tail` (typically the newest
    /// reference's feed-forward). `stages ≤ 0` or non-finite does nothing.
    pub fn shift(&mut self, stages: f32, tail: &InputVec) {
        if !(stages.is_finite() && stages > 0.0) {
            return;
        }
        let h = self.solution.horizon;
        let old = self.solution.u;
        let at = |i: usize| if i < h { old[i] } else { *tail };
        for k in 0..h {
            let t = k as f32 + stages;
            let i = libm::floorf(t);
            let frac = t - i;
            let i = if i > (N + 1) as f32 { N + 1 } else { i as usize };
            self.solution.u[k] = at(i) + (at(i + 1) - at(i)) * frac;
        }
    }

    /// Solves from `x0`, warm-started from the current plan.
    pub fn solve<D: Dynamics, C: Cost>(&mut self, x0: &StateVec, dynamics: &D, cost: &C) -> SolveReport {
        let settings = self.settings;
        let h = settings.horizon;
        let saved = self.solution.u;
        let mut report = SolveReport { regularization: settings.regularization, ..SolveReport::default() };
        if !x0.iter().all(|v| v.is_finite()) {
            return self.fail(report, SolveStatus::NonFinite, &saved);
        }
        self.solution.x0 = *x0;
        self.solution.horizon = h;
        let mut cost_now = linearize(&mut self.solution, &mut self.cache, dynamics, cost, &settings);
        report.initial_cost = cost_now;
        if !cost_now.is_finite() {
            return self.fail(report, SolveStatus::NonFinite, &saved);
        }
        report.status = SolveStatus::IterationLimit;
        for iteration in 0..settings.max_iterations {
            if iteration > 0 {
                cost_now = linearize(&mut self.solution, &mut self.cache, dynamics, cost, &settings);
            }
            let Some((kkt, mu)) = self.factorize(h, dynamics.state_jacobian_shape(), &settings) else {
                return self.fail(report, SolveStatus::Singular, &saved);
            };
            report.kkt = kkt;
            report.regularization = mu;
            if !kkt.is_finite() {
                return self.fail(report, SolveStatus::NonFinite, &saved);
            }
            match self.step(iteration, cost_now, dynamics, cost, &settings) {
                Ok((new_cost, alpha)) => {
                    self.accept(h);
                    cost_now = new_cost;
                    report.step = alpha;
                    report.iterations = iteration + 1;
                }
                Err(status) if iteration == 0 => return self.fail(report, status, &saved),
                // A later iteration that cannot improve leaves the last accepted plan.
                Err(_) => break,
            }
            if kkt < settings.kkt_tolerance {
                report.status = SolveStatus::Converged;
                break;
            }
        }
        report.cost = cost_now;
        self.solution.report = report;
        report
    }

    /// The backward sweep, raising `μ` ×10 until `Q_uu` factorises: `(kkt, μ)`, or `None`.
    fn factorize(
        &mut self,
        h: usize,
        shape: StateJacobianShape,
        settings: &SolverSettings,
    ) -> Option<(f32, f32)> {
        let mut mu = settings.regularization;
        loop {
            if let Ok(kkt) = backward_sweep(h, &self.cache, shape, mu, &mut self.workspace) {
                return Some((kkt, mu));
            }
            mu = (mu * 10.0).max(1e-6);
            if mu > settings.max_regularization {
                return None;
            }
        }
    }

    /// The forward sweep with the step rule of the module docs: `(cost, α)` or why none was taken.
    fn step<D: Dynamics, C: Cost>(
        &mut self,
        iteration: u8,
        cost_now: f32,
        dynamics: &D,
        cost: &C,
        settings: &SolverSettings,
    ) -> Result<(f32, f32), SolveStatus> {
        let search = settings.line_search && iteration > 0;
        let mut alpha = 1.0f32;
        for _ in 0..=(if search { MAX_BACKTRACKS } else { 0 }) {
            let new_cost =
                forward_sweep(&self.solution, &mut self.workspace, alpha, dynamics, cost, settings);
            if search {
                let (first, second) = self.workspace.expected;
                let predicted = alpha * first + alpha * alpha * second;
                if new_cost.is_finite() && new_cost <= cost_now + ARMIJO * predicted.min(0.0) {
                    return Ok((new_cost, alpha));
                }
                alpha *= 0.5;
            } else if !new_cost.is_finite() {
                return Err(SolveStatus::NonFinite);
            } else if new_cost > settings.divergence_ratio * cost_now.max(1e-6) {
                return Err(SolveStatus::Diverged);
            } else {
                return Ok((new_cost, alpha));
            }
        }
        Err(SolveStatus::Diverged)
    }

    fn accept(&mut self, h: usize) {
        self.solution.u[..h].copy_from_slice(&self.workspace.candidate_u[..h]);
        self.solution.x[..h].copy_from_slice(&self.workspace.candidate_x[..h]);
    }

    fn fail(&mut self, mut report: SolveReport, status: SolveStatus, saved: &[InputVec; N]) -> SolveReport {
        self.solution.u = *saved;
        report.status = status;
        report.cost = report.initial_cost;
        self.solution.report = report;
        report
    }

    /// The current plan.
    pub fn solution(&self) -> &Solution<N> {
        &self.solution
    }
    /// The linearisation of the last iteration.
    pub fn cache(&self) -> &Cache<N> {
        &self.cache
    }
}
