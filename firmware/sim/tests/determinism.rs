//! Reproducibility: the same seed gives a bit-identical run, another seed a different one.

mod scenario;

use cyb_sim::{SensorEvent, SensorEvents, SimConfig, Simulator, Truth, WindConfig};
use nalgebra::Vector3;
use scenario::uniform_command;

/// A 2 s flight with every noise source and gusty wind on: the truth and sensor streams.
fn run(seed: u64) -> (Vec<Truth>, Vec<SensorEvent>) {
    let mut cfg = SimConfig { seed, ..SimConfig::default() };
    cfg.sensors.gnss.timing.enabled = true;
    cfg.sensors.erpm.noise_std_erpm = 50.0;
    cfg.sensors.imu.gyro_initial_bias_std_radps = 0.01;
    cfg.wind = WindConfig {
        mean_mps: Vector3::new(2.0, 0.0, 0.0),
        gust_std_mps: Vector3::new(1.0, 1.0, 0.3),
        gust_time_constant_s: 0.5,
    };
    let mut sim = Simulator::new(cfg).unwrap();
    let mut truth = Vec::new();
    let mut stream = Vec::new();
    let mut events = SensorEvents::new();
    // Enough thrust to lift off (a vehicle resting on the floor is held by friction).
    let mut cmd = uniform_command(0.45, 4);
    cmd.throttle[0] = 0.47;
    for _ in 0..2000 {
        sim.step(&cmd);
        truth.push(*sim.truth_f64());
        sim.poll_sensors(&mut events);
        stream.extend(events.iter().copied());
    }
    (truth, stream)
}

#[test]
fn same_seed_is_bit_identical_other_seed_differs() {
    let (ta, sa) = run(42);
    let (tb, sb) = run(42);
    let (tc, sc) = run(43);
    assert!(sa.len() > 4000);
    // PartialEq on f64/f32 fields: bit-identical for non-NaN values.
    assert!(ta == tb, "truth differs between two runs with one seed");
    assert!(sa == sb, "sensor stream differs between two runs with one seed");
    assert!(ta.iter().zip(&ta[1..]).any(|(a, b)| a.position_m != b.position_m), "vehicle moved");
    assert!(ta != tc, "wind gusts must depend on the seed");
    assert!(sa != sc, "sensor noise must depend on the seed");
}
