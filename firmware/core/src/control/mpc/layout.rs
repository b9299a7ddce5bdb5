//! The MPC's state and input vectors, and where each quantity sits in them.
//!
//! `x = [p (3), q (4), v (3)]`: world-ENU position [m], the body→world attitude quaternion in the
//! order `(w, x, y, z)`, world-ENU velocity [m/s]. `u = [T, ω_x, ω_y, ω_z]`: collective thrust along
//! body +z [N] and FLU body rates [rad/s]. The solver works on these raw vectors; [`pack_state`] and
//! [`unpack_input`] are the only places that cross to the frame-typed boundary types.

use crate::frames::{Attitude, Body, Vec3, World};
use crate::types::VehicleState;
use nalgebra::{Quaternion, SMatrix, SVector, UnitQuaternion, Vector3, Vector4};

/// State dimension.
pub const NX: usize = 10;
/// Input dimension.
pub const NU: usize = 4;
/// First index of the position in `x`.
pub const P: usize = 0;
/// First index of the quaternion `(w, x, y, z)` in `x`.
pub const Q: usize = 3;
/// First index of the velocity in `x`.
pub const V: usize = 7;
/// Index of the collective thrust in `u`.
pub const THRUST: usize = 0;
/// First index of the body rates in `u`.
pub const RATES: usize = 1;

/// A state vector.
pub type StateVec = SVector<f32, NX>;
/// An input vector.
pub type InputVec = SVector<f32, NU>;
/// `NX × NX`.
pub type MatXX = SMatrix<f32, NX, NX>;
/// `NX × NU`.
pub type MatXU = SMatrix<f32, NX, NU>;
/// `NU × NX`.
pub type MatUX = SMatrix<f32, NU, NX>;
/// `NU × NU`.
pub type MatUU = SMatrix<f32, NU, NU>;

/// The position part of `x` [m, world ENU].
pub fn position(x: &StateVec) -> Vector3<f32> {
    x.fixed_rows::<3>(P).into_owned()
}
/// The quaternion part of `x`, `(w, x, y, z)` (not necessarily unit inside the solver).
pub fn quaternion(x: &StateVec) -> Vector4<f32> {
    x.fixed_rows::<4>(Q).into_owned()
}
/// The velocity part of `x` [m/s, world ENU].
pub fn velocity(x: &StateVec) -> Vector3<f32> {
    x.fixed_rows::<3>(V).into_owned()
}

/// `(w, x, y, z)` of an attitude.
pub fn attitude_wxyz(attitude: &Attitude) -> Vector4<f32> {
    let q = attitude.0.quaternion();
    Vector4::new(q.w, q.i, q.j, q.k)
}

/// The attitude of a `(w, x, y, z)` vector (normalised; identity when it is zero or not finite).
pub fn attitude_of(q: &Vector4<f32>) -> Attitude {
    let n = q.norm();
    if !(n.is_finite() && n > 1e-6) {
        return Attitude::identity();
    }
    Attitude(UnitQuaternion::new_unchecked(Quaternion::new(q[0], q[1], q[2], q[3]) / n))
}

/// The MPC state of an estimate.
pub fn pack_state(state: &VehicleState) -> StateVec {
    let mut x = StateVec::zeros();
    x.fixed_rows_mut::<3>(P).copy_from(&state.position_m.into_raw());
    x.fixed_rows_mut::<4>(Q).copy_from(&attitude_wxyz(&state.attitude));
    x.fixed_rows_mut::<3>(V).copy_from(&state.velocity_mps.into_raw());
    x
}

/// An input vector from thrust [N] and body rates [rad/s].
pub fn pack_input(thrust_n: f32, rate_radps: &Vec3<Body>) -> InputVec {
    InputVec::new(thrust_n, rate_radps.x(), rate_radps.y(), rate_radps.z())
}

/// Thrust [N] and body rates [rad/s] of an input vector.
pub fn unpack_input(u: &InputVec) -> (f32, Vec3<Body>) {
    (u[THRUST], Vec3::new(u[RATES], u[RATES + 1], u[RATES + 2]))
}

/// A world-frame vector from a raw one.
pub fn world(v: &Vector3<f32>) -> Vec3<World> {
    Vec3::from_raw(*v)
}
