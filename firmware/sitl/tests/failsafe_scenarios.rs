//! Fault scenarios against the failsafes (docs/failsafes.md): the slow indoor circle flown by the
//! real stack in `cyb-sitl fly`, each fault from 6 s (the vehicle is up and on the circle) until
//! the end. In every one the vehicle ends landed or disarmed, inside the geofence, near where it
//! flew, and the failsafe that should act is the one that did.

use serde_json::Value;

mod common;

fn fly(extra: &[&str]) -> Value {
    common::fly_circle(extra)
}

fn failsafes(v: &Value) -> Vec<String> {
    v["failsafes"].as_array().unwrap().iter().map(|e| e[1].as_str().unwrap().to_string()).collect()
}

/// Ended disarmed, on the floor or where the stack gave up, within 15 m of home (the circle has a
/// radius of a few metres) and inside the default fence.
fn ends_safely(v: &Value) {
    assert_eq!(v["disarmed"], true, "{v}");
    let d = v["max_distance_from_home_m"].as_f64().unwrap();
    assert!(d < 15.0, "flew {d} m from home");
    let p: Vec<f64> = v["final_position_m"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!(p[0].abs() < 200.0 && p[1].abs() < 200.0 && p[2] < 100.0, "{p:?}");
}

/// Lands by itself: disarmed on the floor, by the landing it chose.
fn lands(v: &Value, first_failsafe: &str) {
    ends_safely(v);
    let p = v["final_position_m"][2].as_f64().unwrap();
    assert!(p.abs() < 0.1, "not on the floor: z = {p}");
    assert_eq!(v["crashed"], false, "{v}");
    let f = failsafes(v);
    assert!(f.first().is_some_and(|t| t.starts_with(first_failsafe)), "{f:?}");
}

#[test]
fn position_dropout_lands_on_the_dead_reckoned_estimate() {
    lands(&fly(&["--fault", "dropout:position@6"]), "failsafe: no position fix for 0.5 s: landing");
}

#[test]
fn a_stuck_position_source_lands() {
    let v = fly(&["--fault", "stuck:position@6"]);
    lands(&v, "failsafe: no position fix");
    assert!(
        failsafes(&v).iter().any(|t| t.starts_with("failsafe: every position fix refused for 1.0 s")),
        "{v}"
    );
}

#[test]
fn a_gnss_jump_is_refused_by_the_gate_and_the_vehicle_lands() {
    let v = fly(&["--fault", "gnss-jump:east:5@6"]);
    lands(&v, "failsafe: no position fix");
    assert!(
        failsafes(&v).iter().any(|t| t.starts_with("failsafe: every position fix refused for 1.0 s")),
        "{v}"
    );
}

#[test]
fn lost_esc_telemetry_hands_over_to_pid_and_lands() {
    let v = fly(&["--fault", "dropout:esc@6"]);
    lands(&v, "failsafe: no rotor feedback for 0.20 s: landing");
}

#[test]
fn a_low_battery_lands() {
    let v = fly(&["--battery-soc", "0.17"]);
    lands(&v, "failsafe: battery low");
}

#[test]
fn a_stuck_imu_disarms_at_once() {
    let v = fly(&["--fault", "stuck:imu@6"]);
    ends_safely(&v);
    assert_eq!(failsafes(&v), ["failsafe: IMU stuck for 0.05 s: disarming"], "{v}");
}

#[test]
fn an_imu_dropout_stops_the_motors() {
    // No IMU, no estimate: nothing to fly on, the motors stop (no failsafe event: the stack has
    // no state to run one on).
    let v = fly(&["--fault", "dropout:imu@6"]);
    ends_safely(&v);
    assert!(v["flight_time_s"].as_f64().unwrap() < 6.5, "{v}");
}

#[test]
fn a_dead_motor_crashes_and_the_impact_disarms() {
    let v = fly(&["--fault", "motor:1:0@6"]);
    ends_safely(&v);
    assert_eq!(v["crashed"], true, "{v}");
    assert!(failsafes(&v).iter().any(|t| t.starts_with("failsafe: impact")), "{v}");
}

#[test]
fn a_biased_barometer_and_a_gust_are_ridden_out() {
    for fault in ["bias:baro:-2@6", "gust:east:8@6+2"] {
        let v = fly(&["--fault", fault]);
        ends_safely(&v);
        assert_eq!(v["completed"], true, "{fault}: {v}");
        assert!(failsafes(&v).is_empty(), "{fault}: {v}");
    }
}
