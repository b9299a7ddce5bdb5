//! The learned outer controller's operations counted: one `nn` outer update (the features of the
//! state against the plan, the baked policy's MLP, its geometric prior and the clamps) and the MLP
//! forward pass alone, on `cyb_bench_scenarios::outer`'s circle (as `cyb-bench-nn` on the host).
//! Each call's inputs are built untimed before it.

use crate::counter::{InstructionCounter, Summary};
use cyb_bench_scenarios::outer::{Circle, step};
use cyb_core::control::outer::nn::features::{FEATURES, features};
use cyb_core::control::outer::{GeometricGains, NnController};
use cyb_core::graph::OuterController;
use cyb_core::types::{Reference, VehicleState};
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

struct Bench {
    controller: NnController,
    state: VehicleState,
    reference: Reference,
    features: [f32; FEATURES],
    faults: u32,
}

fn prepare(b: &mut Bench, k: u32) {
    (b.state, b.reference) = step(u64::from(k));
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
        Row {
            name: "NN outer update (features + MLP + geometric prior)",
            summary: update,
            faults: update_faults,
        },
        Row { name: "NN MLP forward (62-64-64-4, tanh)", summary: forward, faults: 0 },
    ])
}
