//! Magnetometer heading: a 1-D update against a configured world field.
//!
//! The measured body field is levelled with the estimated attitude, `v = R(q̂) m_b`, and its
//! heading compared with that of the world field `B`:
//!
//! ```text
//! ψ(v)  = atan2(v_y, v_x)                      (heading of the horizontal part, from east, CCW)
//! ν     = wrap(ψ(B) − ψ(R(q̂) m_b))             ∈ (−π, π]
//! H_θ   = −(1/|B_h|²) [−B_y, B_x, 0] R(q̂) [b̂]×   with b̂ = R(q̂)ᵀ B, the predicted body field
//! ```
//!
//! For a true attitude `q̂ ⊗ Exp(δθ)`, `m_b = Exp(−δθ) b̂`, so `v ≈ B + R(q̂)[b̂]× δθ` and `ν ≈ H_θ δθ`.
//! Along a rotation about world up (`δθ = R̂ᵀ e_z ε`) `H_θ δθ = ε`. `H` keeps its tilt part: with the
//! field's inclination (0.43 G down against 0.21 G horizontal) a tilt error leaks into the heading by
//! about twice its size, and a yaw-only `H` would book that leak as yaw (and then as gyro bias).
//!
//! A heading is not fused above [`MagConfig::max_tilt_rad`] (counted as ignored): the levelled
//! horizontal field shrinks and the small-angle model degrades there; in agile flight yaw is
//! observable from the accelerations the position source sees.

use super::config::MagConfig;
use super::nominal::{IDX_ATTITUDE, NominalState};
use super::update::{Linearised, UpdateFailure};
use nalgebra::{SMatrix, SVector, UnitQuaternion, Vector3};

/// Heading of the horizontal part of a world vector, or `None` below `min_norm`.
pub fn heading_rad(v_world: &Vector3<f32>, min_norm: f32) -> Option<f32> {
    let h = libm::sqrtf(v_world.x * v_world.x + v_world.y * v_world.y);
    (h.is_finite() && h >= min_norm).then(|| libm::atan2f(v_world.y, v_world.x))
}

/// An angle wrapped to `(−π, π]`.
pub use crate::math::wrap_angle_rad as wrap_pi;

/// The yaw that makes `tilt` (a yaw-free attitude) see `field_body_gauss` point along the world
/// field: `q = Rz(yaw) ⊗ tilt`. `None` when the heading is undefined.
pub fn yaw_from_field(
    tilt: &UnitQuaternion<f32>,
    field_body_gauss: &Vector3<f32>,
    cfg: &MagConfig,
) -> Option<f32> {
    let psi_ref = heading_rad(&cfg.field_world_gauss, cfg.min_horizontal_gauss)?;
    let psi_meas = heading_rad(&(tilt * field_body_gauss), cfg.min_horizontal_gauss)?;
    Some(wrap_pi(psi_ref - psi_meas))
}

/// Linearises a magnetometer sample (module docs).
pub fn linearise(
    x: &NominalState,
    field_body_gauss: &Vector3<f32>,
    cfg: &MagConfig,
) -> Result<Linearised<1>, UpdateFailure> {
    if !field_body_gauss.iter().all(|c| c.is_finite()) {
        return Err(UpdateFailure::NonFinite);
    }
    let r = x.attitude.to_rotation_matrix().into_inner();
    if r[(2, 2)] < libm::cosf(cfg.max_tilt_rad) {
        return Err(UpdateFailure::OutOfEnvelope);
    }
    let psi_ref =
        heading_rad(&cfg.field_world_gauss, cfg.min_horizontal_gauss).ok_or(UpdateFailure::Singular)?;
    let psi_meas = heading_rad(&(x.attitude * field_body_gauss), cfg.min_horizontal_gauss)
        .ok_or(UpdateFailure::Singular)?;
    let b = cfg.field_world_gauss;
    let h_sq = b.x * b.x + b.y * b.y;
    let b_body = x.attitude.inverse_transform_vector(&b);
    let grad = Vector3::new(-b.y, b.x, 0.0) * (-1.0 / h_sq);
    let row = grad.transpose() * r * b_body.cross_matrix();
    let mut h = SMatrix::<f32, 1, 15>::zeros();
    for j in 0..3 {
        h[(0, IDX_ATTITUDE + j)] = row[(0, j)];
    }
    Ok(Linearised {
        innovation: SVector::from([wrap_pi(psi_ref - psi_meas)]),
        jacobian: h,
        noise: SMatrix::from([[cfg.heading_std_rad * cfg.heading_std_rad]]),
    })
}

#[cfg(test)]
mod tests {
    use super::super::nominal::{ERROR_STATE_DIM, IDX_ATTITUDE, Vector15};
    use super::*;

    /// `H` matches finite differences of the measurement model `m_b = R(x)ᵀ B` along every error
    /// component, tilt included; along world yaw it is exactly 1.
    #[test]
    fn jacobian_matches_finite_differences_along_yaw() {
        let cfg = MagConfig { max_tilt_rad: 1.0, ..MagConfig::default() };
        let mut x = NominalState::zero();
        x.attitude = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.8);
        let b = cfg.field_world_gauss;
        let lin = |t: &NominalState| linearise(&x, &t.attitude.inverse_transform_vector(&b), &cfg);
        let h = lin(&x).map(|l| l.jacobian).unwrap_or_default();
        let eps = 1e-3;
        for i in 0..ERROR_STATE_DIM {
            let mut dx = Vector15::zeros();
            dx[i] = eps;
            let nu = lin(&x.boxplus(&dx)).map(|l| l.innovation[0]).unwrap_or(f32::NAN);
            // One-sided difference: allow its O(ε) curvature error, relative to the slope.
            let tol = 1e-3 + 5e-3 * h[(0, i)].abs();
            assert!((nu / eps - h[(0, i)]).abs() < tol, "column {i}: fd {} vs h {}", nu / eps, h[(0, i)]);
        }
        // A pure world-yaw perturbation δθ = R̂ᵀ e_z ε.
        let axis = x.attitude.inverse_transform_vector(&Vector3::z());
        let mut dx = Vector15::zeros();
        dx.fixed_rows_mut::<3>(IDX_ATTITUDE).copy_from(&(axis * eps));
        let nu = lin(&x.boxplus(&dx)).map(|l| l.innovation[0]).unwrap_or(f32::NAN);
        assert!((nu - (h * dx)[0]).abs() < 2e-5 && (nu - eps).abs() < 2e-5, "{nu}");
    }

    #[test]
    fn no_heading_update_above_the_tilt_limit() {
        let cfg = MagConfig::default();
        let mut x = NominalState::zero();
        x.attitude = UnitQuaternion::from_euler_angles(cfg.max_tilt_rad + 0.05, 0.0, 0.3);
        let m_b = x.attitude.inverse_transform_vector(&cfg.field_world_gauss);
        assert!(matches!(linearise(&x, &m_b, &cfg), Err(UpdateFailure::OutOfEnvelope)));
        x.attitude = UnitQuaternion::from_euler_angles(cfg.max_tilt_rad - 0.05, 0.0, 0.3);
        assert!(linearise(&x, &m_b, &cfg).is_ok());
    }

    #[test]
    fn yaw_from_field_recovers_the_heading() {
        let cfg = MagConfig::default();
        let tilt = UnitQuaternion::from_euler_angles(0.1, -0.15, 0.0);
        let truth = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1.3) * tilt;
        let m_b = truth.inverse_transform_vector(&cfg.field_world_gauss);
        let yaw = yaw_from_field(&tilt, &m_b, &cfg).unwrap_or(f32::NAN);
        assert!((yaw - 1.3).abs() < 1e-4, "{yaw}");
    }
}
