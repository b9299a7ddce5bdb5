//! The planner and the flight plan, checked on all 25 reference missions.

use cyb_core::graph::Trajectory;
use cyb_core::trajectory::{MAX_COEFFS, PiecewisePolynomial, PolySegment};
use cyb_missions::{FlightPlanOptions, Mission, TimedPoint, load, plan_flight, plan_rest_to_rest};
use std::path::Path;

fn reference_missions() -> Vec<Mission> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("reference");
    let mut paths: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    paths.sort();
    paths.iter().filter(|p| p.extension().is_some_and(|e| e == "yaml")).map(|p| load(p).unwrap()).collect()
}

fn mission_points(m: &Mission) -> Vec<TimedPoint> {
    std::iter::once(TimedPoint { t_s: 0.0, position_m: m.start_m, yaw_rad: 0.0 })
        .chain(m.waypoints.iter().map(|w| TimedPoint {
            t_s: w.time_s,
            position_m: w.position_m,
            yaw_rad: 0.0,
        }))
        .collect()
}

/// The `d`-th derivative of one axis of `seg` at local time `tau`, in f64, and the sum of the absolute
/// values of its terms (the scale its rounding error is relative to).
fn derivative(seg: &PolySegment, axis: usize, d: usize, tau: f64) -> (f64, f64) {
    let (mut value, mut scale) = (0.0, 0.0);
    for k in d..MAX_COEFFS {
        let falling: f64 = (0..d).map(|j| (k - j) as f64).product();
        let term = seg.coeffs[axis][k] as f64 * falling * tau.powi((k - d) as i32);
        value += term;
        scale += term.abs();
    }
    (value, scale)
}

/// Asserts continuity of derivatives `0..=max_order` on every axis at the joint after segment `i`.
fn assert_continuous(traj: &PiecewisePolynomial, i: usize, max_order: usize, what: &str) {
    let (left, right) = (traj.segment(i).unwrap(), traj.segment(i + 1).unwrap());
    for axis in 0..4 {
        for d in 0..=max_order {
            let (l, l_scale) = derivative(left, axis, d, left.duration_s as f64);
            let (r, r_scale) = derivative(right, axis, d, 0.0);
            let tolerance = 2e-5 * (l_scale + r_scale) + 1e-9;
            assert!((l - r).abs() <= tolerance, "{what}: joint {i}, axis {axis}, derivative {d}: {l} vs {r}");
        }
    }
}

#[test]
fn min_snap_passes_every_waypoint_on_time_and_is_c6_at_interior_points() {
    for m in reference_missions() {
        let traj = plan_rest_to_rest(&mission_points(&m)).unwrap_or_else(|e| panic!("{}: {e}", m.name));
        assert_eq!(traj.len(), m.waypoints.len());
        for (i, w) in m.waypoints.iter().enumerate() {
            let p = traj.evaluate(w.time_s as f32).position_m;
            let error_m = ((p.x() as f64 - w.position_m[0]).powi(2)
                + (p.y() as f64 - w.position_m[1]).powi(2)
                + (p.z() as f64 - w.position_m[2]).powi(2))
            .sqrt();
            assert!(error_m <= 1e-3, "{}: waypoint {i} missed by {error_m} m", m.name);
        }
        for i in 0..traj.len() - 1 {
            assert_continuous(&traj, i, 6, &m.name);
        }
        assert!((traj.duration_s() as f64 - m.duration_s()).abs() < 1e-4, "{}", m.name);
    }
}

#[test]
fn min_snap_is_at_rest_at_both_ends() {
    for m in reference_missions() {
        let traj = plan_rest_to_rest(&mission_points(&m)).unwrap();
        for t in [0.0, traj.duration_s()] {
            let f = traj.evaluate(t);
            assert!(f.velocity_mps.norm() < 1e-3, "{}: v = {:?} at {t}", m.name, f.velocity_mps);
            assert!(f.acceleration_mps2.norm() < 1e-2, "{}: a = {:?} at {t}", m.name, f.acceleration_mps2);
            assert!(f.jerk_mps3.norm() < 1e-1, "{}: j = {:?} at {t}", m.name, f.jerk_mps3);
        }
    }
}

#[test]
fn flight_plans_start_and_end_on_the_ground_with_consistent_phases() {
    let options = FlightPlanOptions::default();
    for m in reference_missions() {
        let plan = plan_flight(&m, &options).unwrap_or_else(|e| panic!("{}: {e}", m.name));
        let traj = &plan.trajectory;
        let end = m.waypoints.last().unwrap().position_m;
        let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol;

        // Phase times are ordered, and the mission phase lasts exactly the last arrival time.
        assert!(0.0 < plan.mission_start_s && plan.mission_start_s < plan.mission_end_s);
        assert!(plan.mission_end_s <= plan.landing_start_s && plan.landing_start_s < plan.landing_end_s);
        assert!(close(plan.mission_end_s - plan.mission_start_s, m.duration_s(), 1e-12));
        let mission_s: f64 =
            plan.mission_segments.clone().map(|i| traj.segment(i).unwrap().duration_s as f64).sum();
        assert!(close(mission_s, m.duration_s(), 1e-4), "{}", m.name);
        assert!(close(
            traj.segment_start_s(plan.mission_segments.start).unwrap() as f64,
            plan.mission_start_s,
            1e-4
        ));
        assert!(close(traj.duration_s() as f64, plan.landing_end_s, 1e-3), "{}", m.name);
        assert!(traj.segment(0).unwrap().duration_s >= 2.0 - 1e-6, "takeoff is at least 2 s");

        // Ground below the start at t = 0, ground below the end at the end.
        let first = traj.evaluate(0.0);
        assert_eq!(first.position_m.z(), 0.0);
        assert!(
            close(first.position_m.x() as f64, m.start_m[0], 1e-5)
                && close(first.position_m.y() as f64, m.start_m[1], 1e-5)
        );
        let last = traj.evaluate(traj.duration_s());
        assert!(last.position_m.z().abs() < 1e-4, "{}: lands at z = {}", m.name, last.position_m.z());
        assert!(
            close(last.position_m.x() as f64, end[0], 1e-4)
                && close(last.position_m.y() as f64, end[1], 1e-4)
        );
        // At rest and in place at the phase boundaries.
        for (t, p) in
            [(plan.mission_start_s, m.start_m), (plan.mission_end_s, end), (plan.landing_start_s, end)]
        {
            let f = traj.evaluate(t as f32);
            assert!(f.velocity_mps.norm() < 1e-2, "{}: moving at {t} s", m.name);
            assert!(close(f.position_m.z() as f64, p[2], 1e-3), "{}: z at {t} s", m.name);
        }
        // Continuous through jerk at every joint, C6 inside the mission.
        for i in 0..traj.len() - 1 {
            let inside = plan.mission_segments.contains(&i) && plan.mission_segments.contains(&(i + 1));
            assert_continuous(traj, i, if inside { 6 } else { 3 }, &m.name);
        }
        let peak_takeoff_mps = (0..=200)
            .map(|k| traj.evaluate(k as f32 * 0.005 * traj.segment(0).unwrap().duration_s).velocity_mps.z())
            .fold(0.0f32, f32::max);
        assert!(peak_takeoff_mps <= 1.0 + 1e-3, "{}: takeoff at {peak_takeoff_mps} m/s", m.name);
    }
}

#[test]
fn a_mission_below_the_ground_is_refused() {
    let mut m = reference_missions().remove(0);
    m.waypoints[2].position_m[2] = -0.5;
    let e = plan_flight(&m, &FlightPlanOptions::default()).unwrap_err().to_string();
    assert!(e.contains(&m.name) && e.contains("waypoint 2") && e.contains("below the ground"), "{e}");
}
