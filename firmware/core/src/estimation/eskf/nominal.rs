//! The nominal state and the 15-dimensional error state around it.
//!
//! Nominal state `x̂ = (p, v, q, b_a, b_g)`:
//! - `p` position of the body origin, world ENU [m]; `v` velocity, world ENU [m/s];
//! - `q` attitude, body FLU → world ENU;
//! - `b_a` accelerometer bias, body [m/s²]; `b_g` gyro bias, body [rad/s].
//!
//! Error state `δx = (δp, δv, δθ, δb_a, δb_g) ∈ ℝ¹⁵`, with the true state `x = x̂ ⊞ δx`:
//!
//! ```text
//! p = p̂ + δp,   v = v̂ + δv,   b_a = b̂_a + δb_a,   b_g = b̂_g + δb_g,
//! q = q̂ ⊗ Exp(δθ)          (local / right perturbation: δθ in BODY axes)
//! ```
//!
//! `Exp(φ)` is the unit quaternion of the rotation vector `φ`. The barometer offset rides along with
//! the nominal state (so that the history rolls it back too) but is not part of the error state.

use nalgebra::{SMatrix, SVector, UnitQuaternion, Vector3};

/// Error-state dimension.
pub const ERROR_STATE_DIM: usize = 15;
/// Offset of `δp` in the error state.
pub const IDX_POSITION: usize = 0;
/// Offset of `δv`.
pub const IDX_VELOCITY: usize = 3;
/// Offset of `δθ`.
pub const IDX_ATTITUDE: usize = 6;
/// Offset of `δb_a`.
pub const IDX_ACCEL_BIAS: usize = 9;
/// Offset of `δb_g`.
pub const IDX_GYRO_BIAS: usize = 12;

/// A 15 × 15 error-state matrix (covariance, transition, noise).
pub type Matrix15 = SMatrix<f32, ERROR_STATE_DIM, ERROR_STATE_DIM>;
/// A 15-vector in the error state.
pub type Vector15 = SVector<f32, ERROR_STATE_DIM>;

/// The barometer offset tracker's state (see `baro`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaroOffset {
    /// Current offset `b` in `h_baro = p_z + b` [m].
    pub offset_m: f32,
    /// Time of the last barometer sample that touched it [µs since boot].
    pub last_time_us: u64,
}

/// The nominal state (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NominalState {
    /// `p`, world ENU [m].
    pub position_m: Vector3<f32>,
    /// `v`, world ENU [m/s].
    pub velocity_mps: Vector3<f32>,
    /// `q`, body → world.
    pub attitude: UnitQuaternion<f32>,
    /// `b_a`, body [m/s²].
    pub accel_bias_mps2: Vector3<f32>,
    /// `b_g`, body [rad/s].
    pub gyro_bias_radps: Vector3<f32>,
    /// Barometer offset, once the first barometer sample after initialisation set it.
    pub baro_offset: Option<BaroOffset>,
}

impl NominalState {
    /// At the origin, level, at rest, no biases.
    pub const fn zero() -> Self {
        Self {
            position_m: Vector3::new(0.0, 0.0, 0.0),
            velocity_mps: Vector3::new(0.0, 0.0, 0.0),
            attitude: UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(1.0, 0.0, 0.0, 0.0)),
            accel_bias_mps2: Vector3::new(0.0, 0.0, 0.0),
            gyro_bias_radps: Vector3::new(0.0, 0.0, 0.0),
            baro_offset: None,
        }
    }

    /// `x̂ ⊞ δx` (module docs). The quaternion is renormalised.
    pub fn boxplus(&self, dx: &Vector15) -> Self {
        let seg = |i: usize| Vector3::new(dx[i], dx[i + 1], dx[i + 2]);
        let dq = UnitQuaternion::from_scaled_axis(seg(IDX_ATTITUDE));
        let mut q = self.attitude * dq;
        q.renormalize();
        Self {
            position_m: self.position_m + seg(IDX_POSITION),
            velocity_mps: self.velocity_mps + seg(IDX_VELOCITY),
            attitude: q,
            accel_bias_mps2: self.accel_bias_mps2 + seg(IDX_ACCEL_BIAS),
            gyro_bias_radps: self.gyro_bias_radps + seg(IDX_GYRO_BIAS),
            baro_offset: self.baro_offset,
        }
    }

    /// `x ⊟ x̂`: the error state that takes `self` (x̂) to `other` (x). Used by the tests.
    #[cfg(test)]
    pub fn boxminus(&self, other: &Self) -> Vector15 {
        let mut dx = Vector15::zeros();
        let dq = self.attitude.inverse() * other.attitude;
        dx.fixed_rows_mut::<3>(IDX_POSITION).copy_from(&(other.position_m - self.position_m));
        dx.fixed_rows_mut::<3>(IDX_VELOCITY).copy_from(&(other.velocity_mps - self.velocity_mps));
        dx.fixed_rows_mut::<3>(IDX_ATTITUDE).copy_from(&dq.scaled_axis());
        dx.fixed_rows_mut::<3>(IDX_ACCEL_BIAS).copy_from(&(other.accel_bias_mps2 - self.accel_bias_mps2));
        dx.fixed_rows_mut::<3>(IDX_GYRO_BIAS).copy_from(&(other.gyro_bias_radps - self.gyro_bias_radps));
        dx
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        let v = |x: &Vector3<f32>| x.iter().all(|c| c.is_finite());
        v(&self.position_m)
            && v(&self.velocity_mps)
            && self.attitude.coords.iter().all(|c| c.is_finite())
            && v(&self.accel_bias_mps2)
            && v(&self.gyro_bias_radps)
            && self.baro_offset.is_none_or(|b| b.offset_m.is_finite())
    }
}

/// The covariance-reset Jacobian after injecting `δθ̂` into the attitude.
///
/// After `q̂⁺ = q̂ ⊗ Exp(δθ̂)` the new error is `δθ⁺ ≈ δθ − δθ̂ − ½[δθ̂]×δθ`, so
/// `G = blockdiag(I₆, I₃ − ½[δθ̂]×, I₆)` and `P⁺ = G P Gᵀ`.
pub fn reset_jacobian(dtheta: &Vector3<f32>) -> Matrix15 {
    let mut g = Matrix15::identity();
    let block = nalgebra::Matrix3::identity() - dtheta.cross_matrix() * 0.5;
    g.fixed_view_mut::<3, 3>(IDX_ATTITUDE, IDX_ATTITUDE).copy_from(&block);
    g
}

/// `(P + Pᵀ)/2`: removes the round-off asymmetry.
pub fn symmetrise(p: &Matrix15) -> Matrix15 {
    (p + p.transpose()) * 0.5
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boxplus_then_boxminus_round_trips() {
        let mut x = NominalState::zero();
        x.attitude = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0);
        let mut dx = Vector15::zeros();
        for i in 0..ERROR_STATE_DIM {
            dx[i] = 0.01 * (i as f32 + 1.0) * if i % 2 == 0 { 1.0 } else { -1.0 };
        }
        let back = x.boxminus(&x.boxplus(&dx));
        assert!((back - dx).amax() < 1e-5, "{back:?}");
    }
}
