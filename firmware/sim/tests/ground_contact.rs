//! The floor: resting, lifting off, hard and gentle touchdowns, and no tunnelling.

mod scenario;

use cyb_sim::{CrashReason, Simulator};
use nalgebra::Vector3;
use scenario::{disarmed, hover_command, uniform_command};

#[test]
fn resting_on_the_floor_is_not_a_touchdown_and_the_imu_reads_plus_g() {
    let mut sim = Simulator::new(cyb_sim::SimConfig::default()).unwrap();
    assert!(sim.on_ground());
    for _ in 0..1000 {
        sim.step(&disarmed());
    }
    let t = sim.truth_f64();
    assert_eq!(t.position_m, Vector3::zeros());
    assert_eq!(t.velocity_mps, Vector3::zeros());
    assert!(t.acceleration_mps2.norm() < 1e-9);
    assert!((t.specific_force_body_mps2 - Vector3::new(0.0, 0.0, 9.81)).norm() < 1e-5);
    assert!(sim.on_ground());
    assert!(sim.last_touchdown().is_none());
    assert!(sim.crash().is_none());
}

#[test]
fn thrust_above_weight_lifts_off_below_weight_does_not() {
    let v = cyb_core::vehicle::VehicleParams::reference();
    let (hover, _) = hover_command(&v);
    let mut sim = Simulator::new(cyb_sim::SimConfig::default()).unwrap();
    let below = uniform_command(hover.throttle[0] * 0.9, v.rotor_count);
    for _ in 0..500 {
        sim.step(&below);
        assert!(sim.on_ground());
    }
    let above = uniform_command(hover.throttle[0] * 1.2, v.rotor_count);
    for _ in 0..500 {
        sim.step(&above);
    }
    assert!(!sim.on_ground());
    assert!(sim.truth_f64().position_m.z > 0.1);
    assert!(sim.last_touchdown().is_none());
}

#[test]
fn a_drop_from_1_m_is_a_crash_and_never_goes_below_the_floor() {
    let mut sim = Simulator::new(scenario::at(Vector3::new(0.0, 0.0, 1.0))).unwrap();
    for _ in 0..2000 {
        sim.step(&disarmed());
        assert!(sim.truth_f64().position_m.z >= 0.0);
    }
    let crash = sim.crash().expect("a 1 m drop hits at about 4.4 m/s");
    assert_eq!(crash.reason, CrashReason::HardTouchdown);
    assert!((crash.speed_mps - (2.0 * 9.81f64).sqrt()).abs() < 0.05, "{crash}");
    assert!((crash.time.as_secs_f64() - (2.0 / 9.81f64).sqrt()).abs() < 0.002);
    assert!(crash.to_string().contains("hard touchdown"));
    assert!(sim.on_ground());
    assert_eq!(sim.truth_f64().velocity_mps.z, 0.0);
}

#[test]
fn a_gentle_touchdown_is_not_a_crash() {
    let mut cfg = scenario::at(Vector3::new(0.0, 0.0, 0.5));
    let v = cfg.vehicle;
    let (hover, omega) = hover_command(&v);
    cfg.initial.rotor_speed_radps = omega;
    let mut sim = Simulator::new(cfg).unwrap();
    let descend = uniform_command(hover.throttle[0] * 0.97, v.rotor_count);
    let mut steps = 0;
    while !sim.on_ground() && steps < 5000 {
        sim.step(&descend);
        steps += 1;
    }
    assert!(sim.on_ground(), "never reached the floor");
    let td = sim.last_touchdown().expect("touchdown recorded");
    assert!(td.speed_mps > 0.1 && td.speed_mps < 2.0, "touchdown at {} m/s", td.speed_mps);
    assert!(sim.crash().is_none());
    for _ in 0..200 {
        sim.step(&disarmed());
    }
    assert!(sim.on_ground() && sim.crash().is_none());
}

#[test]
fn touching_the_floor_upside_down_is_a_flip_crash() {
    let mut cfg = scenario::at(Vector3::new(0.0, 0.0, 0.1));
    // 0.1 m: a soft 1.4 m/s touchdown, but rolled ~100° by then.
    cfg.initial.body_rate_radps = Vector3::new(12.0, 0.0, 0.0);
    let mut sim = Simulator::new(cfg).unwrap();
    for _ in 0..1000 {
        sim.step(&disarmed());
    }
    let crash = sim.crash().expect("landed tumbling");
    assert!(crash.tilt_deg > 60.0, "{crash}");
    assert_eq!(crash.reason, CrashReason::Flip);
}

#[test]
fn sliding_stops_by_friction() {
    let mut cfg = cyb_sim::SimConfig::default();
    cfg.initial.velocity_mps = Vector3::new(1.0, 0.5, 0.0);
    let mut sim = Simulator::new(cfg).unwrap();
    for _ in 0..1000 {
        sim.step(&disarmed());
    }
    assert_eq!(sim.truth_f64().velocity_mps, Vector3::zeros());
    assert!(sim.truth_f64().position_m.x > 0.0);
}
