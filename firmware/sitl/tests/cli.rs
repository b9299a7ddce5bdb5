//! End to end: the real `cyb-sitl` binary, its JSON, and its errors on bad input.

use serde_json::Value;
use std::path::PathBuf;
use std::process::Output;

mod common;

use common::{root, sitl};

/// A mission file in a scratch folder, deleted when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn path(&self) -> &str {
        self.0.to_str().unwrap()
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

fn scratch(name: &str, text: &str) -> Scratch {
    let dir = std::env::temp_dir().join(format!("cyb-sitl-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    Scratch(p)
}

/// Asserts a bad-input run: non-zero exit, nothing on stdout, one line on stderr containing every
/// `needle`, and no panic.
fn assert_clean_error(out: &Output, needles: &[&str]) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "should fail; stderr: {stderr}");
    assert!(out.stdout.is_empty(), "stdout should be empty: {}", String::from_utf8_lossy(&out.stdout));
    assert!(!stderr.contains("panicked"), "panicked: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line expected: {stderr}");
    for n in needles {
        assert!(stderr.contains(n), "stderr lacks {n:?}: {stderr}");
    }
}

#[test]
fn slow_circle_flies_and_reports_one_json_object() {
    let mission = root().join("missions/data/indoor_circle_slow.toml");
    let out = sitl(&["fly", "--mission", mission.to_str().unwrap(), "--seed", "7", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.trim_end().lines().count(), 1, "exactly one JSON line: {text}");
    let v: Value = serde_json::from_str(&text).unwrap();
    for key in [
        "mission",
        "outer",
        "inner",
        "estimator",
        "seed",
        "completed",
        "crashed",
        "duration_s",
        "max_speed_mps",
        "rms_error_m",
        "p95_error_m",
        "max_error_m",
        "rms_error_true_m",
        "realtime_factor",
        "plant_errors",
    ] {
        assert!(v.get(key).is_some(), "missing key {key}: {v}");
    }
    assert_eq!(v["mission"], "indoor_circle_slow");
    assert_eq!(v["outer"], "geometric");
    assert_eq!(v["inner"], "indi");
    assert_eq!(v["estimator"]["name"], "eskf");
    assert_eq!(v["estimator"]["position_source"], "mocap");
    for key in [
        "rms_pos_m",
        "rms_vel_mps",
        "rms_att_deg",
        "rms_tilt_deg",
        "rms_heading_deg",
        "nees_mean",
        "rejected",
    ] {
        assert!(v["estimator"].get(key).is_some(), "estimator lacks {key}: {}", v["estimator"]);
    }
    assert_eq!(v["plant_errors"]["active"], false, "no plant error unless asked: {}", v["plant_errors"]);
    assert_eq!(v["seed"], 7);
    assert_eq!(v["completed"], true);
    assert_eq!(v["crashed"], false);
    // The upstream schedule's last timestamp.
    assert!((v["duration_s"].as_f64().unwrap() - 11.401).abs() < 0.01, "{}", v["duration_s"]);
    let vmax = v["max_speed_mps"].as_f64().unwrap();
    assert!((5.0..6.5).contains(&vmax), "max speed {vmax}");
    let (rms, p95, max) = (
        v["rms_error_m"].as_f64().unwrap(),
        v["p95_error_m"].as_f64().unwrap(),
        v["max_error_m"].as_f64().unwrap(),
    );
    assert!(rms > 0.0 && rms <= p95 && p95 <= max, "{rms} {p95} {max}");
    assert!(rms < 0.10, "slow-mission RMS {rms} m");
    assert!(v["realtime_factor"].as_f64().unwrap() > 1.0);
}

#[test]
fn upstream_yaml_flies_unchanged_with_a_readable_summary() {
    let mission = root().join("missions/reference/indoor_slalom_slow.yaml");
    let out = sitl(&["fly", "--mission", mission.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("indoor_slalom_slow") && text.contains("(completed)"), "{text}");
    assert!(text.contains("rms") && text.contains("real time"), "{text}");
}

#[test]
fn missing_file_names_the_file() {
    let out = sitl(&["fly", "--mission", "no/such/mission.toml"]);
    assert_clean_error(&out, &["no/such/mission.toml"]);
}

#[test]
fn malformed_mission_names_the_file_and_field() {
    let p = scratch(
        "malformed.yaml",
        "env: indoor\nvariant: line\nspeed: slow\nstart: [0, 0, 1]\nwaypoints: [[1, 0, 1], [2, 0]]\ntimestamps: [1, 2]\n",
    );
    let out = sitl(&["fly", "--mission", p.path()]);
    assert_clean_error(&out, &["malformed.yaml", "waypoints"]);
}

#[test]
fn malformed_toml_is_one_line_with_its_position() {
    let p = scratch("broken.toml", "format_version = 1\nname = \"x\"\nenv = indoor\n");
    let out = sitl(&["fly", "--mission", p.path()]);
    assert_clean_error(&out, &["broken.toml", "line 3"]);
}

#[test]
fn non_increasing_timestamps_are_refused_with_the_field() {
    let p = scratch(
        "backwards.yaml",
        "env: indoor\nvariant: line\nspeed: slow\nstart: [0, 0, 1]\nwaypoints: [[1, 0, 1], [2, 0, 1], [3, 0, 1]]\ntimestamps: [1.0, 2.0, 1.5]\n",
    );
    let out = sitl(&["fly", "--mission", p.path()]);
    assert_clean_error(&out, &["backwards.yaml", "timestamps"]);
}

#[test]
fn unknown_and_missing_controllers_say_what_exists() {
    let mission = root().join("missions/data/indoor_circle_slow.toml");
    let m = mission.to_str().unwrap();
    assert_clean_error(&sitl(&["fly", "--mission", m, "--outer", "lqr"]), &["--outer", "lqr", "geometric"]);
    // A policy file for `nn` that is not one, or given without `--outer nn`, names the file.
    let not_a_policy = root().join("README.md");
    let p = not_a_policy.to_str().unwrap();
    assert_clean_error(
        &sitl(&["fly", "--mission", m, "--outer", "nn", "--nn-policy", p]),
        &["--nn-policy", "README.md", "CRC mismatch"],
    );
    assert_clean_error(
        &sitl(&["fly", "--mission", m, "--nn-policy", p]),
        &["--nn-policy", "needs --outer nn"],
    );
    assert_clean_error(&sitl(&["fly", "--mission", m, "--inner", "foo"]), &["--inner", "pid"]);
    assert_clean_error(&sitl(&["fly", "--mission", m, "--estimator", "ekf"]), &["--estimator", "truth"]);
}

#[test]
fn an_unmodelled_30_percent_payload_is_reported_and_the_slow_circle_still_completes() {
    let mission = root().join("missions/data/indoor_circle_slow.toml");
    let out = sitl(&["fly", "--mission", mission.to_str().unwrap(), "--payload-kg", "0.18", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let p = &v["plant_errors"];
    assert_eq!(p["active"], true, "{p}");
    assert_eq!(p["payload_kg"], 0.18, "{p}");
    assert!((p["payload_fraction"].as_f64().unwrap() - 0.3).abs() < 1e-6, "{p}");
    assert_eq!(p["rotor_thrust_scale"], serde_json::json!([1.0, 1.0, 1.0, 1.0]), "{p}");
    assert_eq!(p["cog_offset_m"], serde_json::json!([0.0, 0.0, 0.0]), "{p}");
    let applied = p["applied"].as_array().unwrap();
    assert_eq!(applied.len(), 1, "{p}");
    assert!(applied[0].as_str().unwrap().contains("payload 0.180 kg"), "{p}");
    // The controllers know the nominal 0.60 kg only, yet the mission is flown and landed.
    assert_eq!(v["completed"], true, "rms {} m, crash {}", v["rms_error_m"], v["crash_reason"]);
    assert_eq!(v["crashed"], false);
}

#[test]
fn plant_errors_show_in_the_summary() {
    let mission = root().join("missions/data/indoor_circle_slow.toml");
    let m = mission.to_str().unwrap();
    let out = sitl(&[
        "fly",
        "--mission",
        m,
        "--rotor-scale",
        "2=0.85",
        "--cog-offset-m",
        "0.01,-0.005,0",
        "--torque-disturbance-nm",
        "0,0,-0.02",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let plant = text.lines().find(|l| l.starts_with("plant")).unwrap_or_default();
    for needle in
        ["UNMODELLED", "motor 2 thrust ×0.85", "CoG offset (0.0100, -0.0050, 0.0000) m", "torque disturbance"]
    {
        assert!(plant.contains(needle), "plant line lacks {needle:?}: {text}");
    }
    let nominal = sitl(&["fly", "--mission", m]);
    assert!(String::from_utf8(nominal.stdout).unwrap().contains("plant     nominal"));
}

#[test]
fn bad_plant_error_flags_are_refused_naming_the_flag_value_and_range() {
    let mission = root().join("missions/data/indoor_circle_slow.toml");
    let m = mission.to_str().unwrap();
    let cases: [(&[&str], &[&str]); 7] = [
        (&["--rotor-scale", "9=0.5"], &["--rotor-scale", "9=0.5", "1 to 4"]),
        (&["--rotor-scale", "2=-1"], &["--rotor-scale", "2=-1", "(0, 1.5]"]),
        (&["--rotor-scale", "2=0.9", "--rotor-scale", "2=0.8"], &["--rotor-scale", "twice"]),
        (&["--payload-kg", "-1"], &["--payload-kg", "-1", "≥ 0"]),
        (&["--payload-kg", "5"], &["--payload-kg", "5", "thrust-to-weight", "1.2"]),
        (&["--cog-offset-m", "0.2,0,0"], &["--cog-offset-m", "0.2,0,0", "0.05 m"]),
        (&["--torque-disturbance-nm", "0,-0.8,0"], &["--torque-disturbance-nm", "-0.8", "0.5 N·m"]),
    ];
    for (flags, needles) in cases {
        let mut args = vec!["fly", "--mission", m];
        args.extend_from_slice(flags);
        let out = sitl(&args);
        assert_eq!(out.status.code(), Some(2), "{flags:?}");
        assert_clean_error(&out, needles);
    }
}

#[test]
fn bad_param_flags_are_refused_before_anything_flies() {
    let mission = root().join("missions/data/indoor_circle_slow.toml");
    let m = mission.to_str().unwrap();
    let cases: [(&[&str], &[&str]); 5] = [
        (&["--param", "NO_SUCH=1"], &["--param", "NO_SUCH", "no parameter is named"]),
        (&["--param", "MPC_HORIZON=99"], &["--param", "MPC_HORIZON", "99", "allowed 1 … 20 stages"]),
        (&["--param", "MPC_W_LAG=lots"], &["--param", "MPC_W_LAG", "lots", "0 … 10000 1/m²"]),
        (&["--param", "MPC_ITER"], &["--param", "MPC_ITER", "expected NAME=VALUE"]),
        (&["--mpc-solve-us", "60000"], &["--mpc-solve-us", "MPC_SOLVE_US", "60000", "allowed 0 … 50000"]),
    ];
    for (flags, needles) in cases {
        let mut args = vec!["fly", "--mission", m];
        args.extend_from_slice(flags);
        let out = sitl(&args);
        assert_eq!(out.status.code(), Some(2), "{flags:?}");
        assert_clean_error(&out, needles);
    }
}

#[test]
fn a_param_flag_reaches_the_flight() {
    let mission = root().join("missions/data/indoor_circle_slow.toml");
    let m = mission.to_str().unwrap();
    // The custom geometric gain set, softer than the matched agile one: the flight still completes,
    // and the report names the set flown.
    let out =
        sitl(&["fly", "--mission", m, "--param", "GEO_GAIN_SET=custom", "--param", "GEO_KP_XY=12", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["completed"], true, "{v}");
    assert_eq!(v["outer_gains"], "custom", "{v}");
}
