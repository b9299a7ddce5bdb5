//! The outer-loop scenario: a circle of radius 2 m at 1 rad/s and 1 m height (about 2 m/s), and a
//! vehicle near it, a few centimetres off and tilted a little, sampled every outer step (250 Hz).
//! `cyb-bench-nn` and the Cortex-M7 `nn` rows both fly it.

use cyb_core::frames::{Attitude, Vec3};
use cyb_core::graph::Trajectory;
use cyb_core::time::TimeUs;
use cyb_core::types::{FlatOutput, Reference, VehicleState};

/// Outer step [s].
pub const DT_S: f32 = 0.004;

/// The circle.
#[derive(Clone, Copy, Debug, Default)]
pub struct Circle;

impl Trajectory for Circle {
    fn duration_s(&self) -> f32 {
        600.0
    }
    fn evaluate(&self, t: f32) -> FlatOutput {
        let (s, c) = libm::sincosf(t);
        FlatOutput {
            position_m: Vec3::new(2.0 * c, 2.0 * s, 1.0),
            velocity_mps: Vec3::new(-2.0 * s, 2.0 * c, 0.0),
            acceleration_mps2: Vec3::new(-2.0 * c, -2.0 * s, 0.0),
            jerk_mps3: Vec3::new(2.0 * s, -2.0 * c, 0.0),
            snap_mps4: Vec3::new(2.0 * c, 2.0 * s, 0.0),
            yaw_rad: 0.0,
            yaw_rate_radps: 0.0,
            yaw_accel_radps2: 0.0,
        }
    }
}

/// Step `k`: the state and the reference sampled at `k · DT_S`.
pub fn step(k: u64) -> (VehicleState, Reference) {
    let t = DT_S * k as f32;
    let f = Circle.evaluate(t);
    let wobble = libm::sinf(3.0 * t);
    let time = TimeUs(k * 4000);
    let state = VehicleState {
        time,
        position_m: f.position_m + Vec3::new(0.03 * wobble, -0.02, 0.01),
        velocity_mps: f.velocity_mps,
        attitude: Attitude::from_euler_rad(0.05 * wobble, -0.1, 0.02),
        body_rate_radps: Vec3::new(0.2 * wobble, 0.1, 0.0),
        acceleration_mps2: f.acceleration_mps2,
    };
    (state, Reference { time, trajectory_time_s: t, flat: f })
}
