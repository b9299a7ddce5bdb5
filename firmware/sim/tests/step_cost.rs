//! Cost of one physics step (with the default sensor suite and one poll per step), printed, not
//! asserted. Run in release:
//!
//! ```text
//! cargo test -p cyb-sim --release --test step_cost -- --ignored --nocapture
//! ```

mod scenario;

use cyb_sim::{SensorEvents, SimConfig, Simulator};
use nalgebra::Vector3;
use std::hint::black_box;
use std::time::Instant;

#[test]
#[ignore = "timing report; run in release with --ignored --nocapture"]
fn report_step_cost() {
    measure("default sensors", SimConfig::default());
    let mut bare = SimConfig::default();
    for t in [
        &mut bare.sensors.imu.timing,
        &mut bare.sensors.baro.timing,
        &mut bare.sensors.mag.timing,
        &mut bare.sensors.erpm.timing,
        &mut bare.sensors.mocap.timing,
        &mut bare.sensors.gnss.timing,
    ] {
        t.enabled = false;
    }
    measure("physics only", bare);
}

fn measure(label: &str, mut cfg: SimConfig) {
    cfg.initial.position_m = Vector3::new(0.0, 0.0, 50.0);
    let v = cfg.vehicle;
    let (cmd, omega) = scenario::hover_command(&v);
    cfg.initial.rotor_speed_radps = omega;
    let mut sim = Simulator::new(cfg).unwrap();
    let mut events = SensorEvents::new();
    let n = 2_000_000u32;
    let start = Instant::now();
    let mut count = 0usize;
    for _ in 0..n {
        sim.step(black_box(&cmd));
        sim.poll_sensors(&mut events);
        count += events.len();
    }
    let per_step_ns = start.elapsed().as_secs_f64() * 1e9 / f64::from(n);
    let sim_s = sim.time().as_secs_f64();
    println!(
        "{label}: {per_step_ns:.0} ns per step ({:.0}x real time at 1 kHz; {count} samples in {sim_s:.0} s)",
        1e6 / per_step_ns
    );
}
