//! `cyb-sitl fly --fault`: scripted fault scenarios, faster than real time, and their report.

use serde_json::Value;

mod common;

use common::{root, sitl};

fn fly(extra: &[&str]) -> Value {
    common::fly_circle(extra)
}

fn events(v: &Value) -> Vec<String> {
    v["events"].as_array().unwrap().iter().map(|e| e["text"].as_str().unwrap().to_string()).collect()
}

#[test]
fn a_weak_motor_and_a_gust_are_ridden_out_and_reported_in_time_order() {
    let v = fly(&["--fault", "motor:2:0.7@6+2", "--fault", "gust:east:5@8+2"]);
    assert_eq!(v["completed"], true, "{v}");
    assert_eq!(v["final_mode"], "disarmed");
    assert_eq!(v["disarmed"], true);
    let e = events(&v);
    let at = |text: &str| {
        v["events"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| x["text"].as_str().unwrap().starts_with(text))
            .map(|x| x["time_s"].as_f64().unwrap())
    };
    assert_eq!(at("fault started: motor 2 at 70 %"), Some(6.0), "{e:?}");
    assert_eq!(at("fault ended: motor 2"), Some(8.0), "{e:?}");
    assert_eq!(at("fault ended: gust +5 m/s east"), Some(10.0), "{e:?}");
    // The circle takes the vehicle a few metres from its start, and it stays near its path.
    let d = v["max_distance_from_home_m"].as_f64().unwrap();
    assert!(d > 1.0 && d < 10.0, "{d} m");
    assert!(v["battery"]["consumed_mah"].as_f64().unwrap() > 20.0, "{}", v["battery"]);
}

#[test]
fn a_dead_motor_brings_the_vehicle_down() {
    let v = fly(&["--fault", "motor:1:0@6"]);
    assert_eq!(v["completed"], false, "{v}");
    assert_eq!(v["crashed"], true, "{v}");
    assert!(
        events(&v).iter().any(|t| t == "fault started: motor 1 at 0 % efficiency from 6.00 s until cleared")
    );
}

#[test]
fn a_low_battery_start_shows_in_the_report() {
    let full = fly(&[]);
    let low = fly(&["--battery-soc", "0.25"]);
    let (vf, vl) =
        (full["battery"]["voltage_v"].as_f64().unwrap(), low["battery"]["voltage_v"].as_f64().unwrap());
    assert!(vf - vl > 2.0, "full {vf} V, 25 % {vl} V");
    assert!((low["battery"]["soc"].as_f64().unwrap() - 0.25) < 0.0, "{}", low["battery"]);
}

#[test]
fn a_bad_fault_spec_is_one_error_naming_it() {
    let mission = root().join("missions/data/indoor_circle_slow.toml");
    let out = sitl(&["fly", "--mission", mission.to_str().unwrap(), "--fault", "motor:9:0@1"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("motors are 1 to 4"), "{err}");
    let out = sitl(&["fly", "--mission", mission.to_str().unwrap(), "--fault", "dropout:lidar"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("fault 'dropout:lidar'") && err.contains("battery"),
        "{err}"
    );
}
