//! Preparing an upload: polynomial files, a mission's segments, placement, the local check and the
//! summary, on the reference missions and on hand-made trajectories.

use cyb_core::frames::Vec3;
use cyb_core::graph::Trajectory;
use cyb_core::trajectory::feasibility::{FeasibilityLimits, first_discontinuity};
use cyb_core::trajectory::{MAX_COEFFS, PiecewisePolynomial, PolySegment};
use cyb_core::vehicle::{GRAVITY_MPS2, VehicleParams};
use cyb_missions::upload::{
    Placement, TrajectoryKind, UploadCheckError, VehicleVerdict, check_for_upload, load_trajectory,
    mission_segments, parse_poly_toml, summarize, to_poly_toml,
};
use cyb_missions::{FlightPlanOptions, Mission, TimedWaypoint, load, plan_flight};
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data").join(name)
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(name)
}

/// The vehicle's defaults: `TRJ_THRUST_FRAC`, `TRJ_MAX_TILT` and `TRJ_RATE_FRAC` default to
/// `FeasibilityLimits::default()` (`params/src/table.rs` reads them from `CoreDefaults::feasibility`).
fn vehicle_defaults() -> (VehicleParams, FeasibilityLimits) {
    (VehicleParams::reference(), FeasibilityLimits::default())
}

fn check(segments: &[PolySegment]) -> Result<(), UploadCheckError> {
    let (v, l) = vehicle_defaults();
    check_for_upload(segments, &v, &l)
}

fn trajectory(segments: &[PolySegment]) -> PiecewisePolynomial {
    PiecewisePolynomial::from_segments(segments).unwrap()
}

/// A file in a fresh temporary directory, removed with it.
struct TempFile(PathBuf);

impl TempFile {
    fn new(name: &str, text: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("cyb-missions-upload-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        Self(path)
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if let Some(dir) = self.0.parent() {
            // Best effort: a leftover temporary directory is harmless.
            let _ = std::fs::remove_dir_all(dir);
        }
    }
}

/// The same path in `1/factor` of the time.
fn faster(segments: &[PolySegment], factor: f32) -> Vec<PolySegment> {
    segments.iter().map(|s| s.time_scaled(factor)).collect()
}

/// A rest-to-rest septic step of `distance_m` on `axis` (0 = x, 2 = z) in `duration_s`, at 1 m height.
fn step(axis: usize, distance_m: f32, duration_s: f32) -> PolySegment {
    let mut s = PolySegment::hold(Vec3::new(0.0, 0.0, 1.0), 0.0, duration_s);
    let shape = [35.0, -84.0, 70.0, -20.0];
    for (i, a) in shape.iter().enumerate() {
        s.coeffs[axis][4 + i] = distance_m * a / duration_s.powi(4 + i as i32);
    }
    s
}

// --- polynomial file -------------------------------------------------------------------------------

#[test]
fn a_planned_mission_round_trips_through_the_poly_file_bit_for_bit() {
    let segments = mission_segments(&load(data("indoor_figure8_slow.toml")).unwrap()).unwrap();
    let text = to_poly_toml(&segments, Some("figure \"8\"\nslow"));
    let back = parse_poly_toml(&text, "roundtrip.toml").unwrap();
    assert_eq!(back.len(), segments.len());
    for (a, b) in segments.iter().zip(&back) {
        assert_eq!(a.duration_s.to_bits(), b.duration_s.to_bits());
        for (ra, rb) in a.coeffs.iter().zip(&b.coeffs) {
            assert_eq!(ra.map(f32::to_bits), rb.map(f32::to_bits));
        }
    }
    let file = TempFile::new("figure8.toml", &text);
    let loaded = load_trajectory(&file.0).unwrap();
    assert_eq!(loaded.kind, TrajectoryKind::Polynomial { name: Some("figure \"8\"\nslow".to_string()) });
    assert_eq!(loaded.segments, segments);
}

#[test]
fn every_poly_error_names_the_file_the_segment_and_the_field() {
    let head = "format_version = 1\nframe = \"enu\"\n";
    let good = "\n[[segment]]\nduration_s = 1.0\nx = [0.0]\ny = [0.0]\nz = [1.0]\nyaw = [0.0]\n";
    let cases: [(String, &str); 8] = [
        (
            format!(
                "{head}{good}{good}{good}\n[[segment]]\nduration_s = 1.0\nx = [0, 1, 2, 3, 4, 5, 6, 7, 8]\ny = []\nz = []\nyaw = []\n"
            ),
            "bad.toml: segment[3].x: 9 coefficients, at most 8",
        ),
        (
            format!("{head}\n[[segment]]\nduration_s = -1\nx = []\ny = []\nz = []\nyaw = []\n"),
            "bad.toml: segment[0].duration_s = -1: must be > 0",
        ),
        (
            format!("{head}\n[[segment]]\nduration_s = 0.0\nx = []\ny = []\nz = []\nyaw = []\n"),
            "bad.toml: segment[0].duration_s = 0: must be > 0",
        ),
        (
            format!(
                "{head}{good}\n[[segment]]\nduration_s = 1.0\nx = []\ny = [0.0, 1.0, nan]\nz = []\nyaw = []\n"
            ),
            "bad.toml: segment[1].y[2] = NaN: must be a finite number",
        ),
        (
            format!("{head}\n[[segment]]\nduration_s = inf\nx = []\ny = []\nz = []\nyaw = []\n"),
            "bad.toml: segment[0].duration_s = inf: must be a finite number",
        ),
        (
            format!("{head}{good}\n[[segment]]\nduration_s = 1.0\nx = []\ny = []\nz = []\nyaw = [-inf]\n"),
            "bad.toml: segment[1].yaw[0] = -inf: must be a finite number",
        ),
        (
            format!("{head}\n[[segment]]\nduration_s = 1.0\nx = []\ny = []\nz = []\nyaw = []\nvx = [1.0]\n"),
            "vx",
        ),
        (format!("{head}\n[[segment]]\nduration_s = 1.0\nx = []\ny = []\nyaw = []\n"), "`z`"),
    ];
    for (text, expected) in &cases {
        let e = parse_poly_toml(text, "bad.toml").unwrap_err().to_string();
        assert!(e.starts_with("bad.toml: "), "{e}");
        assert!(e.contains(expected), "expected {expected:?} in {e:?}");
    }
    // Unknown and missing keys are the parser's message, with the line they are on.
    let unknown = parse_poly_toml(&cases[6].0, "bad.toml").unwrap_err().to_string();
    assert!(unknown.contains("unknown field") && unknown.contains("line 10"), "{unknown}");
    let top = parse_poly_toml(&format!("{head}speed = 2\n"), "bad.toml").unwrap_err().to_string();
    assert!(top.contains("unknown field") && top.contains("speed"), "{top}");
}

#[test]
fn the_fixture_reads_as_written_and_is_flyable() {
    let file = load_trajectory(fixture("hop_poly.toml")).unwrap();
    assert_eq!(file.kind.to_string(), "polynomial trajectory 'hop'");
    assert_eq!(file.segments.len(), 3);
    assert_eq!(file.segments[1].coeffs[0], [0.0, 0.0, 0.0, 0.0, 2.1875, -2.625, 1.09375, -0.15625]);
    assert_eq!(check(&file.segments), Ok(()));
    let s = summarize(&trajectory(&file.segments), &VehicleParams::reference());
    assert_eq!((s.duration_s, s.start_enu_m, s.end_enu_m), (4.0, [0.0, 0.0, 1.0], [1.0, 0.0, 1.0]));
    assert!((s.peak_speed_mps - 1.09375).abs() < 1e-5, "{}", s.peak_speed_mps);
    let expected = [([0.0, 0.0, 1.0], s.bbox_min_enu_m), ([1.0, 0.0, 1.0], s.bbox_max_enu_m)];
    for (want, got) in expected {
        assert!(want.iter().zip(got).all(|(w, g)| (w - g).abs() < 1e-5), "{got:?}, not {want:?}");
    }
}

// --- trajectory source -----------------------------------------------------------------------------

#[test]
fn files_are_told_apart_by_extension_and_content() {
    let toml = load_trajectory(data("indoor_circle_slow.toml")).unwrap();
    assert_eq!(
        toml.kind,
        TrajectoryKind::Mission { name: "indoor_circle_slow".to_string(), waypoint_count: 39 }
    );
    assert_eq!(toml.kind.to_string(), "mission 'indoor_circle_slow' (39 waypoints)");
    let yaml_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/indoor_circle_slow.yaml");
    let yaml = load_trajectory(&yaml_path).unwrap();
    assert_eq!(yaml.kind, toml.kind);
    assert_eq!(yaml.segments, toml.segments);

    // A polynomial file without segments is still one (and the check then says it is empty).
    let empty = TempFile::new("empty.toml", "format_version = 1\nframe = \"enu\"\n");
    let loaded = load_trajectory(&empty.0).unwrap();
    assert_eq!(loaded.kind, TrajectoryKind::Polynomial { name: None });
    assert_eq!(check(&loaded.segments), Err(UploadCheckError::NoSegments));
    let e = check(&loaded.segments).unwrap_err();
    assert_eq!((e.vehicle_verdict(), e.failed_segment()), (VehicleVerdict::Invalid, None));
}

#[test]
fn a_missing_file_or_an_unknown_extension_names_the_path() {
    let missing = fixture("no_such_file.toml");
    let e = load_trajectory(&missing).unwrap_err().to_string();
    let os = std::fs::read_to_string(&missing).unwrap_err().to_string();
    assert_eq!(e, format!("{}: cannot read the trajectory file: {os}", missing.display()));
    let e = load_trajectory("mission.json").unwrap_err().to_string();
    assert!(e.starts_with("mission.json: unknown trajectory file extension"), "{e}");
    // A mission file's own errors still name the file and the field.
    let bad = TempFile::new("bad_mission.toml", "format_version = 1\nname = \"x\"\nenv = \"space\"\n");
    let e = load_trajectory(&bad.0).unwrap_err().to_string();
    assert!(e.contains("bad_mission.toml") && e.contains("missing field"), "{e}");
}

// --- mission segments ------------------------------------------------------------------------------

#[test]
fn a_missions_segments_start_at_rest_pass_each_waypoint_on_time_and_end_at_rest() {
    let mission = load(data("indoor_circle_slow.toml")).unwrap();
    let segments = mission_segments(&mission).unwrap();
    assert_eq!(segments.len(), mission.waypoints.len());
    let t = trajectory(&segments);
    assert!((f64::from(t.duration_s()) - mission.duration_s()).abs() < 1e-4);

    let start = t.evaluate(0.0);
    let end = t.evaluate(t.duration_s());
    for (f, p) in [(&start, mission.start_m), (&end, mission.waypoints.last().unwrap().position_m)] {
        let error_m = (f.position_m - Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32)).norm();
        assert!(error_m < 1e-4, "{error_m} m from {p:?}");
        assert!(f.velocity_mps.norm() < 1e-3, "{:?}", f.velocity_mps);
        assert!(f.acceleration_mps2.norm() < 1e-2, "{:?}", f.acceleration_mps2);
        assert!(f.jerk_mps3.norm() < 1e-1, "{:?}", f.jerk_mps3);
    }
    for (i, w) in mission.waypoints.iter().enumerate() {
        let p = t.evaluate(w.time_s as f32).position_m;
        let q = Vec3::new(w.position_m[0] as f32, w.position_m[1] as f32, w.position_m[2] as f32);
        assert!((p - q).norm() < 1e-3, "waypoint {i} missed by {} m", (p - q).norm());
    }
    assert_eq!(first_discontinuity(&t), None);
}

#[test]
fn a_missions_segments_are_the_flight_plans_mission_phase_with_the_same_yaw() {
    // Yaw 3 then −3 rad: unwrapped to 2π − 3, a short turn through π, not a long one through 0.
    let waypoint = |time_s, x, yaw_rad| TimedWaypoint { time_s, position_m: [x, 0.0, 1.0], yaw_rad };
    let mut mission = load(data("indoor_circle_slow.toml")).unwrap();
    mission.waypoints =
        vec![waypoint(2.0, 1.0, Some(3.0)), waypoint(4.0, 2.0, Some(-3.0)), waypoint(6.0, 3.0, None)];
    let segments = mission_segments(&mission).unwrap();
    let plan = plan_flight(&mission, &FlightPlanOptions::default()).unwrap();
    assert_eq!(segments, plan.trajectory.segments()[plan.mission_segments.clone()]);
    let t = trajectory(&segments);
    assert_eq!(t.evaluate(0.0).yaw_rad, 0.0);
    assert!((t.evaluate(4.0).yaw_rad - (std::f32::consts::TAU - 3.0)).abs() < 1e-4);
    assert!((t.evaluate(6.0).yaw_rad - (std::f32::consts::TAU - 3.0)).abs() < 1e-4);
    assert!(mission_segments(&Mission { waypoints: vec![], ..mission }).is_err());
}

// --- placement -------------------------------------------------------------------------------------

#[test]
fn relative_placement_puts_the_start_on_the_vehicle_and_keeps_the_shape() {
    let segments = mission_segments(&load(data("indoor_slalom_slow.toml")).unwrap()).unwrap();
    let vehicle_enu_m = [12.5, -40.25, 3.0];
    let placed = Placement::Relative { vehicle_enu_m }.placed(&segments);
    let (before, after) = (trajectory(&segments), trajectory(&placed));
    let start = after.evaluate(0.0).position_m;
    assert_eq!([start.x(), start.y(), start.z()], vehicle_enu_m);
    let offset = after.evaluate(0.0).position_m - before.evaluate(0.0).position_m;
    for k in 0..=100 {
        let t = before.duration_s() * k as f32 / 100.0;
        let (a, b) = (before.evaluate(t), after.evaluate(t));
        assert!((b.position_m - a.position_m - offset).norm() < 1e-4, "at {t} s");
        assert_eq!(a.velocity_mps, b.velocity_mps);
        assert_eq!(a.yaw_rad, b.yaw_rad);
    }
    assert_eq!(check(&placed), Ok(()));
    assert_eq!(Placement::Absolute.placed(&segments), segments);
}

// --- local check -----------------------------------------------------------------------------------

#[test]
fn every_slow_reference_mission_passes_the_local_check() {
    let mut n = 0;
    for entry in std::fs::read_dir(data("")).unwrap() {
        let path = entry.unwrap().path();
        if !path.to_string_lossy().ends_with("_slow.toml") {
            continue;
        }
        let file = load_trajectory(&path).unwrap();
        if let Err(e) = check(&file.segments) {
            panic!("{}: {e}", path.display());
        }
        n += 1;
    }
    assert_eq!(n, 8);
}

#[test]
fn a_discontinuous_trajectory_is_refused_at_the_later_segment() {
    let mut segments = mission_segments(&load(data("indoor_circle_slow.toml")).unwrap()).unwrap();
    segments[12].coeffs[1][0] += 0.2;
    let e = check(&segments).unwrap_err();
    assert_eq!((e.vehicle_verdict(), e.failed_segment()), (VehicleVerdict::Invalid, Some(12)));
    let m = e.to_string();
    assert!(m.starts_with("segment 12 at t = "), "{m}");
    assert!(m.contains("does not join segment 11: position jumps 0.200 m (at most 0.01 m)"), "{m}");
    assert!(m.contains("(ENU ["), "{m}");
}

#[test]
fn an_over_long_trajectory_is_refused_where_it_passes_600_s() {
    let hold = |d| PolySegment::hold(Vec3::new(0.0, 0.0, 1.0), 0.0, d);
    let segments = [hold(200.0), hold(200.0), hold(150.0), hold(100.0), hold(1.0)];
    let e = check(&segments).unwrap_err();
    assert_eq!(e, UploadCheckError::TooLong { segment: 3, total_s: 650.0 });
    assert_eq!(e.failed_segment(), Some(3));
    assert_eq!(
        e.to_string(),
        "segment 3 brings the total duration to 650.0 s, over the 600 s the vehicle accepts"
    );
}

#[test]
fn a_nan_coefficient_is_refused_by_name() {
    let mut segments = mission_segments(&load(data("indoor_circle_slow.toml")).unwrap()).unwrap();
    segments[7].coeffs[2][5] = f32::NAN;
    let e = check(&segments).unwrap_err();
    assert_eq!((e.vehicle_verdict(), e.failed_segment()), (VehicleVerdict::Invalid, Some(7)));
    assert_eq!(
        e.to_string(),
        "segment 7: the coefficient of τ^5 on z is NaN: every coefficient must be finite"
    );
}

#[test]
fn an_infeasible_trajectory_names_the_limit_its_parameter_the_time_and_the_place() {
    // Ten times as fast: the rates the slow circle needs grow a hundredfold and more.
    let segments = mission_segments(&load(data("indoor_circle_slow.toml")).unwrap()).unwrap();
    let e = check(&faster(&segments, 10.0)).unwrap_err();
    assert_eq!(e.vehicle_verdict(), VehicleVerdict::Infeasible);
    let m = e.to_string();
    let UploadCheckError::Infeasible { at, position_enu_m, .. } = &e else { panic!("{e:?}") };
    assert!(m.starts_with(&format!("segment {} at t = {:.2} s (ENU [", at.segment, at.time_s)), "{m}");
    assert!(
        m.contains(&format!("{:.2}, {:.2}, {:.2}", position_enu_m[0], position_enu_m[1], position_enu_m[2]))
    );
    assert!(m.contains("TRJ_RATE_FRAC") || m.contains("TRJ_THRUST_FRAC"), "{m}");

    // Straight up 1 m in 0.2 s: only the thrust is over (the thrust axis stays vertical).
    let e = check(&[step(2, 1.0, 0.2)]).unwrap_err().to_string();
    assert!(e.starts_with("segment 0 at t = "), "{e}");
    assert!(e.contains(" N allowed (TRJ_THRUST_FRAC 0.90 of the rotors' maximum 48.0 N)"), "{e}");

    // Sideways 1 m in 0.5 s: the pitch rate.
    let e = check(&[step(0, 1.0, 0.5)]).unwrap_err().to_string();
    assert!(
        e.contains("pitch rate")
            && e.contains("rad/s allowed (TRJ_RATE_FRAC 2.00 × the vehicle's pitch rate limit 10.0 rad/s)"),
        "{e}"
    );

    // With TRJ_MAX_TILT at 10°, the gentle hop of the fixture tilts too far.
    let hop = load_trajectory(fixture("hop_poly.toml")).unwrap().segments;
    let strict = FeasibilityLimits { max_tilt_rad: 10f32.to_radians(), ..FeasibilityLimits::default() };
    let e = check_for_upload(&hop, &VehicleParams::reference(), &strict).unwrap_err().to_string();
    assert!(e.starts_with("segment 1 at t = ") && e.contains("deg > 10.0 deg allowed (TRJ_MAX_TILT)"), "{e}");
}

// --- summary ---------------------------------------------------------------------------------------

#[test]
fn a_hold_has_no_speed_and_needs_its_weight() {
    let v = VehicleParams::reference();
    let hold = PolySegment::hold(Vec3::new(-2.0, 3.0, 1.5), 1.0, 5.0);
    let s = summarize(&trajectory(&[hold, hold]), &v);
    assert_eq!((s.segment_count, s.duration_s), (2, 10.0));
    assert_eq!(s.peak_speed_mps, 0.0);
    assert_eq!(s.peak_acceleration_mps2, 0.0);
    assert!((s.peak_thrust_n - v.mass_kg * GRAVITY_MPS2).abs() < 1e-5);
    assert!(s.peak_tilt_deg < 1e-3 && s.peak_body_rate_radps == [0.0; 3], "{s:?}");
    assert!(s.samples >= 2 * 50);
}

#[test]
fn the_summary_of_a_mission_agrees_with_its_check() {
    let mission = load(data("indoor_circle_slow.toml")).unwrap();
    let segments = mission_segments(&mission).unwrap();
    let (v, l) = vehicle_defaults();
    let s = summarize(&trajectory(&segments), &v);
    assert_eq!(s.segment_count, mission.waypoints.len());
    assert_eq!(s.start_enu_m, mission.start_m.map(|c| c as f32));
    for axis in 0..3 {
        assert!(
            s.bbox_min_enu_m[axis] <= s.start_enu_m[axis] && s.start_enu_m[axis] <= s.bbox_max_enu_m[axis]
        );
    }
    assert!(s.peak_speed_mps > 1.0 && s.peak_acceleration_mps2 > 1.0, "{s:?}");
    // It passes the check, so the peaks are within the limits the check applies.
    assert!(
        s.peak_thrust_n > v.mass_kg * GRAVITY_MPS2
            && s.peak_thrust_n <= l.thrust_fraction * s.max_collective_thrust_n
    );
    for axis in 0..3 {
        assert!(s.peak_body_rate_radps[axis] <= l.rate_fraction * v.max_body_rate_radps[axis], "{s:?}");
    }
    assert!(s.peak_tilt_deg > 1.0 && s.peak_tilt_deg < 90.0, "{s:?}");
    assert_eq!(s.singular_samples, 0);
    // Ten times as fast, the peaks are past the limit the check refuses.
    let fast = summarize(&trajectory(&faster(&segments, 10.0)), &v);
    assert!(
        (fast.peak_speed_mps / s.peak_speed_mps - 10.0).abs() < 0.1,
        "{} vs {}",
        fast.peak_speed_mps,
        s.peak_speed_mps
    );
    let over_rate = (0..2).any(|a| fast.peak_body_rate_radps[a] > l.rate_fraction * v.max_body_rate_radps[a]);
    assert!(over_rate || fast.peak_thrust_n > l.thrust_fraction * fast.max_collective_thrust_n, "{fast:?}");
}

#[test]
fn every_core_coefficient_slot_is_written() {
    // All eight coefficients of all four axes survive the file.
    let mut s = PolySegment::hold(Vec3::zeros(), 0.0, 1.0);
    for (axis, row) in s.coeffs.iter_mut().enumerate() {
        for (k, c) in row.iter_mut().enumerate() {
            *c = (axis * MAX_COEFFS + k) as f32 * 0.37 - 5.0;
        }
    }
    assert_eq!(parse_poly_toml(&to_poly_toml(&[s], None), "all.toml").unwrap(), vec![s]);
}
