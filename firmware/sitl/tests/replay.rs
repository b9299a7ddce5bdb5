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
