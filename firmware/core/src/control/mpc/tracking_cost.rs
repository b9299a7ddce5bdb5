//! The tracking costs of the two MPC outer loops: MPCTC's contour cost and the rigid-body NMPC's
//! quadratic cost. Both are sums of squared residuals, so their Gauss–Newton models are exact
//! gradients and `2 Jᵀ W J` Hessians (`docs/mpc.md` states the problem in full).
//!
//! Per stage `k`, with the reference `(p_r, v_r, q_r, u_r)`:
//!
//! - position: `eᵀ W_p e`, `e = p − p_r`. MPCTC splits `e` along the reference tangent
//!   `t̂ = v_r/‖v_r‖`: `W_p = w_c I + (w_l − w_c) t̂ t̂ᵀ`, i.e. `w_c` on the contour part and `w_l` on
//!   the lag part; below [`MIN_TANGENT_SPEED_MPS`] (hover, the ends of a rest-to-rest path) there is
//!   no tangent and `W_p = w_c I`. The quadratic cost uses `W_p = w_c I` everywhere.
//! - velocity: `w_v ‖v − v_r‖²`;
//! - attitude, tilt first: with `q_e = q_r* ⊗ q = L(q_r*) q` (linear in `q`), the residual is
//!   `M q`, `M` the vector rows of `L(q_r*)`, weighted `diag(w_tilt, w_tilt, w_yaw)`. For small errors
//!   `q_e ≈ (1, θ/2)`, so these are half the roll/pitch (tilt) and yaw errors in the reference's body
//!   axes; squares make the cost blind to the sign of `q`.
//! - input: `Σ_j w_u,j (u_j − u_r,j)²`.
//!
//! The terminal cost is the state part at the stage-`h` reference, times `s_N`.

use super::cost::{Cost, StageQuadratic, TerminalQuadratic};
use super::layout::{InputVec, MatXX, NU, P, Q, StateVec, V, position, quaternion, velocity};
use super::quaternion_ops::{conjugate, left_product_matrix};
use nalgebra::{Matrix3, Matrix3x4, Matrix4, Vector3, Vector4};

/// Below this reference speed the position cost has no tangent [m/s].
pub const MIN_TANGENT_SPEED_MPS: f32 = 0.1;

/// How the position error is weighted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PositionCost {
    /// Contour and lag weighted apart (MPCTC).
    Contour,
    /// One weight in every direction (the rigid-body NMPC's quadratic cost).
    Quadratic,
}

/// The cost weights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingWeights {
    /// `w_c`: contour error (or every direction, for the quadratic cost) [1/m²].
    pub contour: f32,
    /// `w_l`: lag error [1/m²].
    pub lag: f32,
    /// `w_v` [s²/m²].
    pub velocity: f32,
    /// `w_tilt` on the roll/pitch part of the attitude error.
    pub tilt: f32,
    /// `w_yaw` on the yaw part.
    pub yaw: f32,
    /// `w_T` on the thrust [1/N²].
    pub thrust: f32,
    /// `w_ω` on each body rate [s²/rad²].
    pub rate: Vector3<f32>,
    /// `s_N`, the terminal cost's scale.
    pub terminal_scale: f32,
}

impl Default for TrackingWeights {
    fn default() -> Self {
        // Chosen on the indoor time-optimal missions in SITL (docs/mpc.md): a stiff contour, a
        // lag weight two orders lower, light input tracking.
        Self {
            contour: 3000.0,
            lag: 20.0,
            velocity: 2.0,
            tilt: 20.0,
            yaw: 2.0,
            thrust: 0.01,
            rate: Vector3::new(0.1, 0.1, 0.05),
            terminal_scale: 5.0,
        }
    }
}

impl TrackingWeights {
    /// The first field that is negative or not finite, if any.
    pub fn invalid_field(&self) -> Option<&'static str> {
        let ok = |v: f32| v.is_finite() && v >= 0.0;
        let fields = [
            ("contour", self.contour),
            ("lag", self.lag),
            ("velocity", self.velocity),
            ("tilt", self.tilt),
            ("yaw", self.yaw),
            ("thrust", self.thrust),
            ("rate[0]", self.rate.x),
            ("rate[1]", self.rate.y),
            ("rate[2]", self.rate.z),
            ("terminal_scale", self.terminal_scale),
        ];
        fields.into_iter().find(|(_, v)| !ok(*v)).map(|(n, _)| n)
    }
}

/// The reference of one stage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StageReference {
    /// Position [m, world ENU].
    pub position_m: Vector3<f32>,
    /// Velocity [m/s, world ENU].
    pub velocity_mps: Vector3<f32>,
    /// Attitude `(w, x, y, z)`.
    pub attitude_wxyz: Vector4<f32>,
    /// Feed-forward input `(T [N], ω [rad/s])`.
    pub input: InputVec,
}

impl Default for StageReference {
    /// At the origin, level, no input.
    fn default() -> Self {
        Self {
            position_m: Vector3::zeros(),
            velocity_mps: Vector3::zeros(),
            attitude_wxyz: Vector4::new(1.0, 0.0, 0.0, 0.0),
            input: InputVec::zeros(),
        }
    }
}

/// One stage's reference, pre-processed into the matrices the cost uses.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Target {
    position: Vector3<f32>,
    position_weight: Matrix3<f32>,
    velocity: Vector3<f32>,
    /// `M`: the vector rows of `L(q_r*)`.
    attitude_rows: Matrix3x4<f32>,
    /// `2 Mᵀ W_att M`.
    attitude_hessian: Matrix4<f32>,
    input: InputVec,
}

impl Target {
    const ZERO: Self = Self {
        position: Vector3::new(0.0, 0.0, 0.0),
        position_weight: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        velocity: Vector3::new(0.0, 0.0, 0.0),
        attitude_rows: Matrix3x4::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        attitude_hessian: Matrix4::new(
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ),
        input: InputVec::new(0.0, 0.0, 0.0, 0.0),
    };
}

/// The tracking cost over a horizon of at most `N` stages.
#[derive(Clone, Debug)]
pub struct TrackingCost<const N: usize> {
    mode: PositionCost,
    weights: TrackingWeights,
    stages: [Target; N],
    terminal: Target,
}

impl<const N: usize> TrackingCost<N> {
    /// A cost with `weights` and no references yet (all at the origin).
    pub fn new(mode: PositionCost, weights: TrackingWeights) -> Self {
        Self { mode, weights, stages: [Target::ZERO; N], terminal: Target::ZERO }
    }
    /// The weights.
    pub fn weights(&self) -> &TrackingWeights {
        &self.weights
    }
    /// The position cost.
    pub fn mode(&self) -> PositionCost {
        self.mode
    }
    /// Replaces the weights (takes effect with the next [`set_references`](Self::set_references)).
    pub fn set_weights(&mut self, weights: TrackingWeights) {
        self.weights = weights;
    }

    /// Sets the references of stages `0 … h` (`h ≤ N`; stage `h` is the terminal one).
    pub fn set_references(&mut self, h: usize, mut reference: impl FnMut(usize) -> StageReference) {
        let h = h.min(N);
        for k in 0..h {
            self.stages[k] = self.target(&reference(k));
        }
        self.terminal = self.target(&reference(h));
    }

    fn target(&self, r: &StageReference) -> Target {
        let w = &self.weights;
        let speed = r.velocity_mps.norm();
        let position_weight = match self.mode {
            PositionCost::Contour if speed >= MIN_TANGENT_SPEED_MPS => {
                let t = r.velocity_mps / speed;
                Matrix3::identity() * w.contour + t * t.transpose() * (w.lag - w.contour)
            }
            _ => Matrix3::identity() * w.contour,
        };
        let l = left_product_matrix(&conjugate(&r.attitude_wxyz));
        let attitude_rows: Matrix3x4<f32> = l.fixed_rows::<3>(1).into_owned();
        let w_att = Matrix3::from_diagonal(&Vector3::new(w.tilt, w.tilt, w.yaw));
        Target {
            position: r.position_m,
            position_weight,
            velocity: r.velocity_mps,
            attitude_rows,
            attitude_hessian: attitude_rows.transpose() * w_att * attitude_rows * 2.0,
            input: r.input,
        }
    }

    fn input_weight(&self, j: usize) -> f32 {
        if j == 0 { self.weights.thrust } else { self.weights.rate[j - 1] }
    }

    fn state_cost(&self, t: &Target, x: &StateVec) -> f32 {
        let e = position(x) - t.position;
        let ev = velocity(x) - t.velocity;
        let ea = t.attitude_rows * quaternion(x);
        let w = &self.weights;
        e.dot(&(t.position_weight * e))
            + w.velocity * ev.norm_squared()
            + w.tilt * (ea.x * ea.x + ea.y * ea.y)
            + w.yaw * ea.z * ea.z
    }

    fn state_model(&self, t: &Target, x: &StateVec, scale: f32, gx: &mut StateVec, hxx: &mut MatXX) {
        let e = position(x) - t.position;
        let ev = velocity(x) - t.velocity;
        let q = quaternion(x);
        let w_v = self.weights.velocity;
        hxx.fill(0.0);
        gx.fixed_rows_mut::<3>(P).copy_from(&(t.position_weight * e * (2.0 * scale)));
        gx.fixed_rows_mut::<4>(Q).copy_from(&(t.attitude_hessian * q * scale));
        gx.fixed_rows_mut::<3>(V).copy_from(&(ev * (2.0 * w_v * scale)));
        hxx.fixed_view_mut::<3, 3>(P, P).copy_from(&(t.position_weight * (2.0 * scale)));
        hxx.fixed_view_mut::<4, 4>(Q, Q).copy_from(&(t.attitude_hessian * scale));
        hxx.fixed_view_mut::<3, 3>(V, V).fill_diagonal(2.0 * w_v * scale);
    }
}

impl<const N: usize> Cost for TrackingCost<N> {
    fn stage(&self, k: usize, x: &StateVec, u: &InputVec) -> f32 {
        let t = self.stages.get(k).unwrap_or(&self.terminal);
        let du = u - t.input;
        let mut sum = self.state_cost(t, x);
        for j in 0..NU {
            sum += self.input_weight(j) * du[j] * du[j];
        }
        sum
    }

    fn terminal(&self, _k: usize, x: &StateVec) -> f32 {
        self.weights.terminal_scale * self.state_cost(&self.terminal, x)
    }

    fn quadratize_stage(&self, k: usize, x: &StateVec, u: &InputVec, out: &mut StageQuadratic) {
        let t = self.stages.get(k).unwrap_or(&self.terminal);
        self.state_model(t, x, 1.0, &mut out.gx, &mut out.hxx);
        out.huu.fill(0.0);
        out.hux.fill(0.0);
        for j in 0..NU {
            let w = self.input_weight(j);
            out.gu[j] = 2.0 * w * (u[j] - t.input[j]);
            out.huu[(j, j)] = 2.0 * w;
        }
    }

    fn quadratize_terminal(&self, _k: usize, x: &StateVec, out: &mut TerminalQuadratic) {
        let s = self.weights.terminal_scale;
        let t = self.terminal;
        self.state_model(&t, x, s, &mut out.gx, &mut out.hxx);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn reference(speed: f32) -> StageReference {
        StageReference {
            position_m: Vector3::new(1.0, 2.0, 3.0),
            velocity_mps: Vector3::new(speed, 0.0, 0.0),
            attitude_wxyz: Vector4::new(0.9, 0.1, -0.2, 0.3).normalize(),
            input: InputVec::new(6.0, 0.1, 0.2, -0.1),
        }
    }

    #[test]
    fn contour_and_lag_are_weighted_apart() {
        let mut c = TrackingCost::<2>::new(
            PositionCost::Contour,
            TrackingWeights { contour: 100.0, lag: 1.0, ..Default::default() },
        );
        c.set_references(2, |_| reference(5.0));
        let mut x = StateVec::zeros();
        x.fixed_rows_mut::<3>(P).copy_from(&Vector3::new(1.0, 2.0, 3.0));
        x.fixed_rows_mut::<4>(Q).copy_from(&reference(5.0).attitude_wxyz);
        x[V] = 5.0;
        let u = reference(5.0).input;
        let base = c.stage(0, &x, &u);
        assert_relative_eq!(base, 0.0, epsilon = 1e-5);
        let mut lag = x;
        lag[P] += 0.1;
        let mut contour = x;
        contour[P + 1] += 0.1;
        assert_relative_eq!(c.stage(0, &lag, &u), 0.01, epsilon = 1e-5);
        assert_relative_eq!(c.stage(0, &contour, &u), 1.0, epsilon = 1e-4);
        // Hovering: no tangent, every direction gets the contour weight.
        c.set_references(2, |_| reference(0.0));
        let mut x0 = lag;
        x0[V] = 0.0;
        assert_relative_eq!(c.stage(0, &x0, &u), 1.0, epsilon = 1e-4);
    }

    #[test]
    fn gauss_newton_model_is_exact_for_the_squared_residuals() {
        for mode in [PositionCost::Contour, PositionCost::Quadratic] {
            let mut c = TrackingCost::<3>::new(mode, TrackingWeights::default());
            c.set_references(3, |k| reference(2.0 + k as f32));
            let mut x = StateVec::zeros();
            x.copy_from_slice(&[0.5, 2.5, 2.0, 0.8, 0.3, -0.1, 0.4, 1.0, 0.5, -0.5]);
            let u = InputVec::new(7.0, 0.5, -0.5, 0.2);
            let mut m = StageQuadratic::ZERO;
            c.quadratize_stage(1, &x, &u, &mut m);
            let mut tm = TerminalQuadratic::ZERO;
            c.quadratize_terminal(3, &x, &mut tm);
            // A sum of squares of affine residuals: value, gradient and Hessian are all exact, so
            // the model predicts the cost at a finite step exactly.
            let mut dx = StateVec::zeros();
            dx.copy_from_slice(&[0.1, -0.2, 0.05, 0.02, -0.03, 0.04, 0.01, 0.3, -0.1, 0.2]);
            let du = InputVec::new(0.4, -0.2, 0.1, 0.3);
            let predicted = c.stage(1, &x, &u)
                + m.gx.dot(&dx)
                + m.gu.dot(&du)
                + 0.5 * dx.dot(&(m.hxx * dx))
                + 0.5 * du.dot(&(m.huu * du));
            assert_relative_eq!(c.stage(1, &(x + dx), &(u + du)), predicted, max_relative = 1e-4);
            let predicted_t = c.terminal(3, &x) + tm.gx.dot(&dx) + 0.5 * dx.dot(&(tm.hxx * dx));
            assert_relative_eq!(c.terminal(3, &(x + dx)), predicted_t, max_relative = 1e-4);
        }
    }
}
