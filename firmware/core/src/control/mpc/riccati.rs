//! Step 2: the Riccati backward sweep on the linear-quadratic subproblem.
//!
//! With the value function `V_{k+1}(δx) = ½ δxᵀ P δx + pᵀ δx` (`P_h = H_h`, `p_h = g_h`):
//!
//! ```text
//! Q_x  = g_x + Aᵀ p          Q_u  = g_u + Bᵀ p
//! Q_xx = H_xx + Aᵀ P A       Q_uu = H_uu + Bᵀ P B + μ I       Q_ux = H_ux + Bᵀ P A
//! K = −Q_uu⁻¹ Q_ux           d = −Q_uu⁻¹ Q_u                   (Cholesky of Q_uu)
//! P ← Q_xx + Q_uxᵀ K         p ← Q_x + Q_uxᵀ d
//! ```
//!
//! `μ` is a Levenberg–Marquardt term: when `Q_uu` is not positive definite the sweep fails and the
//! caller retries with a larger `μ`. Stage 0 needs only `K_0` and `d_0` (`x_0` is fixed), so its
//! `P` update is skipped.
//!
//! Alongside, the sweep propagates the adjoint of the reduced cost along the *current* plan,
//! `λ_h = g_h`, `λ_k = g_x,k + A_kᵀ λ_{k+1}`, whose input gradient `g_u,k + B_kᵀ λ_{k+1}` is
//! `∂J/∂u_k` exactly: its largest entry is the solve's KKT residual.

use super::cache::Cache;
use super::layout::{MatUU, MatUX, MatXX, StateVec};
use super::workspace::Workspace;
use nalgebra::Cholesky;

/// `Q_uu` was not positive definite at this regularisation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NotPositiveDefinite;

/// Runs the sweep over `h` stages, writing the gains into `ws`; returns the KKT residual.
pub fn backward_sweep<const N: usize>(
    h: usize,
    cache: &Cache<N>,
    mu: f32,
    ws: &mut Workspace<N>,
) -> Result<f32, NotPositiveDefinite> {
    let mut p_mat: MatXX = cache.terminal.hxx;
    let mut p_vec: StateVec = cache.terminal.gx;
    let mut adjoint: StateVec = cache.terminal.gx;
    let mut kkt = 0.0f32;
    let (mut first, mut second) = (0.0, 0.0);
    for k in (0..h).rev() {
        let (a, b, q) = (&cache.a[k], &cache.b[k], &cache.stage[k]);
        let grad_u = q.gu + b.tr_mul(&adjoint);
        kkt = kkt.max(grad_u.amax());
        if k > 0 {
            adjoint = q.gx + a.tr_mul(&adjoint);
        }

        let pa = p_mat * a;
        let pb = p_mat * b;
        let q_u = q.gu + b.tr_mul(&p_vec);
        let q_uu: MatUU = q.huu + b.tr_mul(&pb) + MatUU::identity() * mu;
        let q_ux: MatUX = q.hux + b.tr_mul(&pa);
        let chol = Cholesky::new(q_uu).ok_or(NotPositiveDefinite)?;
        let gain = -chol.solve(&q_ux);
        let feedforward = -chol.solve(&q_u);
        first += feedforward.dot(&q_u);
        second += 0.5 * feedforward.dot(&(q_uu * feedforward));
        ws.gain[k] = gain;
        ws.feedforward[k] = feedforward;
        if k > 0 {
            let q_x = q.gx + a.tr_mul(&p_vec);
            let q_xx = q.hxx + a.tr_mul(&pa);
            p_mat = q_xx + q_ux.tr_mul(&gain);
            p_mat = (p_mat + p_mat.transpose()) * 0.5;
            p_vec = q_x + q_ux.tr_mul(&feedforward);
        }
    }
    ws.expected = (first, second);
    if kkt.is_finite() { Ok(kkt) } else { Ok(f32::INFINITY) }
}
