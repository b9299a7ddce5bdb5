//! The protocol boundary's frame conversion, in one place.
//!
//! The core works in world ENU (x east, y north, z up) and body FLU (x forward, y left, z up).
//! MAVLink's messages, ours included, use local NED (x north, y east, z down) and body FRD
//! (x forward, y right, z down). Both changes of basis are their own inverse:
//!
//! ```text
//! T = ENU→NED = [[0,1,0],[1,0,0],[0,0,-1]]      B = FLU→FRD = diag(1,-1,-1)
//! v_ned = T v_enu        v_frd = B v_flu        R_ned←frd = T · R_enu←flu · B
//! ψ_ned = π/2 − ψ_enu   (yaw from north, clockwise, against yaw from east, counter-clockwise)
//! ```
//!
//! Every value that crosses the wire goes through a function of this module, and each has a
//! round-trip test.

use core::f32::consts::FRAC_PI_2;
use cyb_core::frames::{Attitude, Body, Vec3, World};
use cyb_core::math::wrap_angle_rad;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion};

/// A vector in local NED [x north, y east, z down], as MAVLink sends it.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Ned(pub [f32; 3]);

/// A vector in body FRD [x forward, y right, z down], as MAVLink sends it.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Frd(pub [f32; 3]);

impl Ned {
    /// From a world-ENU vector.
    pub fn from_world(v: &Vec3<World>) -> Self {
        Ned([v.y(), v.x(), -v.z()])
    }
    /// Back to world ENU.
    pub fn to_world(self) -> Vec3<World> {
        let [n, e, d] = self.0;
        Vec3::new(e, n, -d)
    }
}

impl Frd {
    /// From a body-FLU vector.
    pub fn from_body(v: &Vec3<Body>) -> Self {
        Frd([v.x(), -v.y(), -v.z()])
    }
    /// Back to body FLU.
    pub fn to_body(self) -> Vec3<Body> {
        let [f, r, d] = self.0;
        Vec3::new(f, -r, -d)
    }
}

fn enu_to_ned() -> Matrix3<f32> {
    Matrix3::new(0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -1.0)
}

fn flu_to_frd() -> Matrix3<f32> {
    Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0)
}

/// The attitude as MAVLink's quaternion `[w, x, y, z]`, rotating body FRD into local NED.
pub fn quaternion_ned_frd(attitude: &Attitude) -> [f32; 4] {
    let r = enu_to_ned() * attitude.matrix() * flu_to_frd();
    let q = UnitQuaternion::from_matrix(&r);
    // One hemisphere on the wire, w ≥ 0, so equal attitudes give equal quaternions.
    let c = if q.w < 0.0 { -q.into_inner() } else { q.into_inner() };
    [c.w, c.i, c.j, c.k]
}

/// The core's attitude from MAVLink's `[w, x, y, z]` (FRD→NED). `None` when not finite or zero.
pub fn attitude_from_ned_frd(q: [f32; 4]) -> Option<Attitude> {
    if !q.iter().all(|c| c.is_finite()) {
        return None;
    }
    let quat = Quaternion::new(q[0], q[1], q[2], q[3]);
    if quat.norm() < 1e-6 {
        return None;
    }
    let r_ned_frd = UnitQuaternion::from_quaternion(quat).to_rotation_matrix().into_inner();
    let r = enu_to_ned() * r_ned_frd * flu_to_frd();
    Some(Attitude::from_body_axes(&r))
}

/// Yaw from north, clockwise (NED), wrapped to (−π, π], from yaw from east, counter-clockwise (ENU).
pub fn yaw_ned(yaw_enu_rad: f32) -> f32 {
    wrap_angle_rad(FRAC_PI_2 - yaw_enu_rad)
}

/// The inverse of [`yaw_ned`].
pub fn yaw_enu(yaw_ned_rad: f32) -> f32 {
    wrap_angle_rad(FRAC_PI_2 - yaw_ned_rad)
}

/// The diagonal of a 3×3 world-ENU covariance block, in NED order (north, east, down variances).
pub fn variance_ned(diag_enu: [f32; 3]) -> [f32; 3] {
    [diag_enu[1], diag_enu[0], diag_enu[2]]
}

/// The diagonal of a 3×3 body-FLU covariance block in FRD order (signs do not change variances).
pub fn variance_frd(diag_flu: [f32; 3]) -> [f32; 3] {
    diag_flu
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f32, b: f32) -> bool {
        (a - b).abs() < 1e-5
    }

    #[test]
    fn world_vectors_round_trip_and_map_axes() {
        let v = Vec3::<World>::new(1.0, 2.0, 3.0); // 1 east, 2 north, 3 up
        let n = Ned::from_world(&v);
        assert_eq!(n.0, [2.0, 1.0, -3.0]);
        assert_eq!(n.to_world(), v);
    }

    #[test]
    fn body_vectors_round_trip_and_map_axes() {
        let v = Vec3::<Body>::new(1.0, 2.0, 3.0); // forward, left, up
        let f = Frd::from_body(&v);
        assert_eq!(f.0, [1.0, -2.0, -3.0]);
        assert_eq!(f.to_body(), v);
    }

    #[test]
    fn level_nose_east_is_yaw_90_in_ned() {
        let q = quaternion_ned_frd(&Attitude::identity());
        // A pure rotation of +90° about NED down: w = cos 45°, z = sin 45°.
        assert!(close(q[0], core::f32::consts::FRAC_1_SQRT_2), "{q:?}");
        assert!(close(q[3], core::f32::consts::FRAC_1_SQRT_2), "{q:?}");
        assert!(close(q[1], 0.0) && close(q[2], 0.0));
    }

    #[test]
    fn attitudes_round_trip_and_agree_on_vectors() {
        for &(r, p, y) in &[(0.0, 0.0, 0.0), (0.3, -0.2, 1.0), (-1.2, 0.7, -2.9), (0.0, 1.5, 3.1)] {
            let a = Attitude::from_euler_rad(r, p, y);
            let q = quaternion_ned_frd(&a);
            let back = attitude_from_ned_frd(q).unwrap();
            assert!(a.0.angle_to(&back.0) < 1e-4, "{r} {p} {y}");
            // The same physical vector, rotated either way, lands on the same physical direction.
            let v_body = Vec3::<Body>::new(0.3, -0.5, 0.8);
            let world = Ned::from_world(&a.to_world(&v_body)).0;
            let uq = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
            let f = Frd::from_body(&v_body).0;
            let via_ned = uq * nalgebra::Vector3::new(f[0], f[1], f[2]);
            for i in 0..3 {
                assert!(close(world[i], via_ned[i]), "{r} {p} {y}: {world:?} vs {via_ned:?}");
            }
        }
    }

    #[test]
    fn yaw_round_trips_and_matches_the_quaternion() {
        for &y in &[0.0, 0.5, -0.5, 2.0, -3.0, 3.1] {
            assert!(close(wrap_angle_rad(yaw_enu(yaw_ned(y)) - y), 0.0), "{y}");
            let q = quaternion_ned_frd(&Attitude::from_euler_rad(0.0, 0.0, y));
            let psi = 2.0 * libm::atan2f(q[3], q[0]);
            assert!(close(wrap_angle_rad(psi - yaw_ned(y)), 0.0), "{y}: {psi}");
        }
    }

    #[test]
    fn non_finite_or_zero_quaternions_are_refused() {
        assert!(attitude_from_ned_frd([f32::NAN, 0.0, 0.0, 0.0]).is_none());
        assert!(attitude_from_ned_frd([0.0; 4]).is_none());
    }

    #[test]
    fn covariance_diagonals_swap_horizontal_axes() {
        assert_eq!(variance_ned([1.0, 2.0, 3.0]), [2.0, 1.0, 3.0]);
        assert_eq!(variance_frd([1.0, 2.0, 3.0]), [1.0, 2.0, 3.0]);
    }
}
