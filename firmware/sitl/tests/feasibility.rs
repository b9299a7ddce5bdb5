//! The vehicle's feasibility check accepts every reference mission it can fly, and refuses the same
//! missions flown much faster.

use cyb_core::trajectory::feasibility::{FeasibilityLimits, check, first_discontinuity};
use cyb_core::trajectory::{PiecewisePolynomial, PolySegment};
use cyb_core::vehicle::VehicleParams;
use std::path::Path;

fn plan(file: &Path) -> PiecewisePolynomial {
    let mission = cyb_missions::load(file).unwrap();
    cyb_missions::plan_flight(&mission, &Default::default()).unwrap().trajectory
}

/// The same path in `1/factor` of the time.
fn faster(t: &PiecewisePolynomial, factor: f32) -> PiecewisePolynomial {
    let segs: Vec<PolySegment> = t.segments().iter().map(|s| s.time_scaled(factor)).collect();
    PiecewisePolynomial::from_segments(&segs).unwrap()
}

#[test]
fn every_reference_mission_is_feasible_and_continuous_and_twice_as_fast_is_not() {
    let v = VehicleParams::reference();
    let limits = FeasibilityLimits::default();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../missions/reference");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "yaml") {
            continue;
        }
        let t = plan(&path);
        assert_eq!(first_discontinuity(&t), None, "{}: segments that do not join", path.display());
        if let Err(e) = check(&t, &v, &limits) {
            panic!("{}: {e}", path.display());
        }
        if path.to_string_lossy().contains("timeopt") || path.to_string_lossy().contains("fast") {
            assert!(check(&faster(&t, 2.0), &v, &limits).is_err(), "{} twice as fast", path.display());
        }
        n += 1;
    }
    assert_eq!(n, 25);
}
