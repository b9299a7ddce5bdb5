//! GNSS fix in the local ENU frame: position (3) and, when present, velocity (3).
//!
//! ```text
//! ν_p = p_meas − p̂     H_p = [ I  0  0  0  0 ]
//! ν_v = v_meas − v̂     H_v = [ 0  I  0  0  0 ]
//! ```
//!
//! The antenna is taken at the body origin (no lever arm).

use super::config::OdometryNoiseFloor;
use super::mocap::{floored_std, position};
use super::nominal::{IDX_POSITION, IDX_VELOCITY, NominalState};
use super::update::{Linearised, UpdateFailure};
use crate::types::Odometry;
use nalgebra::{SMatrix, SVector, Vector3};

/// A GNSS message as the update it asks for.
#[expect(clippy::large_enum_variant, reason = "a short-lived stack value; the core has no heap")]
pub enum GnssUpdate {
    /// Position and velocity.
    PositionVelocity(Linearised<6>),
    /// Position only.
    Position(Linearised<3>),
}

/// Position and velocity rows together.
pub fn position_velocity(
    x: &NominalState,
    position_m: &Vector3<f32>,
    position_std_m: f32,
    velocity_mps: &Vector3<f32>,
    velocity_std_mps: f32,
) -> Linearised<6> {
    let dp = position_m - x.position_m;
    let dv = velocity_mps - x.velocity_mps;
    let mut h = SMatrix::<f32, 6, 15>::zeros();
    h.fixed_view_mut::<3, 3>(0, IDX_POSITION).fill_with_identity();
    h.fixed_view_mut::<3, 3>(3, IDX_VELOCITY).fill_with_identity();
    let mut r = SMatrix::<f32, 6, 6>::zeros();
    for i in 0..3 {
        r[(i, i)] = position_std_m * position_std_m;
        r[(i + 3, i + 3)] = velocity_std_mps * velocity_std_mps;
    }
    Linearised { innovation: SVector::from([dp.x, dp.y, dp.z, dv.x, dv.y, dv.z]), jacobian: h, noise: r }
}

/// Linearises a GNSS message; non-finite content or σ gives `NonFinite`.
pub fn linearise(
    x: &NominalState,
    odo: &Odometry,
    floor: &OdometryNoiseFloor,
) -> Result<GnssUpdate, UpdateFailure> {
    if !odo.position_m.is_finite() {
        return Err(UpdateFailure::NonFinite);
    }
    let sp = floored_std(odo.position_std_m, floor.position_std_m).ok_or(UpdateFailure::NonFinite)?;
    let p = odo.position_m.into_raw();
    match odo.velocity_mps {
        Some(v) => {
            if !v.is_finite() {
                return Err(UpdateFailure::NonFinite);
            }
            let sv =
                floored_std(odo.velocity_std_mps, floor.velocity_std_mps).ok_or(UpdateFailure::NonFinite)?;
            Ok(GnssUpdate::PositionVelocity(position_velocity(x, &p, sp, &v.into_raw(), sv)))
        }
        None => Ok(GnssUpdate::Position(position(x, &p, sp))),
    }
}

#[cfg(test)]
mod tests {
    use super::super::nominal::{ERROR_STATE_DIM, Vector15};
    use super::*;
    use nalgebra::UnitQuaternion;

    #[test]
    fn jacobian_matches_finite_differences() {
        let mut x = NominalState::zero();
        x.position_m = Vector3::new(10.0, -3.0, 2.0);
        x.velocity_mps = Vector3::new(1.0, 0.5, -0.2);
        x.attitude = UnitQuaternion::from_euler_angles(0.1, 0.2, -1.0);
        let h = position_velocity(&x, &x.position_m, 1.0, &x.velocity_mps, 1.0).jacobian;
        let eps = 1e-2;
        for i in 0..ERROR_STATE_DIM {
            let mut dx = Vector15::zeros();
            dx[i] = eps;
            let t = x.boxplus(&dx);
            let nu = position_velocity(&x, &t.position_m, 1.0, &t.velocity_mps, 1.0).innovation / eps;
            assert!((nu - h.column(i)).amax() < 1e-3, "column {i}: {nu:?}");
        }
    }
}
