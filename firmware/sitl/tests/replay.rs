//! Deterministic replay: the same seed gives a bit-identical flight; another seed does not.

use cyb_sitl::{FlightOptions, fly_file};
use nalgebra::Vector3;
use std::path::Path;

fn gusty(seed: u64) -> FlightOptions {
    let mut o = FlightOptions { seed, record_trace: true, ..FlightOptions::default() };
    // Seeded gusts make the seed matter even with the truth estimator.
    o.sim.wind.mean_mps = Vector3::new(1.0, 0.0, 0.0);
    o.sim.wind.gust_std_mps = Vector3::new(0.8, 0.8, 0.3);
    o
}

#[test]
fn same_seed_same_flight_bit_for_bit() {
    let mission = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../missions/data/indoor_slalom_slow.toml");
    let a = fly_file(&mission, &gusty(42)).unwrap();
    let b = fly_file(&mission, &gusty(42)).unwrap();
    let c = fly_file(&mission, &gusty(43)).unwrap();
    assert!(a.report.completed, "{:?}", a.report);
    assert!(!a.trace.is_empty());
    assert_eq!(a.trace.len(), b.trace.len());
    for (x, y) in a.trace.iter().zip(&b.trace) {
        // Bit-identical, NaN included.
        assert_eq!(x.time, y.time);
        for k in 0..3 {
            assert_eq!(x.true_position_m[k].to_bits(), y.true_position_m[k].to_bits(), "at {:?}", x.time);
            assert_eq!(x.estimated_position_m[k].to_bits(), y.estimated_position_m[k].to_bits());
        }
        assert_eq!(x.throttle.map(f32::to_bits), y.throttle.map(f32::to_bits));
    }
    assert_eq!(a.report.rms_error_m.to_bits(), b.report.rms_error_m.to_bits());
    let differs = a.trace.iter().zip(&c.trace).any(|(x, y)| x.true_position_m != y.true_position_m);
    assert!(differs, "a different seed must give a different gust draw");
}

/// Every trace sample is one instant: the recorded truth is the state at the sample's time, the
/// same step as the estimate (an earlier version recorded the truth after the physics step, so
/// the estimate looked one step late: 1 ms × the body rate of attitude error).
#[test]
fn trace_samples_truth_and_estimate_at_the_same_instant() {
    let mission = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../missions/data/indoor_circle_slow.toml");
    let mut o = FlightOptions { record_trace: true, ..FlightOptions::default() };
    o.selection.estimator = cyb_core::variants::EstimatorKind::Truth;
    let out = fly_file(&mission, &o).unwrap();
    assert!(out.report.completed, "{:?}", out.report);
    let mut flying = 0;
    for s in &out.trace {
        assert_eq!(s.truth.position_m, s.true_position_m, "at {:?}", s.time);
        let Some(e) = s.estimate else { continue };
        if s.truth.velocity_mps.norm() > 1.0 {
            // The truth estimator passes the state through (f32): equal to float precision.
            flying += 1;
            assert!((e.position_m - s.truth.position_m).norm() < 1e-4, "at {:?}", s.time);
            assert!(e.attitude.angle_to(&s.truth.attitude) < 1e-5, "at {:?}", s.time);
        }
    }
    assert!(flying > 1000, "{flying} samples in flight");
}
