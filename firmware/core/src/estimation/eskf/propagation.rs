//! IMU propagation: the nominal state, the error-state transition `F` and the process noise `Q`.
//!
//! With a (possibly averaged) IMU input `f` (specific force, body) and `ω` (rate, body) over `Δt`,
//! `ā = f − b̂_a`, `ω̄ = ω − b̂_g`, `R = R(q̂)`:
//!
//! ```text
//! a  = R ā − g e_z                        (world ENU, gravity down)
//! p ← p + v Δt + ½ a Δt²
//! v ← v + a Δt
//! q ← q ⊗ Exp(ω̄ Δt)
//! b_a, b_g ← unchanged (random walks)
//! ```
//!
//! The error state (right perturbation, `nominal`) then moves as `δx ← F δx + w`, `w ~ N(0, Q)`:
//!
//! ```text
//!        δp    δv    δθ                δb_a        δb_g
//! δp  [  I     IΔt   −½R[ā]×Δt²       −½RΔt²       0            ]
//! δv  [  0     I     −R[ā]×Δt         −RΔt         0            ]
//! δθ  [  0     0     Exp(ω̄Δt)ᵀ         0          −J_r(ω̄Δt)Δt   ]
//! δb_a[  0     0     0                 I           0            ]
//! δb_g[  0     0     0                 0           I            ]
//! ```
//!
//! with the right Jacobian `J_r(φ) ≈ I − ½[φ]×`, and `P ← F P Fᵀ + Q` (symmetrised).

use super::config::ProcessNoise;
use super::nominal::{
    IDX_ACCEL_BIAS, IDX_ATTITUDE, IDX_GYRO_BIAS, IDX_POSITION, IDX_VELOCITY, Matrix15, NominalState,
    symmetrise,
};
use crate::time::TimeUs;
use crate::vehicle::GRAVITY_MPS2;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// One predict step's input: the IMU averaged over `(time − dt_s, time]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PredictInput {
    /// End of the step (time of the last IMU sample averaged in).
    pub time: TimeUs,
    /// Step length [s].
    pub dt_s: f32,
    /// Mean angular rate, body [rad/s].
    pub gyro_radps: Vector3<f32>,
    /// Mean specific force, body [m/s²].
    pub accel_mps2: Vector3<f32>,
}

impl PredictInput {
    /// A zero-length input (placeholder in fixed arrays).
    pub const EMPTY: PredictInput = PredictInput {
        time: TimeUs(0),
        dt_s: 0.0,
        gyro_radps: Vector3::new(0.0, 0.0, 0.0),
        accel_mps2: Vector3::new(0.0, 0.0, 0.0),
    };
}

/// World acceleration `R(q̂)(f − b̂_a) − g e_z` [m/s²] (gravity excluded, i.e. kinematic).
pub fn world_acceleration_mps2(x: &NominalState, accel_mps2: &Vector3<f32>) -> Vector3<f32> {
    x.attitude * (accel_mps2 - x.accel_bias_mps2) - Vector3::new(0.0, 0.0, GRAVITY_MPS2)
}

/// The nominal-state step (module docs).
pub fn propagate_nominal(x: &NominalState, u: &PredictInput) -> NominalState {
    let dt = u.dt_s;
    let a = world_acceleration_mps2(x, &u.accel_mps2);
    let w = u.gyro_radps - x.gyro_bias_radps;
    let mut q = x.attitude * UnitQuaternion::from_scaled_axis(w * dt);
    q.renormalize();
    NominalState {
        position_m: x.position_m + x.velocity_mps * dt + a * (0.5 * dt * dt),
        velocity_mps: x.velocity_mps + a * dt,
        attitude: q,
        ..*x
    }
}

/// The error-state transition `F` at the nominal state *before* the step (module docs).
pub fn transition(x: &NominalState, u: &PredictInput) -> Matrix15 {
    let dt = u.dt_s;
    let r = x.attitude.to_rotation_matrix().into_inner();
    let a_body = u.accel_mps2 - x.accel_bias_mps2;
    let phi = (u.gyro_radps - x.gyro_bias_radps) * dt;
    let r_a = r * a_body.cross_matrix();
    let mut f = Matrix15::identity();
    let i3 = Matrix3::identity();
    f.fixed_view_mut::<3, 3>(IDX_POSITION, IDX_VELOCITY).copy_from(&(i3 * dt));
    f.fixed_view_mut::<3, 3>(IDX_POSITION, IDX_ATTITUDE).copy_from(&(r_a * (-0.5 * dt * dt)));
    f.fixed_view_mut::<3, 3>(IDX_POSITION, IDX_ACCEL_BIAS).copy_from(&(r * (-0.5 * dt * dt)));
    f.fixed_view_mut::<3, 3>(IDX_VELOCITY, IDX_ATTITUDE).copy_from(&(r_a * -dt));
    f.fixed_view_mut::<3, 3>(IDX_VELOCITY, IDX_ACCEL_BIAS).copy_from(&(r * -dt));
    let exp_t = UnitQuaternion::from_scaled_axis(phi).to_rotation_matrix().into_inner().transpose();
    f.fixed_view_mut::<3, 3>(IDX_ATTITUDE, IDX_ATTITUDE).copy_from(&exp_t);
    let jr = i3 - phi.cross_matrix() * 0.5;
    f.fixed_view_mut::<3, 3>(IDX_ATTITUDE, IDX_GYRO_BIAS).copy_from(&(jr * -dt));
    f
}

/// The discrete process noise `Q` of a step of `dt_s` (see [`ProcessNoise`]).
pub fn process_noise(n: &ProcessNoise, dt_s: f32) -> Matrix15 {
    let k = n.inflation;
    let sa2 = n.accel_noise_density_mps2_rthz * n.accel_noise_density_mps2_rthz * k;
    let sg2 = n.gyro_noise_density_radps_rthz * n.gyro_noise_density_radps_rthz * k;
    let sba2 = n.accel_bias_walk_mps3_rthz * n.accel_bias_walk_mps3_rthz * k;
    let sbg2 = n.gyro_bias_walk_radps2_rthz * n.gyro_bias_walk_radps2_rthz * k;
    let dt = dt_s;
    let mut q = Matrix15::zeros();
    for i in 0..3 {
        q[(IDX_POSITION + i, IDX_POSITION + i)] = sa2 * dt * dt * dt * 0.25;
        q[(IDX_POSITION + i, IDX_VELOCITY + i)] = sa2 * dt * dt * 0.5;
        q[(IDX_VELOCITY + i, IDX_POSITION + i)] = sa2 * dt * dt * 0.5;
        q[(IDX_VELOCITY + i, IDX_VELOCITY + i)] = sa2 * dt;
        q[(IDX_ATTITUDE + i, IDX_ATTITUDE + i)] = sg2 * dt;
        q[(IDX_ACCEL_BIAS + i, IDX_ACCEL_BIAS + i)] = sba2 * dt;
        q[(IDX_GYRO_BIAS + i, IDX_GYRO_BIAS + i)] = sbg2 * dt;
    }
    q
}

/// One full predict step: the nominal state and `P ← F P Fᵀ + Q`.
pub fn predict(
    x: &NominalState,
    p: &Matrix15,
    u: &PredictInput,
    noise: &ProcessNoise,
) -> (NominalState, Matrix15) {
    let f = transition(x, u);
    let p_next = symmetrise(&(f * p * f.transpose() + process_noise(noise, u.dt_s)));
    (propagate_nominal(x, u), p_next)
}

/// Averages IMU samples into one [`PredictInput`] every `decimation` samples (time-weighted mean).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuAccumulator {
    count: u32,
    dt_sum_s: f32,
    gyro_dt: Vector3<f32>,
    accel_dt: Vector3<f32>,
}

impl Default for ImuAccumulator {
    fn default() -> Self {
        Self { count: 0, dt_sum_s: 0.0, gyro_dt: Vector3::zeros(), accel_dt: Vector3::zeros() }
    }
}

impl ImuAccumulator {
    /// Adds a sample that covers `dt_s` ending at `time`; returns the averaged input once
    /// `decimation` (≥ 1) samples are in.
    pub fn push(
        &mut self,
        time: TimeUs,
        dt_s: f32,
        gyro_radps: &Vector3<f32>,
        accel_mps2: &Vector3<f32>,
        decimation: u32,
    ) -> Option<PredictInput> {
        self.count += 1;
        self.dt_sum_s += dt_s;
        self.gyro_dt += gyro_radps * dt_s;
        self.accel_dt += accel_mps2 * dt_s;
        if self.count < decimation.max(1) || self.dt_sum_s <= 0.0 {
            return None;
        }
        let inv = 1.0 / self.dt_sum_s;
        let out = PredictInput {
            time,
            dt_s: self.dt_sum_s,
            gyro_radps: self.gyro_dt * inv,
            accel_mps2: self.accel_dt * inv,
        };
        *self = Self::default();
        Some(out)
    }

    /// Drops the partial average (after a time gap).
    pub fn clear(&mut self) {
        *self = Self::default();
    }
}

#[cfg(test)]
mod tests {
    use super::super::nominal::{ERROR_STATE_DIM, Vector15};
    use super::*;

    fn moving_state() -> NominalState {
        let mut x = NominalState::zero();
        x.position_m = Vector3::new(1.0, -2.0, 3.0);
        x.velocity_mps = Vector3::new(0.5, 1.5, -0.7);
        x.attitude = UnitQuaternion::from_euler_angles(0.4, -0.3, 1.2);
        x.accel_bias_mps2 = Vector3::new(0.1, -0.2, 0.05);
        x.gyro_bias_radps = Vector3::new(0.01, -0.02, 0.03);
        x
    }

    /// `F` against finite differences of the nominal step: `F e_i ≈ (step(x̂ ⊞ εe_i) ⊟ step(x̂))/ε`.
    #[test]
    fn transition_matches_finite_differences() {
        let x = moving_state();
        let u = PredictInput {
            time: TimeUs(0),
            dt_s: 0.02,
            gyro_radps: Vector3::new(2.0, -1.0, 3.0),
            accel_mps2: Vector3::new(3.0, -2.0, 12.0),
        };
        let f = transition(&x, &u);
        let base = propagate_nominal(&x, &u);
        let eps = 1e-3;
        for i in 0..ERROR_STATE_DIM {
            let mut dx = Vector15::zeros();
            dx[i] = eps;
            let plus = propagate_nominal(&x.boxplus(&dx), &u);
            let mut dx_m = Vector15::zeros();
            dx_m[i] = -eps;
            let minus = propagate_nominal(&x.boxplus(&dx_m), &u);
            let col = (base.boxminus(&plus) - base.boxminus(&minus)) / (2.0 * eps);
            let err = (col - f.column(i)).amax();
            assert!(err < 2e-3, "column {i}: fd {col:?} vs F {:?}", f.column(i));
        }
    }

    #[test]
    fn at_rest_the_nominal_state_stays_put() {
        let x = NominalState::zero();
        let u = PredictInput {
            time: TimeUs(1000),
            dt_s: 0.001,
            gyro_radps: Vector3::zeros(),
            accel_mps2: Vector3::new(0.0, 0.0, GRAVITY_MPS2),
        };
        let y = propagate_nominal(&x, &u);
        assert!(y.position_m.norm() < 1e-9 && y.velocity_mps.norm() < 1e-9);
    }

    #[test]
    fn accumulator_averages_by_time() {
        let mut acc = ImuAccumulator::default();
        let g = Vector3::new(1.0, 0.0, 0.0);
        assert!(acc.push(TimeUs(1), 0.001, &g, &g, 2).is_none());
        let u = acc.push(TimeUs(2), 0.003, &(g * 3.0), &g, 2).unwrap_or(PredictInput::EMPTY);
        assert!((u.dt_s - 0.004).abs() < 1e-7);
        assert!((u.gyro_radps.x - 2.5).abs() < 1e-5);
    }
}
