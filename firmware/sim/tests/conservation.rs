//! Conservation laws of the bare rigid body: a tumbling vehicle in free fall, no drag, no rotors, no
//! floor, keeps its energy (kinetic + potential) and its world-frame angular momentum.

mod scenario;

use cyb_core::vehicle::GRAVITY_MPS2;
use cyb_sim::Simulator;
use nalgebra::Vector3;
use scenario::disarmed;

fn energy_j(sim: &Simulator) -> f64 {
    let b = sim.body();
    b.kinetic_energy_j() + b.mass.mass_kg * f64::from(GRAVITY_MPS2) * b.state.position_m.z
}

#[test]
fn tumbling_free_fall_conserves_energy_and_angular_momentum_for_10_s() {
    let mut cfg = scenario::vacuum(Vector3::new(0.0, 0.0, 0.0));
    // Mostly about the intermediate principal axis (z for the reference vehicle): the unstable case,
    // which tumbles.
    cfg.initial.body_rate_radps = Vector3::new(1.0, -0.8, 6.0);
    cfg.initial.velocity_mps = Vector3::new(1.0, -2.0, 3.0);
    let mut sim = Simulator::new(cfg).unwrap();
    let e0 = energy_j(&sim);
    let l0 = sim.body().angular_momentum_world();
    let rot0 = sim.body().kinetic_energy_j();
    let (mut min_wz, mut max_wz) = (f64::MAX, f64::MIN);
    for _ in 0..10_000 {
        sim.step(&disarmed());
        let e = energy_j(&sim);
        let l = sim.body().angular_momentum_world();
        assert!((e - e0).abs() < 1e-7 * rot0.max(1.0), "energy drift {}", e - e0);
        assert!((l - l0).norm() < 1e-7 * l0.norm(), "momentum drift {:?}", l - l0);
        let wz = sim.truth_f64().body_rate_radps.z;
        (min_wz, max_wz) = (min_wz.min(wz), max_wz.max(wz));
    }
    // It really tumbled: most of the spin left the intermediate axis at some point.
    assert!(min_wz < 0.25 * max_wz, "no tumble: ω_z stayed in {min_wz}..{max_wz}");
    // Potential energy really was exchanged (it fell far).
    assert!(sim.truth_f64().position_m.z < -400.0);
}

#[test]
fn rotation_about_a_principal_axis_is_steady() {
    let mut cfg = scenario::vacuum(Vector3::new(0.0, 0.0, 0.0));
    cfg.initial.body_rate_radps = Vector3::new(0.0, 0.0, 4.0);
    let mut sim = Simulator::new(cfg).unwrap();
    for _ in 0..2000 {
        sim.step(&disarmed());
    }
    let w = sim.truth_f64().body_rate_radps;
    assert!((w - Vector3::new(0.0, 0.0, 4.0)).norm() < 1e-12);
    let yaw = sim.truth().attitude.yaw_rad();
    let expected = 8.0f64.sin().atan2(8.0f64.cos());
    assert!((f64::from(yaw) - expected).abs() < 1e-5, "yaw {yaw} vs {expected}");
}
