//! The battery in the simulator: drained by the rotors, sampled by the monitor at its rate, sagging
//! under load, and emptied at full throttle in the time its capacity and current give.

mod scenario;

use approx::assert_relative_eq;
use cyb_sim::{BatteryConfig, SensorEvent, SensorEvents, SimConfig, Simulator};
use nalgebra::Vector3;
use scenario::{hover_command, uniform_command};

#[test]
fn the_monitor_reports_the_pack_at_50_hz_and_hover_draws_about_nine_amperes() {
    let mut cfg = scenario::at(Vector3::new(0.0, 0.0, 2.0));
    let (cmd, omega_hover) = hover_command(&cfg.vehicle);
    cfg.initial.rotor_speed_radps = omega_hover;
    let mut sim = Simulator::new(cfg).unwrap();
    let mut events = SensorEvents::new();
    let mut samples = Vec::new();
    for _ in 0..2000 {
        sim.step(&cmd);
        sim.poll_sensors(&mut events);
        samples.extend(events.iter().filter_map(|e| match e {
            SensorEvent::Battery(b) => Some(*b),
            _ => None,
        }));
    }
    assert_eq!(samples.len(), 100, "50 Hz over 2 s");
    let last = samples.last().unwrap();
    let b = sim.battery().state();
    assert_relative_eq!(f64::from(last.voltage_v), b.voltage_v, max_relative = 1e-5);
    // Hover: about 9 A from a 6S pack (the reference vehicle's figure in docs/faults.md).
    assert!((7.0..12.0).contains(&last.current_a), "hover current {} A", last.current_a);
    assert!((21.0..25.2).contains(&last.voltage_v), "hover voltage {} V", last.voltage_v);
    // 2 s at that current.
    assert_relative_eq!(
        f64::from(last.consumed_mah),
        f64::from(last.current_a) * 1.98 / 3.6,
        max_relative = 0.02
    );
}

#[test]
fn the_voltage_sags_under_load_by_the_current_times_the_resistance() {
    let cfg = SimConfig {
        ground: cyb_sim::GroundConfig { enabled: false, ..Default::default() },
        ..SimConfig::default()
    };
    let r = cfg.battery.pack_resistance_ohm();
    let mut sim = Simulator::new(cfg).unwrap();
    let rest = *sim.battery().state();
    let full = uniform_command(1.0, 4);
    for _ in 0..200 {
        sim.step(&full);
    }
    let loaded = *sim.battery().state();
    assert!(loaded.current_a > 100.0, "full throttle draws {} A", loaded.current_a);
    let ocv = cfg.battery.open_circuit_v(loaded.soc);
    assert_relative_eq!(loaded.voltage_v, ocv - loaded.current_a * r, epsilon = 1e-9);
    assert!(rest.voltage_v - loaded.voltage_v > 3.0, "sag {} → {} V", rest.voltage_v, loaded.voltage_v);
}

#[test]
fn full_throttle_empties_the_pack_in_its_capacity_over_its_current() {
    let battery = BatteryConfig::default();
    let cfg = SimConfig {
        ground: cyb_sim::GroundConfig { enabled: false, ..Default::default() },
        ..SimConfig::default()
    };
    let mut sim = Simulator::new(cfg).unwrap();
    let full = uniform_command(1.0, 4);
    let mut steps = 0u64;
    while sim.battery().state().soc > 0.0 {
        sim.step(&full);
        steps += 1;
        assert!(steps < 120_000, "not empty after 120 s");
    }
    let t_s = steps as f64 * 1e-3;
    // Independently: at the rotors' steady full speed the shaft power P is constant, so the time to
    // empty is ∫₀^C dq / I(q), I = P/(η·V) + I_av, V the high root of V² − E·V + R·P/η = 0
    // (Simpson's rule over the charge, 2000 panels).
    let v = &cfg.vehicle;
    let w = f64::from(v.motor.omega_max_radps);
    let p_shaft =
        4.0 * f64::from(v.motor.torque_per_thrust_m) * f64::from(v.motor.thrust_coeff_n_s2) * w.powi(3);
    let r = battery.pack_resistance_ohm();
    let current = |soc: f64| {
        let e = battery.open_circuit_v(soc) - r * battery.avionics_current_a;
        let p_el = p_shaft / battery.efficiency;
        let disc = e * e - 4.0 * r * p_el;
        assert!(disc > 0.0, "the default pack delivers full throttle down to empty");
        let v = 0.5 * (e + disc.sqrt());
        p_el / v + battery.avionics_current_a
    };
    let n = 2000;
    let c_as = battery.capacity_mah * 3.6;
    let h = 1.0 / n as f64;
    let integral: f64 = (0..=n)
        .map(|k| {
            let weight = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            weight / current(1.0 - k as f64 * h)
        })
        .sum::<f64>()
        * h
        / 3.0
        * c_as;
    // The rotors take about 0.1 s (4 τ) to reach full speed, drawing less meanwhile.
    assert!(t_s > integral && t_s < integral + 0.2, "empty after {t_s} s, expected {integral} s");
    assert!((10.0..40.0).contains(&t_s), "a 1300 mAh pack at full throttle: {t_s} s");
}
