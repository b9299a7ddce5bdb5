//! Motion-capture pose: position (3) and attitude (3).
//!
//! ```text
//! ν_p = p_meas − p̂                                H_p = [ I  0  0  0  0 ]
//! ν_θ = 2·vec(q̂⁻¹ ⊗ q_meas)  (scalar part ≥ 0)     H_θ = [ 0  0  I  0  0 ]
//! ```
//!
//! With `q_meas = q̂ ⊗ Exp(δθ)` the attitude innovation is `2 sin(|δθ|/2)·δθ/|δθ| ≈ δθ`, the
//! body-axis error of the right-perturbation convention; the sign fix picks the short way round
//! (`q` and `−q` are the same rotation). Without a measured attitude only the position rows are used.

use super::config::OdometryNoiseFloor;
use super::nominal::{IDX_ATTITUDE, IDX_POSITION, NominalState};
use super::update::{Linearised, UpdateFailure};
use crate::types::Odometry;
use nalgebra::{SMatrix, SVector, UnitQuaternion, Vector3};

/// A σ from a message, floored; `None` when it is non-finite or negative.
pub fn floored_std(std: f32, floor: f32) -> Option<f32> {
    (std.is_finite() && std >= 0.0).then(|| std.max(floor))
}

/// The attitude innovation `2·vec(q̂⁻¹ ⊗ q_meas)` with the short-way sign fix.
pub fn attitude_innovation(estimate: &UnitQuaternion<f32>, measured: &UnitQuaternion<f32>) -> Vector3<f32> {
    let d = estimate.inverse() * measured;
    let sign = if d.w < 0.0 { -2.0 } else { 2.0 };
    d.imag() * sign
}

/// Position-only fix (MoCap without attitude, GNSS without velocity): `ν = p_meas − p̂`.
pub fn position(x: &NominalState, position_m: &Vector3<f32>, std_m: f32) -> Linearised<3> {
    let mut h = SMatrix::<f32, 3, 15>::zeros();
    h.fixed_view_mut::<3, 3>(0, IDX_POSITION).fill_with_identity();
    Linearised {
        innovation: position_m - x.position_m,
        jacobian: h,
        noise: SMatrix::<f32, 3, 3>::identity() * (std_m * std_m),
    }
}

/// The full pose update of a MoCap fix that carries `attitude`.
pub fn pose(
    x: &NominalState,
    position_m: &Vector3<f32>,
    position_std_m: f32,
    attitude: &UnitQuaternion<f32>,
    attitude_std_rad: f32,
) -> Linearised<6> {
    let dp = position_m - x.position_m;
    let dth = attitude_innovation(&x.attitude, attitude);
    let mut h = SMatrix::<f32, 6, 15>::zeros();
    h.fixed_view_mut::<3, 3>(0, IDX_POSITION).fill_with_identity();
    h.fixed_view_mut::<3, 3>(3, IDX_ATTITUDE).fill_with_identity();
    let mut r = SMatrix::<f32, 6, 6>::zeros();
    for i in 0..3 {
        r[(i, i)] = position_std_m * position_std_m;
        r[(i + 3, i + 3)] = attitude_std_rad * attitude_std_rad;
    }
    Linearised { innovation: SVector::from([dp.x, dp.y, dp.z, dth.x, dth.y, dth.z]), jacobian: h, noise: r }
}

/// A MoCap odometry message as the update it asks for.
#[expect(clippy::large_enum_variant, reason = "a short-lived stack value; the core has no heap")]
pub enum MoCapUpdate {
    /// Position and attitude.
    Pose(Linearised<6>),
    /// Position only.
    Position(Linearised<3>),
}

/// Linearises a MoCap message; non-finite content or σ gives `NonFinite`.
pub fn linearise(
    x: &NominalState,
    odo: &Odometry,
    floor: &OdometryNoiseFloor,
) -> Result<MoCapUpdate, UpdateFailure> {
    if !odo.position_m.is_finite() {
        return Err(UpdateFailure::NonFinite);
    }
    let sp = floored_std(odo.position_std_m, floor.position_std_m).ok_or(UpdateFailure::NonFinite)?;
    let p = odo.position_m.into_raw();
    match odo.attitude {
        Some(att) => {
            if !att.is_finite() {
                return Err(UpdateFailure::NonFinite);
            }
            let sa =
                floored_std(odo.attitude_std_rad, floor.attitude_std_rad).ok_or(UpdateFailure::NonFinite)?;
            Ok(MoCapUpdate::Pose(pose(x, &p, sp, &att.0, sa)))
        }
        None => Ok(MoCapUpdate::Position(position(x, &p, sp))),
    }
}

#[cfg(test)]
mod tests {
    use super::super::nominal::{ERROR_STATE_DIM, Vector15};
    use super::*;

    /// `H e_i ≈ ν(z = h(x̂ ⊞ εe_i))/ε`, where `h(x)` is the pose a perfect MoCap would report.
    #[test]
    fn pose_jacobian_matches_finite_differences() {
        let mut x = NominalState::zero();
        x.position_m = Vector3::new(1.0, 2.0, -0.5);
        x.attitude = UnitQuaternion::from_euler_angles(0.2, -0.4, 2.5);
        let h = pose(&x, &x.position_m, 1.0, &x.attitude, 1.0).jacobian;
        let eps = 1e-3;
        for i in 0..ERROR_STATE_DIM {
            let mut dx = Vector15::zeros();
            dx[i] = eps;
            let t = x.boxplus(&dx);
            let nu = pose(&x, &t.position_m, 1.0, &t.attitude, 1.0).innovation / eps;
            assert!((nu - h.column(i)).amax() < 1e-3, "column {i}: {nu:?}");
        }
    }

    #[test]
    fn attitude_innovation_takes_the_short_way() {
        let q = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
        let m = q * UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.0, 0.05));
        let neg = UnitQuaternion::new_unchecked(-m.into_inner());
        let a = attitude_innovation(&q, &m);
        let b = attitude_innovation(&q, &neg);
        assert!((a - b).amax() < 1e-6 && (a.z - 0.05).abs() < 1e-4);
    }
}
