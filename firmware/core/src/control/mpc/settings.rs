//! What the solver is asked to do: horizon, iterations, regularisation, bounds, tolerances.
//!
//! Settings are plain values, checked once by [`SolverSettings::validate`] and applied between
//! solves ([`super::Solver::set_settings`]); a refused set changes nothing.

use super::bound_penalty::InputBounds;
use super::layout::InputVec;

/// Solver settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverSettings {
    /// Stages solved, `1 ..= N` (the compile-time maximum of the solver).
    pub horizon: usize,
    /// Stage length [s] (fixed per solve; the dynamics carry it too).
    pub dt_s: f32,
    /// Gauss–Newton iterations per solve; 1 is the real-time iteration.
    pub max_iterations: u8,
    /// Initial Levenberg–Marquardt term added to `Q_uu` in the backward sweep.
    pub regularization: f32,
    /// The largest it may grow to (×10 per failed factorisation) before the solve fails.
    pub max_regularization: f32,
    /// A solve has converged once the largest input gradient of the reduced cost is below this.
    pub kkt_tolerance: f32,
    /// Backtracking line search on the real cost (from the second iteration: the real-time
    /// iteration takes the full step, as real-time iteration schemes do).
    pub line_search: bool,
    /// A full step whose cost exceeds this many times the cost it started from is a divergence.
    pub divergence_ratio: f32,
    /// Input bounds: the forward sweep clamps to them.
    pub bounds: InputBounds,
    /// The penalty starts this fraction of each input's range inside its bounds, so the plan bends
    /// away from a bound before the clamp has to cut it (a plan on the clamp would see neither the
    /// bound nor the penalty).
    pub penalty_margin: f32,
    /// Weight of the cubic bound penalty.
    pub bound_penalty: f32,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            horizon: 20,
            dt_s: 0.05,
            max_iterations: 1,
            regularization: 1e-6,
            max_regularization: 1e3,
            kkt_tolerance: 1e-3,
            line_search: true,
            divergence_ratio: 1e4,
            bounds: InputBounds {
                lower: InputVec::new(0.5, -10.0, -10.0, -6.0),
                upper: InputVec::new(48.0, 10.0, 10.0, 6.0),
            },
            penalty_margin: 0.05,
            bound_penalty: 1000.0,
        }
    }
}

/// A setting out of range: the field and what is allowed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SettingsError {
    /// The field.
    pub field: &'static str,
    /// What it may be.
    pub allowed: &'static str,
}

impl core::fmt::Display for SettingsError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "MPC setting '{}' {}", self.field, self.allowed)
    }
}

impl SolverSettings {
    /// The bounds the penalty acts on: [`bounds`](Self::bounds) shrunk by the margin.
    pub fn penalty_bounds(&self) -> InputBounds {
        self.bounds.shrunk(self.penalty_margin)
    }

    /// Checks every field; `max_horizon` is the solver's compile-time `N`.
    pub fn validate(&self, max_horizon: usize) -> Result<(), SettingsError> {
        let err = |field, allowed| Err(SettingsError { field, allowed });
        if self.horizon == 0 || self.horizon > max_horizon {
            return err("horizon", "must be between 1 and the compiled-in maximum");
        }
        if !(self.dt_s.is_finite() && self.dt_s > 0.0) {
            return err("dt_s", "must be finite and > 0");
        }
        if self.max_iterations == 0 {
            return err("max_iterations", "must be at least 1");
        }
        if !(self.regularization.is_finite() && self.regularization >= 0.0) {
            return err("regularization", "must be finite and ≥ 0");
        }
        if !(self.max_regularization.is_finite() && self.max_regularization >= self.regularization) {
            return err("max_regularization", "must be finite and ≥ regularization");
        }
        if !(self.kkt_tolerance.is_finite() && self.kkt_tolerance > 0.0) {
            return err("kkt_tolerance", "must be finite and > 0");
        }
        if !(self.divergence_ratio.is_finite() && self.divergence_ratio > 1.0) {
            return err("divergence_ratio", "must be finite and > 1");
        }
        if !self.bounds.is_valid() {
            return err("bounds", "must be finite with every lower bound below its upper bound");
        }
        if !(self.penalty_margin.is_finite() && (0.0..0.5).contains(&self.penalty_margin)) {
            return err("penalty_margin", "must be in [0, 0.5)");
        }
        if !(self.bound_penalty.is_finite() && self.bound_penalty >= 0.0) {
            return err("bound_penalty", "must be finite and ≥ 0");
        }
        Ok(())
    }
}
