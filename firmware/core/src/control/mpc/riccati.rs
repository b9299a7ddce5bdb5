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
use super::dynamics::StateJacobianShape;
use super::layout::{MatUU, MatUX, MatXX, P, Q, StateVec, V};
use super::workspace::Workspace;
use nalgebra::Cholesky;

/// `Q_uu` was not positive definite at this regularisation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NotPositiveDefinite;

/// Runs the sweep over `h` stages, writing the gains into `ws`; returns the KKT residual.
pub fn backward_sweep<const N: usize>(
    h: usize,
    cache: &Cache<N>,
    shape: StateJacobianShape,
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

        let pa = times_a(shape, &p_mat, a);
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
            let q_xx = q.hxx + a_transpose_times(shape, a, &pa);
            p_mat = q_xx + q_ux.tr_mul(&gain);
            p_mat = (p_mat + p_mat.transpose()) * 0.5;
            p_vec = q_x + q_ux.tr_mul(&feedforward);
        }
    }
    ws.expected = (first, second);
    if kkt.is_finite() { Ok(kkt) } else { Ok(f32::INFINITY) }
}

/// `M A`, skipping the blocks of `A` its shape says are zero (the identity `∂p⁺/∂p` becomes a copy).
pub fn times_a(shape: StateJacobianShape, m: &MatXX, a: &MatXX) -> MatXX {
    match shape {
        StateJacobianShape::Dense => m * a,
        StateJacobianShape::Quadrotor => {
            let mut out = MatXX::zeros();
            out.fixed_columns_mut::<3>(P).copy_from(&m.fixed_columns::<3>(P));
            out.fixed_columns_mut::<4>(Q).copy_from(&(m * a.fixed_columns::<4>(Q)));
            let v = m.fixed_columns::<3>(P) * a.fixed_view::<3, 3>(P, V)
                + m.fixed_columns::<3>(V) * a.fixed_view::<3, 3>(V, V);
            out.fixed_columns_mut::<3>(V).copy_from(&v);
            out
        }
    }
}

/// `Aᵀ M`, skipping the blocks of `A` its shape says are zero.
pub fn a_transpose_times(shape: StateJacobianShape, a: &MatXX, m: &MatXX) -> MatXX {
    match shape {
        StateJacobianShape::Dense => a.tr_mul(m),
        StateJacobianShape::Quadrotor => {
            let mut out = MatXX::zeros();
            out.fixed_rows_mut::<3>(P).copy_from(&m.fixed_rows::<3>(P));
            out.fixed_rows_mut::<4>(Q).copy_from(&a.fixed_columns::<4>(Q).tr_mul(m));
            let v = a.fixed_view::<3, 3>(P, V).tr_mul(&m.fixed_rows::<3>(P))
                + a.fixed_view::<3, 3>(V, V).tr_mul(&m.fixed_rows::<3>(V));
            out.fixed_rows_mut::<3>(V).copy_from(&v);
            out
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::mpc::dynamics::{Dynamics, Rk4Quadrotor};
    use crate::control::mpc::layout::InputVec;
    use crate::control::mpc::model::QuadrotorModel;
    use crate::vehicle::VehicleParams;
    use approx::assert_relative_eq;

    #[test]
    fn structured_products_equal_the_dense_ones_on_a_quadrotor_jacobian() {
        let f =
            Rk4Quadrotor { model: QuadrotorModel::of_vehicle(&VehicleParams::default(), true), dt_s: 0.05 };
        let mut x = StateVec::zeros();
        x.copy_from_slice(&[0.5, -1.0, 2.0, 0.9, 0.2, -0.3, 0.15, 6.0, -3.0, 1.5]);
        x.fixed_rows_mut::<4>(Q).normalize_mut();
        let (_, a, _) = f.linearize(&x, &InputVec::new(9.0, 1.2, -0.7, 0.4));
        let m = MatXX::from_fn(|i, j| ((i * 7 + j * 3) % 11) as f32 - 5.0);
        let s = StateJacobianShape::Quadrotor;
        assert_relative_eq!(times_a(s, &m, &a), m * a, epsilon = 1e-4);
        assert_relative_eq!(a_transpose_times(s, &a, &m), a.tr_mul(&m), epsilon = 1e-4);
    }
}
