//! What a solve produces: the planned inputs and states, and how the solve went.

use super::layout::{InputVec, StateVec};

/// How a solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SolveStatus {
    /// The input gradient fell below the tolerance.
    Converged,
    /// The iteration budget ran out first (the normal end of a real-time iteration).
    #[default]
    IterationLimit,
    /// No step decreased the cost (line search), or a full step blew it up; the previous plan is kept.
    Diverged,
    /// A state, input, cost or gain was NaN or infinite; the previous plan is kept.
    NonFinite,
    /// `Q_uu` could not be factorised within the largest regularisation; the previous plan is kept.
    Singular,
}

impl SolveStatus {
    /// True when the plan may be flown.
    pub fn is_usable(self) -> bool {
        matches!(self, SolveStatus::Converged | SolveStatus::IterationLimit)
    }
    /// A short name for logs and telemetry.
    pub const fn name(self) -> &'static str {
        match self {
            SolveStatus::Converged => "converged",
            SolveStatus::IterationLimit => "iteration limit",
            SolveStatus::Diverged => "diverged",
            SolveStatus::NonFinite => "non-finite",
            SolveStatus::Singular => "singular",
        }
    }
}

/// Convergence metrics of one solve.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SolveReport {
    /// How it ended.
    pub status: SolveStatus,
    /// Gauss–Newton iterations run.
    pub iterations: u8,
    /// Cost of the warm start, rolled out from this solve's initial state.
    pub initial_cost: f32,
    /// Cost of the plan kept.
    pub cost: f32,
    /// KKT residual at the last linearisation: `max_k ‖∂J/∂u_k‖_∞` of the reduced (single-shooting)
    /// cost. With no active clamp this is the first-order optimality error of the plan linearised.
    pub kkt: f32,
    /// The regularisation the last backward sweep needed.
    pub regularization: f32,
    /// The step length the last forward sweep took.
    pub step: f32,
}

/// The plan: `x_0 … x_h` and `u_0 … u_{h−1}` for the horizon `h` solved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution<const N: usize> {
    /// Stages in the plan.
    pub horizon: usize,
    /// `x_0`, the initial state.
    pub x0: StateVec,
    /// `x_{k+1}` at index `k`.
    pub x: [StateVec; N],
    /// `u_k` at index `k`.
    pub u: [InputVec; N],
    /// How the solve went.
    pub report: SolveReport,
}

impl<const N: usize> Solution<N> {
    /// An empty plan.
    pub fn new(horizon: usize) -> Self {
        Self {
            horizon,
            x0: StateVec::zeros(),
            x: [StateVec::zeros(); N],
            u: [InputVec::zeros(); N],
            report: SolveReport::default(),
        }
    }
    /// `x_k` for `k ≤ h` (clamped to the last state).
    pub fn state(&self, k: usize) -> &StateVec {
        if k == 0 || self.horizon == 0 { &self.x0 } else { &self.x[(k - 1).min(self.horizon - 1)] }
    }
    /// `u_k` for `k < h` (clamped to the last input).
    pub fn input(&self, k: usize) -> &InputVec {
        &self.u[k.min(self.horizon.max(1) - 1).min(N - 1)]
    }
}
