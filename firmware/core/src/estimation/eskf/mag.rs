//! Magnetometer heading: a 1-D, yaw-only update against a configured world field.
//!
//! The measured body field is levelled with the estimated attitude, `m_w = R(q̂) m_b`, and its
//! heading compared with that of the world field `B`:
//!
//! ```text
//! ψ(v)  = atan2(v_y, v_x)               (heading of the horizontal part, from east, CCW)
//! ν     = wrap(ψ(B) − ψ(R(q̂) m_b))      ∈ (−π, π]
//! H     = [ 0  0  e_zᵀR(q̂)  0  0 ]       (world-z part of the body-axis error δθ)
//! ```
//!
//! A rotation about world up by `δψ` is `q̂ ⊗ Exp(R̂ᵀ e_z δψ)` and turns `ψ(R m_b)` by exactly `δψ`,
//! so `H` is the derivative of `ν` along yaw. `H` deliberately has no tilt part: a magnetic
//! disturbance (or the field's inclination under a tilt error) then moves yaw only, never roll or
//! pitch — apart from what the cross-covariance in `P` carries.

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
pub fn wrap_pi(a: f32) -> f32 {
    libm::atan2f(libm::sinf(a), libm::cosf(a))
}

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
    let psi_ref =
        heading_rad(&cfg.field_world_gauss, cfg.min_horizontal_gauss).ok_or(UpdateFailure::Singular)?;
    let psi_meas = heading_rad(&(x.attitude * field_body_gauss), cfg.min_horizontal_gauss)
        .ok_or(UpdateFailure::Singular)?;
    let r = x.attitude.to_rotation_matrix().into_inner();
    let mut h = SMatrix::<f32, 1, 15>::zeros();
    for j in 0..3 {
        h[(0, IDX_ATTITUDE + j)] = r[(2, j)];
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

    /// Along every error component but tilt, `H` matches finite differences of the measurement
    /// model `m_b = R(x)ᵀ B`; along world yaw it is exact; tilt columns are zero by design.
    #[test]
    fn jacobian_matches_finite_differences_along_yaw() {
        let cfg = MagConfig::default();
        let mut x = NominalState::zero();
        x.attitude = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.8);
        let b = cfg.field_world_gauss;
        let lin = |t: &NominalState| linearise(&x, &t.attitude.inverse_transform_vector(&b), &cfg);
        let h = lin(&x).map(|l| l.jacobian).unwrap_or_default();
        let eps = 1e-3;
        for i in (0..ERROR_STATE_DIM).filter(|i| !(IDX_ATTITUDE..IDX_ATTITUDE + 3).contains(i)) {
            let mut dx = Vector15::zeros();
            dx[i] = eps;
            let nu = lin(&x.boxplus(&dx)).map(|l| l.innovation[0]).unwrap_or(f32::NAN);
            assert!((nu / eps - h[(0, i)]).abs() < 1e-3, "column {i}");
        }
        // A pure world-yaw perturbation δθ = R̂ᵀ e_z ε.
        let axis = x.attitude.inverse_transform_vector(&Vector3::z());
        let mut dx = Vector15::zeros();
        dx.fixed_rows_mut::<3>(IDX_ATTITUDE).copy_from(&(axis * eps));
        let nu = lin(&x.boxplus(&dx)).map(|l| l.innovation[0]).unwrap_or(f32::NAN);
        assert!((nu - (h * dx)[0]).abs() < 2e-5 && (nu - eps).abs() < 2e-5, "{nu}");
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
