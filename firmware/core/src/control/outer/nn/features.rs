//! The policy's input: the vehicle state and a window of the reference, in a frame that makes the
//! policy blind to where the vehicle is and which way the world's axes point.
//!
//! The frame `H` is the reference's heading frame at the window's start: origin at the vehicle,
//! z up, x along the reference yaw `ψ_r(τ₀)`. A world vector enters as `R_z(−ψ_r(τ₀)) v`. Moving the
//! whole scene (vehicle and plan) by a translation, or turning it about the vertical, leaves every
//! feature unchanged, so the network learns one law for every place and heading. The reference yaw
//! is planned and smooth, so `H` does not jump when the vehicle pitches through the vertical in a
//! Split-S (the vehicle's own Euler yaw does).
//!
//! With `τ_k = τ₀ + WINDOW_S[k]` (`τ₀` the sampler's progress), the vector is, in order:
//!
//! | rows | feature | unit |
//! |---|---|---|
//! | 6 per window sample | `p_r(τ_k) − p`, `v_r(τ_k)` in `H` | m, m/s |
//! | 3 per accel sample | `a_r(τ_k)` in `H` for `k` in [`ACCEL_SAMPLES`] | m/s² |
//! | 3 | `v` in `H` | m/s |
//! | 6 | body x and body z axes in `H` (the attitude, continuous; two columns of `R_z(−ψ_r) R`) | – |
//! | 3 | body rates `ω` (body frame, already invariant) | rad/s |
//! | 2 per yaw sample | `sin`, `cos` of `ψ_r(τ_k) − ψ_r(τ₀)` for `k` in [`YAW_SAMPLES`] | – |
//! | 1 | `ψ̇_r(τ₀)` | rad/s |
//!
//! The output is what MPCTC commands: `[T/m, ω_x, ω_y, ω_z]` (thrust acceleration in m/s², body
//! rates in rad/s).

use crate::graph::Trajectory;
use crate::types::{Reference, VehicleState};
use nalgebra::Vector3;

/// Where the window samples the plan, after the progress `τ₀` [s].
pub const WINDOW_S: [f32; 6] = [0.0, 0.1, 0.2, 0.3, 0.5, 0.8];
/// Window samples whose acceleration is an input.
pub const ACCEL_SAMPLES: [usize; 3] = [0, 2, 4];
/// Window samples whose yaw (relative to `ψ_r(τ₀)`) is an input.
pub const YAW_SAMPLES: [usize; 2] = [3, 5];

/// Inputs of the policy.
pub const FEATURES: usize = 6 * WINDOW_S.len() + 3 * ACCEL_SAMPLES.len() + 2 * YAW_SAMPLES.len() + 1 + 12;
/// Outputs of the policy: `[T/m, ω_x, ω_y, ω_z]`.
pub const OUTPUTS: usize = 4;
/// The layout's version: a policy file trained on another layout is refused. Bump it whenever
/// anything in this file changes what a row means.
pub const FEATURE_SET: u16 = 1;

/// The distance from the vehicle to the reference at the window's start [m]: the norm of rows
/// 0..3 (`p_r(τ₀) − p`; the frame's rotation does not change it).
pub fn position_error_m(x: &[f32; FEATURES]) -> f32 {
    libm::sqrtf(x[0] * x[0] + x[1] * x[1] + x[2] * x[2])
}

/// The feature vector (module docs) of `state` against `plan` from the progress of `reference`.
pub fn features(state: &VehicleState, reference: &Reference, plan: &dyn Trajectory) -> [f32; FEATURES] {
    let tau0 = reference.trajectory_time_s;
    let samples = WINDOW_S.map(|dt| plan.evaluate(tau0 + dt));
    let yaw0 = samples[0].yaw_rad;
    let (s, c) = libm::sincosf(yaw0);
    // R_z(−ψ): world → heading frame.
    let to_h = |v: Vector3<f32>| Vector3::new(c * v.x + s * v.y, -s * v.x + c * v.y, v.z);
    let p = state.position_m.raw();
    let mut out = [0.0f32; FEATURES];
    let mut i = 0;
    let mut push = |out: &mut [f32; FEATURES], v: Vector3<f32>| {
        out[i..i + 3].copy_from_slice(v.as_slice());
        i += 3;
    };
    for f in &samples {
        push(&mut out, to_h(f.position_m.raw() - p));
        push(&mut out, to_h(*f.velocity_mps.raw()));
    }
    for &k in &ACCEL_SAMPLES {
        push(&mut out, to_h(*samples[k].acceleration_mps2.raw()));
    }
    let r = state.attitude.matrix();
    push(&mut out, to_h(*state.velocity_mps.raw()));
    push(&mut out, to_h(r.column(0).into_owned()));
    push(&mut out, to_h(r.column(2).into_owned()));
    push(&mut out, *state.body_rate_radps.raw());
    for &k in &YAW_SAMPLES {
        let (sd, cd) = libm::sincosf(samples[k].yaw_rad - yaw0);
        out[i] = sd;
        out[i + 1] = cd;
        i += 2;
    }
    out[i] = samples[0].yaw_rate_radps;
    debug_assert_eq!(i + 1, FEATURES);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::{Attitude, Vec3};
    use crate::time::TimeUs;
    use crate::types::FlatOutput;

    /// A circle of radius 2 m at 1 rad/s about `centre`, yaw along the velocity plus `yaw_offset`.
    struct Circle {
        centre: Vector3<f32>,
        phase: f32,
    }
    impl Trajectory for Circle {
        fn duration_s(&self) -> f32 {
            10.0
        }
        fn evaluate(&self, t: f32) -> FlatOutput {
            let a = t + self.phase;
            let (s, c) = libm::sincosf(a);
            FlatOutput {
                position_m: Vec3::from_raw(self.centre + Vector3::new(2.0 * c, 2.0 * s, 0.5 * t)),
                velocity_mps: Vec3::new(-2.0 * s, 2.0 * c, 0.5),
                acceleration_mps2: Vec3::new(-2.0 * c, -2.0 * s, 0.0),
                jerk_mps3: Vec3::zeros(),
                snap_mps4: Vec3::zeros(),
                yaw_rad: a + core::f32::consts::FRAC_PI_2,
                yaw_rate_radps: 1.0,
                yaw_accel_radps2: 0.0,
            }
        }
    }

    /// A state off the plan by (0.3, −0.2, 0.1) m, turned with the plan's phase (so the offset is
    /// the same seen from the plan).
    fn state_near(plan: &Circle, t: f32, yaw_extra: f32) -> VehicleState {
        let f = plan.evaluate(t);
        let (s, c) = libm::sincosf(plan.phase);
        let offset = Vector3::new(0.3 * c + 0.2 * s, 0.3 * s - 0.2 * c, 0.1);
        VehicleState {
            time: TimeUs::ZERO,
            position_m: Vec3::from_raw(f.position_m.raw() + offset),
            velocity_mps: Vec3::from_raw(f.velocity_mps.raw() * 0.9),
            attitude: Attitude::from_euler_rad(0.1, -0.2, f.yaw_rad + yaw_extra),
            body_rate_radps: Vec3::new(0.3, -0.1, 1.0),
            acceleration_mps2: Vec3::zeros(),
        }
    }

    fn reference(t: f32, plan: &Circle) -> Reference {
        Reference { time: TimeUs::ZERO, trajectory_time_s: t, flat: plan.evaluate(t) }
    }

    #[test]
    fn the_features_do_not_change_when_the_scene_moves_or_turns() {
        let here = Circle { centre: Vector3::zeros(), phase: 0.0 };
        // The same scene, 7 m away and turned by 1.2 rad about the vertical.
        let there = Circle { centre: Vector3::new(7.0, -3.0, 0.0), phase: 1.2 };
        let a = features(&state_near(&here, 2.0, 0.05), &reference(2.0, &here), &here);
        // `there` at time t is `here` at t turned by 1.2 rad about its centre, so the state near it
        // is too.
        let b = features(&state_near(&there, 2.0, 0.05), &reference(2.0, &there), &there);
        for (k, (x, y)) in a.iter().zip(b.iter()).enumerate() {
            assert!((x - y).abs() < 2e-5, "feature {k}: {x} here, {y} there");
        }
    }

    #[test]
    fn the_features_see_a_position_error_in_the_heading_frame() {
        let plan = Circle { centre: Vector3::zeros(), phase: 0.0 };
        let a = features(&state_near(&plan, 2.0, 0.0), &reference(2.0, &plan), &plan);
        // p_r − p is −(0.3, −0.2, 0.1) in the world; the heading at t = 2 is 2 + π/2.
        let yaw = 2.0 + core::f32::consts::FRAC_PI_2;
        let (s, c) = libm::sincosf(yaw);
        let e = Vector3::new(-0.3f32, 0.2, -0.1);
        assert!((a[0] - (c * e.x + s * e.y)).abs() < 1e-5);
        assert!((a[1] - (-s * e.x + c * e.y)).abs() < 1e-5);
        assert!((a[2] - e.z).abs() < 1e-6);
        // The reference velocity along the heading is the circle's speed, 2 m/s, and 0.5 m/s up.
        assert!((a[3] - 2.0).abs() < 1e-5 && a[4].abs() < 1e-5 && (a[5] - 0.5).abs() < 1e-6);
        assert_eq!(a[FEATURES - 1], 1.0);
        // A different attitude changes the attitude rows.
        let b = features(&state_near(&plan, 2.0, 0.4), &reference(2.0, &plan), &plan);
        assert!((a[48] - b[48]).abs() > 0.1 || (a[49] - b[49]).abs() > 0.1);
    }
}
