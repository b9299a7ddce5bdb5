//! The learned outer controller's operations counted: one `nn` outer update (the features of the
//! state against the plan, the baked policy's MLP, its geometric prior and the clamps) and the MLP
//! forward pass alone.
//!
//! The plan is a circle of radius 2 m at 1 rad/s; each call's state is a point on it, off by a few
//! centimetres and tilted a little, built untimed before the call.

use crate::counter::{InstructionCounter, Summary};
use cyb_core::control::outer::nn::features::{FEATURES, features};
use cyb_core::control::outer::{GeometricGains, NnController};
use cyb_core::frames::{Attitude, Vec3};
use cyb_core::graph::{OuterController, Trajectory};
use cyb_core::time::TimeUs;
use cyb_core::types::{FlatOutput, Reference, VehicleState};
use cyb_core::vehicle::VehicleParams;

/// One counted row.
pub struct Row {
    /// What was counted.
    pub name: &'static str,
    /// Instructions per call.
    pub summary: Summary,
    /// Updates that returned a fault.
    pub faults: u32,
}

struct Circle;

impl Trajectory for Circle {
    fn duration_s(&self) -> f32 {
        60.0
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

struct Bench {
    controller: NnController,
    state: VehicleState,
    reference: Reference,
    features: [f32; FEATURES],
    faults: u32,
}

fn prepare(b: &mut Bench, k: u32) {
    let t = 0.004 * k as f32;
    let f = Circle.evaluate(t);
    let wobble = libm::sinf(3.0 * t);
    b.reference = Reference { time: TimeUs(u64::from(k) * 4000), trajectory_time_s: t, flat: f };
    b.state = VehicleState {
        time: b.reference.time,
        position_m: f.position_m + Vec3::new(0.03 * wobble, -0.02, 0.01),
        velocity_mps: f.velocity_mps,
        attitude: Attitude::from_euler_rad(0.05 * wobble, -0.1, 0.02),
        body_rate_radps: Vec3::new(0.2 * wobble, 0.1, 0.0),
        acceleration_mps2: f.acceleration_mps2,
    };
    b.features = features(&b.state, &b.reference, &Circle);
}

/// Counts both rows; `None` when the baked policy does not load (the caller reports it).
pub fn count(counter: &InstructionCounter) -> Option<[Row; 2]> {
    let vehicle = VehicleParams::reference();
    let controller = NnController::baked(vehicle, GeometricGains::agile()).ok()?;
    let mut b = Bench {
        controller,
        state: VehicleState::default(),
        reference: Reference::default(),
        features: [0.0; FEATURES],
        faults: 0,
    };
    let update = counter.per_call(&mut b, prepare, |b, _| {
        if b.controller.update(&b.state, &b.reference, &Circle).is_err() {
            b.faults += 1;
        }
    });
    let update_faults = b.faults;
    let forward = counter.per_call(&mut b, prepare, |b, _| {
        let y = b.controller.policy().infer(&b.features);
        core::hint::black_box(y);
    });
    Some([
        Row { name: "NN outer update (features + MLP + prior)", summary: update, faults: update_faults },
        Row { name: "NN MLP forward (62-64-64-4, tanh)", summary: forward, faults: 0 },
    ])
}
