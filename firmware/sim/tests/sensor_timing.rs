//! Sensor rates and latencies: MoCap and GNSS arrive late, stamped with the time they were taken,
//! and carry the truth of that earlier instant.

mod scenario;

use cyb_core::sensors::GnssAdapter;
use cyb_core::time::TimeUs;
use cyb_core::types::{GnssFix, GnssFixType, OdometrySource};
use cyb_sim::sensors::SensorsConfig;
use cyb_sim::{SensorEvent, SensorEvents, SimConfig, Simulator};
use nalgebra::Vector3;
use std::collections::HashMap;

/// Flies a moving vehicle (tumbling in vacuum, drifting sideways) and returns, per delivered
/// odometry sample, (delivery time, sample, truth position and velocity at the sample time).
fn odometry_in_flight(
    cfg: SimConfig,
    seconds: f64,
) -> Vec<(TimeUs, cyb_core::types::Odometry, Vector3<f64>, Vector3<f64>)> {
    let mut sim = Simulator::new(cfg).unwrap();
    let mut history = HashMap::new();
    let mut out = Vec::new();
    let mut events = SensorEvents::new();
    let steps = (seconds * 1e6) as u64 / sim.physics_period_us();
    for _ in 0..steps {
        sim.step(&scenario::disarmed());
        let t = sim.truth_f64();
        history.insert(t.time, (t.position_m, t.velocity_mps));
        sim.poll_sensors(&mut events);
        for e in &events {
            if let SensorEvent::Odometry(o) = e {
                let (p, v) = history[&o.time];
                out.push((sim.time(), *o, p, v));
            }
        }
    }
    out
}

fn moving(sensors: SensorsConfig) -> SimConfig {
    let mut cfg = scenario::vacuum(Vector3::new(0.0, 0.0, 0.0));
    cfg.initial.velocity_mps = Vector3::new(3.0, -2.0, 5.0);
    cfg.initial.body_rate_radps = Vector3::new(0.5, 1.0, 2.0);
    cfg.sensors = sensors;
    cfg
}

#[test]
fn mocap_is_200_hz_5_ms_late_and_matches_the_truth_of_its_sample_time() {
    let samples = odometry_in_flight(moving(SensorsConfig::default()), 2.0);
    assert!((samples.len() as i64 - 399).abs() <= 1, "{} samples in 2 s", samples.len());
    let mut max_err_m = 0.0f64;
    let mut max_gap_to_delivery_truth_m = 0.0f64;
    for (delivered, o, p_true, v_true) in &samples {
        assert_eq!(o.source, OdometrySource::MoCap);
        assert!(o.attitude.is_some() && o.velocity_mps.is_none());
        assert_eq!(delivered.0 - o.time.0, 5_000, "latency");
        assert_eq!(o.time.0 % 5_000, 0, "200 Hz grid");
        let err = (o.position_m.into_raw().cast::<f64>() - p_true).abs().max();
        max_err_m = max_err_m.max(err);
        // The truth 5 ms later is about |v|·5 ms away from the sample's truth.
        max_gap_to_delivery_truth_m = max_gap_to_delivery_truth_m.max(v_true.norm() * 0.005);
    }
    // 1 mm noise: every error within ~5σ (plus f32 rounding), but not all zero.
    assert!(max_err_m < 0.006 && max_err_m > 1e-4, "max error {max_err_m} m");
    // The vehicle moves at several m/s: a sample of the delivery-time truth would be centimetres off.
    assert!(max_gap_to_delivery_truth_m > 5.0 * max_err_m);
}

/// Flies like [`odometry_in_flight`] and returns, per delivered GNSS fix, (delivery time, fix, truth
/// position and velocity at the sample time).
fn gnss_in_flight(cfg: SimConfig, seconds: f64) -> Vec<(TimeUs, GnssFix, Vector3<f64>, Vector3<f64>)> {
    let mut sim = Simulator::new(cfg).unwrap();
    let mut history = HashMap::new();
    let mut out = Vec::new();
    let mut events = SensorEvents::new();
    let steps = (seconds * 1e6) as u64 / sim.physics_period_us();
    for _ in 0..steps {
        sim.step(&scenario::disarmed());
        let t = sim.truth_f64();
        history.insert(t.time, (t.position_m, t.velocity_mps));
        sim.poll_sensors(&mut events);
        for e in &events {
            if let SensorEvent::Gnss(f) = e {
                let (p, v) = history[&f.time];
                out.push((sim.time(), *f, p, v));
            }
        }
    }
    out
}

#[test]
fn gnss_is_10_hz_50_ms_late_and_converts_back_to_the_truth_of_its_sample_time() {
    let cfg = moving(SensorsConfig::outdoor());
    let origin = cfg.sensors.gnss.origin;
    let samples = gnss_in_flight(cfg, 3.0);
    assert!((samples.len() as i64 - 29).abs() <= 1, "{} samples in 3 s", samples.len());
    let mut adapter = GnssAdapter::new(Some(origin));
    for (delivered, fix, p_true, v_true) in &samples {
        assert_eq!(fix.fix, GnssFixType::RtkFixed);
        assert_eq!(delivered.0 - fix.time.0, 50_000);
        let o = adapter.convert(fix).expect("an RTK-fixed fix near the origin is accepted");
        assert_eq!(o.source, OdometrySource::Gnss);
        assert_eq!(o.time, fix.time);
        assert!(o.attitude.is_none());
        assert!((o.position_std_m - 0.02).abs() < 1e-6);
        // 2 cm and 5 cm/s noise: within 5σ.
        assert!((o.position_m.into_raw().cast::<f64>() - p_true).abs().max() < 0.1);
        let v = o.velocity_mps.expect("GNSS measures velocity").into_raw().cast::<f64>();
        assert!((v - v_true).abs().max() < 0.25);
    }
}

#[test]
fn every_sensor_runs_at_its_rate() {
    let mut sim = Simulator::new(SimConfig::default()).unwrap();
    let mut events = SensorEvents::new();
    let mut counts = [0usize; 7];
    for _ in 0..2000 {
        sim.step(&scenario::disarmed());
        sim.poll_sensors(&mut events);
        for e in &events {
            let k = match e {
                SensorEvent::Imu(_) => 0,
                SensorEvent::RotorFeedback(_) => 1,
                SensorEvent::Baro(_) => 2,
                SensorEvent::Mag(_) => 3,
                SensorEvent::Odometry(_) => 4,
                SensorEvent::Gnss(_) => 5,
                SensorEvent::Battery(_) => 6,
            };
            counts[k] += 1;
        }
    }
    // 2 s: IMU 1 kHz, eRPM 1 kHz (1 ms late), baro 50 Hz (10 ms late), mag 50 Hz, MoCap 200 Hz (5 ms late);
    // GNSS is off indoors; the battery monitor 50 Hz.
    assert_eq!(counts, [2000, 1999, 99, 100, 399, 0, 100]);
    assert_eq!(sim.sensors().dropped(), 0);
}
