//! Step 3: the forward sweep. The new inputs close the loop around the old plan with the Riccati
//! gains, and are clamped into their bounds; the states are the nonlinear rollout of those inputs:
//!
//! ```text
//! u_k = clamp(ū_k + α d_k + K_k (x_k − x̄_k)),   x_{k+1} = F(x_k, u_k),   x_0 = x̄_0
//! ```

use super::bound_penalty;
use super::cost::Cost;
use super::dynamics::Dynamics;
use super::settings::SolverSettings;
use super::solution::Solution;
use super::workspace::Workspace;

/// Writes the candidate plan for step `alpha` into `ws` and returns its cost (non-finite when any
/// state, input or cost term is).
pub fn forward_sweep<const N: usize, D: Dynamics, C: Cost>(
    plan: &Solution<N>,
    ws: &mut Workspace<N>,
    alpha: f32,
    dynamics: &D,
    cost: &C,
    settings: &SolverSettings,
) -> f32 {
    let h = plan.horizon;
    let penalty = settings.penalty_bounds();
    let mut total = 0.0;
    let mut x = plan.x0;
    for k in 0..h {
        let reference = plan.state(k);
        let du = ws.feedforward[k] * alpha + ws.gain[k] * (x - reference);
        let u = settings.bounds.clamp(&(plan.u[k] + du));
        total += cost.stage(k, &x, &u) + bound_penalty::value(&penalty, settings.bound_penalty, &u);
        let next = dynamics.step(&x, &u);
        ws.candidate_u[k] = u;
        ws.candidate_x[k] = next;
        x = next;
    }
    total += cost.terminal(h, &x);
    if x.iter().all(|v| v.is_finite()) { total } else { f32::NAN }
}
