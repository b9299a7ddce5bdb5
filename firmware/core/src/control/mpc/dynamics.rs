//! The discrete dynamics the solver works with: `x_{k+1} = F(x_k, u_k)` and its exact Jacobians.
//!
//! [`Rk4Quadrotor`] is the flight model: one classic RK4 step of the continuous [`QuadrotorModel`]
//! per stage, then the quaternion is normalised. Its sensitivities are propagated *through* the four
//! RK4 stages and the normalisation, so `A = ∂F/∂x` and `B = ∂F/∂u` are the derivatives of the very
//! map the rollout evaluates. (The published solver rolls out with RK4 but linearises with an Euler
//! step, `A ≈ I + dt ∂f/∂x`; at `dt = 50 ms` and 10 rad/s that model mismatch is first order in
//! `dt ω`, and Gauss–Newton then converges to a point that is not stationary for the problem it
//! rolls out.) With `S = [∂/∂x | ∂/∂u]`, `E = [I | 0]` and `h = dt`:
//!
//! ```text
//! x₁ = x                 D₁ = J(x₁) E + [0 | J_u(x₁)]
//! x₂ = x + h/2 k₁        D₂ = J(x₂) (E + h/2 D₁) + [0 | J_u(x₂)]
//! x₃ = x + h/2 k₂        D₃ = J(x₃) (E + h/2 D₂) + [0 | J_u(x₃)]
//! x₄ = x + h k₃          D₄ = J(x₄) (E + h D₃) + [0 | J_u(x₄)]
//! x⁺ = x + h/6 (k₁ + 2k₂ + 2k₃ + k₄)     S⁺ = E + h/6 (D₁ + 2D₂ + 2D₃ + D₄)
//! q ← q⁺/‖q⁺‖                            S_q ← (I − q̂ q̂ᵀ)/‖q⁺‖ · S⁺_q
//! ```
//!
//! Each `J(·) M` is done block by block ([`ContinuousJacobian::times`]); that is the cost that
//! dominates a linearisation. Nothing in `f` depends on the position, so `∂F/∂p = [I; 0; 0]`
//! exactly and the sensitivities carry only the 11 other columns `(q, v, T, ω)`.

use super::layout::{InputVec, MatXU, MatXX, NU, NX, Q, StateVec, V};
use super::model::QuadrotorModel;
use nalgebra::{Matrix4, SMatrix, Vector4};

/// Which entries of `A = ∂F/∂x` can be non-zero, so the Riccati sweep can skip the rest.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StateJacobianShape {
    /// Any.
    Dense,
    /// The quadrotor's, over the blocks `(p, q, v)`: nothing depends on the position and the
    /// attitude depends on neither position nor velocity, so
    /// `A = [[I, A_pq, A_pv], [0, A_qq, 0], [0, A_vq, A_vv]]`.
    Quadrotor,
}

/// Discrete dynamics.
pub trait Dynamics {
    /// `x_{k+1} = F(x_k, u_k)`.
    fn step(&self, x: &StateVec, u: &InputVec) -> StateVec;
    /// `F(x, u)`, `∂F/∂x` and `∂F/∂u`.
    fn linearize(&self, x: &StateVec, u: &InputVec) -> (StateVec, MatXX, MatXU);
    /// The sparsity every `∂F/∂x` of these dynamics has.
    fn state_jacobian_shape(&self) -> StateJacobianShape {
        StateJacobianShape::Dense
    }
}

/// RK4 on the quadrotor model with quaternion normalisation (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rk4Quadrotor {
    /// The continuous model.
    pub model: QuadrotorModel,
    /// Step [s].
    pub dt_s: f32,
}

/// Columns of the sensitivities: `q` (4), `v` (3), then the inputs `T`, `ω` (4).
const SENS: usize = 4 + 3 + NU;
/// First input column of the sensitivities.
const SENS_U: usize = 7;
type Sensitivity = SMatrix<f32, NX, SENS>;

impl Rk4Quadrotor {
    /// One RK4 step of `dt_s` (any length: the delay compensation predicts over a solve time).
    pub fn step_for(&self, x: &StateVec, u: &InputVec, dt_s: f32) -> StateVec {
        let f = |x: &StateVec| self.model.derivative(x, u);
        let k1 = f(x);
        let k2 = f(&(x + k1 * (0.5 * dt_s)));
        let k3 = f(&(x + k2 * (0.5 * dt_s)));
        let k4 = f(&(x + k3 * dt_s));
        let mut next = x + (k1 + (k2 + k3) * 2.0 + k4) * (dt_s / 6.0);
        normalise_quaternion(&mut next);
        next
    }
}

impl Dynamics for Rk4Quadrotor {
    fn step(&self, x: &StateVec, u: &InputVec) -> StateVec {
        self.step_for(x, u, self.dt_s)
    }

    fn linearize(&self, x: &StateVec, u: &InputVec) -> (StateVec, MatXX, MatXU) {
        let h = self.dt_s;
        // E = ∂x/∂(q, v): ones at (Q + i, i) and (V + i, 4 + i).
        let mut e = Sensitivity::zeros();
        for i in 0..4 {
            e[(Q + i, i)] = 1.0;
        }
        for i in 0..3 {
            e[(V + i, 4 + i)] = 1.0;
        }
        let stage = |x: &StateVec, seed: &Sensitivity| {
            let (k, j) = self.model.linearize(x, u);
            let mut d = j.times(seed);
            j.add_input_jacobian(&mut d, SENS_U);
            (k, d)
        };
        // D₁ = J(x) E needs no product: E only picks the q and v columns of J.
        let (k1, d1) = {
            let (k, j) = self.model.linearize(x, u);
            let mut d = Sensitivity::zeros();
            for i in 0..3 {
                d[(i, 4 + i)] = 1.0;
            }
            d.fixed_view_mut::<4, 4>(Q, 0).copy_from(&j.kin_q);
            d.fixed_view_mut::<3, 4>(V, 0).copy_from(&j.acc_q);
            if let Some(acc_v) = &j.acc_v {
                d.fixed_view_mut::<3, 3>(V, 4).copy_from(acc_v);
            }
            j.add_input_jacobian(&mut d, SENS_U);
            (k, d)
        };
        let (k2, d2) = stage(&(x + k1 * (0.5 * h)), &(e + d1 * (0.5 * h)));
        let (k3, d3) = stage(&(x + k2 * (0.5 * h)), &(e + d2 * (0.5 * h)));
        let (k4, d4) = stage(&(x + k3 * h), &(e + d3 * h));
        let mut next = x + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
        let mut s = e + (d1 + (d2 + d3) * 2.0 + d4) * (h / 6.0);
        let n = normalise_quaternion(&mut next);
        if n > 0.0 {
            let q = Vector4::new(next[Q], next[Q + 1], next[Q + 2], next[Q + 3]);
            let proj = (Matrix4::identity() - q * q.transpose()) * (1.0 / n);
            let rows = proj * s.fixed_rows::<4>(Q);
            s.fixed_rows_mut::<4>(Q).copy_from(&rows);
        }
        let mut a = MatXX::identity();
        a.fixed_columns_mut::<4>(Q).copy_from(&s.fixed_columns::<4>(0));
        a.fixed_columns_mut::<3>(V).copy_from(&s.fixed_columns::<3>(4));
        (next, a, s.fixed_columns::<NU>(SENS_U).into_owned())
    }

    fn state_jacobian_shape(&self) -> StateJacobianShape {
        StateJacobianShape::Quadrotor
    }
}

/// Normalises the quaternion part of `x` in place and returns its norm before (0 if it was too small
/// to normalise, in which case it is left alone).
pub fn normalise_quaternion(x: &mut StateVec) -> f32 {
    let mut q = x.fixed_rows_mut::<4>(Q);
    let n = q.norm();
    if n > 1e-9 && n.is_finite() {
        q /= n;
        n
    } else {
        0.0
    }
}

/// Linear dynamics `x_{k+1} = A x_k + B u_k + c`, for tests of the solver against a dense KKT solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearDynamics {
    /// `A`.
    pub a: MatXX,
    /// `B`.
    pub b: MatXU,
    /// `c`.
    pub c: StateVec,
    /// The shape `A` is declared to have (it must have it).
    pub shape: StateJacobianShape,
}

impl Dynamics for LinearDynamics {
    fn step(&self, x: &StateVec, u: &InputVec) -> StateVec {
        self.a * x + self.b * u + self.c
    }
    fn linearize(&self, x: &StateVec, u: &InputVec) -> (StateVec, MatXX, MatXU) {
        (self.step(x, u), self.a, self.b)
    }
    fn state_jacobian_shape(&self) -> StateJacobianShape {
        self.shape
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::mpc::finite_difference::jacobian;
    use crate::vehicle::VehicleParams;
    use approx::assert_relative_eq;

    fn point() -> (StateVec, InputVec) {
        let mut x = StateVec::zeros();
        x.copy_from_slice(&[0.5, -1.0, 2.0, 0.9, 0.2, -0.3, 0.15, 6.0, -3.0, 1.5]);
        let n = normalise_quaternion(&mut x);
        assert!(n > 0.0);
        (x, InputVec::new(9.0, 1.2, -0.7, 0.4))
    }

    #[test]
    fn sensitivities_are_those_of_the_rollout() {
        let (x, u) = point();
        for drag in [false, true] {
            let f = Rk4Quadrotor {
                model: QuadrotorModel::of_vehicle(&VehicleParams::default(), drag),
                dt_s: 0.05,
            };
            let (next, a, b) = f.linearize(&x, &u);
            assert_relative_eq!(next, f.step(&x, &u), epsilon = 1e-6);
            let fd = jacobian(|x, u| f.step(x, u), &x, &u, 1e-3);
            for i in 0..NX + NU {
                let col = if i < NX { a.column(i).into_owned() } else { b.column(i - NX).into_owned() };
                assert_relative_eq!(fd.column(i).into_owned(), col, epsilon = 2e-3, max_relative = 5e-3);
            }
        }
    }

    #[test]
    fn rollout_keeps_the_quaternion_unit_and_agrees_with_fine_steps() {
        let (x, u) = point();
        let f =
            Rk4Quadrotor { model: QuadrotorModel::of_vehicle(&VehicleParams::default(), false), dt_s: 0.05 };
        let coarse = f.step(&x, &u);
        let mut fine = x;
        for _ in 0..50 {
            fine = f.step_for(&fine, &u, 0.001);
        }
        assert_relative_eq!(coarse.fixed_rows::<4>(Q).norm(), 1.0, epsilon = 1e-6);
        assert_relative_eq!(coarse, fine, epsilon = 1e-3);
    }
}
