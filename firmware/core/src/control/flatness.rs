//! Differential flatness of the quadrotor: from the flat outputs (position derivatives and yaw) to
//! attitude, collective thrust, body rates and body angular acceleration.
//!
//! Frames: world ENU, body FLU. With `g = 9.81 m/s²`:
//!
//! - thrust-acceleration vector `f = a + g·e_z`, collective thrust `T = m·‖f‖`, body z `z_b = f/‖f‖`;
//! - heading ("tilt_yaw" map): `x_c = (cos ψ, sin ψ, 0)`, `y_b = (z_b × x_c)/‖z_b × x_c‖`,
//!   `x_b = y_b × z_b`, `R = [x_b y_b z_b]`;
//! - `ż_b = (j − (z_b·j) z_b)/‖f‖`, so `ω_x = −ż_b·y_b`, `ω_y = ż_b·x_b`, and, with
//!   `y_c = (−sin ψ, cos ψ, 0)` and `c = z_b·x_c`,
//!   `ω_z = (ψ̇ y_c·y_b − ż_b·(x_c × x_b))/√(1 − c²)` (from `ω_z = −ẏ_b·x_b`);
//! - `z̈_b = (s − (ż_b·j + z_b·s) z_b − 2 (z_b·j) ż_b)/‖f‖`, so
//!   `ω̇_x = −z̈_b·y_b − ż_b·(ω_w × y_b)` and `ω̇_y = z̈_b·x_b + ż_b·(ω_w × x_b)` with `ω_w = R ω`;
//!   `ω̇_z` is the time derivative of the `ω_z` quotient (`ẋ_c = ψ̇ y_c`, `ẏ_c = −ψ̇ x_c`,
//!   `ẋ_b = ω_w × x_b`, `ẏ_b = ω_w × y_b`).
//!
//! The map is singular in free fall (`‖f‖ → 0`) and when the body z axis is horizontal along the
//! heading; [`flat_to_attitude`] then returns `None`.

use crate::frames::{Attitude, Body, Vec3, World};
use crate::types::FlatOutput;
use crate::vehicle::GRAVITY_MPS2;
use nalgebra::Matrix3;

/// Smallest thrust acceleration the map accepts [m/s²].
pub const MIN_THRUST_ACCEL_MPS2: f32 = 0.5;

/// Attitude, thrust and rates implied by a flat output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatState {
    /// Attitude (body→world).
    pub attitude: Attitude,
    /// Collective thrust per unit mass, `‖f‖` [m/s²].
    pub thrust_accel_mps2: f32,
    /// Body rates [rad/s].
    pub body_rate_radps: Vec3<Body>,
    /// Body angular acceleration [rad/s²].
    pub body_accel_radps2: Vec3<Body>,
}

/// The rotation whose body z axis is `z_b` (unit) and whose x axis points along heading `yaw_rad`
/// as closely as possible. `None` when `z_b` is parallel to the heading direction.
pub fn attitude_from_thrust_axis(z_b: &Vec3<World>, yaw_rad: f32) -> Option<Attitude> {
    let x_c = Vec3::<World>::new(libm::cosf(yaw_rad), libm::sinf(yaw_rad), 0.0);
    let y_b = z_b.cross(&x_c).try_normalize(1e-4)?;
    let x_b = y_b.cross(z_b);
    let m = Matrix3::from_columns(&[x_b.into_raw(), y_b.into_raw(), z_b.into_raw()]);
    Some(Attitude::from_body_axes(&m))
}

/// The full flat map of [`FlatOutput`] `r` (module docs give the equations).
pub fn flat_to_attitude(r: &FlatOutput) -> Option<FlatState> {
    let f = r.acceleration_mps2 + Vec3::new(0.0, 0.0, GRAVITY_MPS2);
    let n = f.norm();
    if n.is_nan() || n < MIN_THRUST_ACCEL_MPS2 {
        return None;
    }
    let z_b = f * (1.0 / n);
    let attitude = attitude_from_thrust_axis(&z_b, r.yaw_rad)?;
    let rot = attitude.matrix();
    let x_b = Vec3::<World>::from_raw(rot.column(0).into_owned());
    let y_b = Vec3::<World>::from_raw(rot.column(1).into_owned());
    let j = r.jerk_mps3;
    let s = r.snap_mps4;

    let zj = z_b.dot(&j);
    let z_dot = (j - z_b * zj) * (1.0 / n);
    let wx = -z_dot.dot(&y_b);
    let wy = z_dot.dot(&x_b);
    let (sin_yaw, cos_yaw) = (libm::sinf(r.yaw_rad), libm::cosf(r.yaw_rad));
    let x_c = Vec3::<World>::new(cos_yaw, sin_yaw, 0.0);
    let y_c = Vec3::<World>::new(-sin_yaw, cos_yaw, 0.0);
    let yaw_rate = r.yaw_rate_radps;
    let c = z_b.dot(&x_c);
    let den = libm::sqrtf((1.0 - c * c).max(1e-6));
    let xc_cross_xb = x_c.cross(&x_b);
    let num = yaw_rate * y_c.dot(&y_b) - z_dot.dot(&xc_cross_xb);
    let wz = num / den;
    let rate = Vec3::<Body>::new(wx, wy, wz);

    let z_ddot = (s - z_b * (z_dot.dot(&j) + z_b.dot(&s)) - z_dot * (2.0 * zj)) * (1.0 / n);
    let w_world = attitude.to_world(&rate);
    let ax = -z_ddot.dot(&y_b) - z_dot.dot(&w_world.cross(&y_b));
    let ay = z_ddot.dot(&x_b) + z_dot.dot(&w_world.cross(&x_b));
    let x_b_dot = w_world.cross(&x_b);
    let y_b_dot = w_world.cross(&y_b);
    let x_c_dot = y_c * yaw_rate;
    let y_c_dot = x_c * -yaw_rate;
    let num_dot = r.yaw_accel_radps2 * y_c.dot(&y_b) + yaw_rate * (y_c_dot.dot(&y_b) + y_c.dot(&y_b_dot))
        - z_ddot.dot(&xc_cross_xb)
        - z_dot.dot(&(x_c_dot.cross(&x_b) + x_c.cross(&x_b_dot)));
    let c_dot = z_dot.dot(&x_c) + z_b.dot(&x_c_dot);
    let az = num_dot / den + num * c * c_dot / (den * den * den);

    Some(FlatState {
        attitude,
        thrust_accel_mps2: n,
        body_rate_radps: rate,
        body_accel_radps2: Vec3::new(ax, ay, az),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// A circle of radius `r_m` at angular speed `w`, evaluated analytically at `t`.
    fn circle(t: f32, r_m: f32, w: f32) -> FlatOutput {
        let (s, c) = (libm::sinf(w * t), libm::cosf(w * t));
        let w2 = w * w;
        FlatOutput {
            position_m: Vec3::new(r_m * c, r_m * s, 1.0),
            velocity_mps: Vec3::new(-r_m * w * s, r_m * w * c, 0.0),
            acceleration_mps2: Vec3::new(-r_m * w2 * c, -r_m * w2 * s, 0.0),
            jerk_mps3: Vec3::new(r_m * w2 * w * s, -r_m * w2 * w * c, 0.0),
            snap_mps4: Vec3::new(r_m * w2 * w2 * c, r_m * w2 * w2 * s, 0.0),
            yaw_rad: 0.3 * t,
            yaw_rate_radps: 0.3,
            yaw_accel_radps2: 0.0,
        }
    }

    #[test]
    fn hover_is_level_with_weight_thrust() {
        let st = flat_to_attitude(&FlatOutput::hover(Vec3::new(1.0, 2.0, 3.0), 0.5)).unwrap();
        assert_relative_eq!(st.thrust_accel_mps2, GRAVITY_MPS2, epsilon = 1e-5);
        assert_relative_eq!(st.attitude.tilt_rad(), 0.0, epsilon = 1e-3);
        assert_relative_eq!(st.attitude.yaw_rad(), 0.5, epsilon = 1e-5);
    }

    #[test]
    fn rates_match_finite_differences_of_attitude() {
        let dt = 1e-3;
        for k in 0..20 {
            let t = 0.1 * k as f32;
            let a = flat_to_attitude(&circle(t - dt, 2.0, 2.0)).unwrap();
            let b = flat_to_attitude(&circle(t + dt, 2.0, 2.0)).unwrap();
            let m = flat_to_attitude(&circle(t, 2.0, 2.0)).unwrap();
            // ω from R_aᵀ R_b ≈ exp(2 dt [ω]×)
            let dq = a.attitude.0.inverse() * b.attitude.0;
            let w_fd = dq.scaled_axis() / (2.0 * dt);
            assert_relative_eq!(w_fd.x, m.body_rate_radps.x(), epsilon = 5e-3);
            assert_relative_eq!(w_fd.y, m.body_rate_radps.y(), epsilon = 5e-3);
            assert_relative_eq!(w_fd.z, m.body_rate_radps.z(), epsilon = 5e-3);
            let dw = (b.body_rate_radps - a.body_rate_radps) * (1.0 / (2.0 * dt));
            assert_relative_eq!(dw.x(), m.body_accel_radps2.x(), epsilon = 0.05);
            assert_relative_eq!(dw.y(), m.body_accel_radps2.y(), epsilon = 0.05);
            assert_relative_eq!(dw.z(), m.body_accel_radps2.z(), epsilon = 0.05);
        }
    }

    #[test]
    fn free_fall_is_singular() {
        let mut r = FlatOutput::hover(Vec3::zeros(), 0.0);
        r.acceleration_mps2 = Vec3::new(0.0, 0.0, -GRAVITY_MPS2);
        assert!(flat_to_attitude(&r).is_none());
    }
}
