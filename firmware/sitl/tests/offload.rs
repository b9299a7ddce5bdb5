//! `cyb-sitl fly --offload-outer`: the board's scheduling path, where the stack hands each MPC
//! update out as a job to a task of lower priority and flies its command once it is back
//! (`firmware/sitl/src/outer_task.rs`, docs/board.md).

mod common;

use common::fly_circle;
use serde_json::Value;

/// The report without the fields that measure this machine rather than the flight.
fn flight_only(mut r: Value) -> Value {
    let o = r.as_object_mut().unwrap();
    o.remove("wall_time_s");
    o.remove("realtime_factor");
    r
}

/// Given back after the emulated solve time, the job's command reaches the inner loop at the tick
/// the stack's own emulation would release it: the same flight, bit for bit.
#[test]
fn the_job_path_flies_mpctc_exactly_as_the_emulated_solve_delay() {
    let inside = fly_circle(&["--outer", "mpctc"]);
    let offloaded = fly_circle(&["--outer", "mpctc", "--offload-outer"]);
    assert_eq!(inside["completed"], true, "{inside}");
    assert_eq!(inside["outer_fallbacks"], 0, "{inside}");
    assert_eq!(flight_only(offloaded), flight_only(inside));
}

/// A solve that takes longer than the 10 ms outer period is still out at every next step: each
/// such step is an overrun the geometric fallback flies, and `FS_OUTER_FAULTS` of them in a row
/// land the vehicle on geometric. Inside the tick the same delay only makes commands late.
#[test]
fn solves_longer_than_the_period_land_the_vehicle_on_geometric() {
    let slow = ["--outer", "mpctc", "--mpc-solve-us", "15000"];
    let inside = fly_circle(&slow);
    assert_eq!(inside["outer_fallbacks"], 0, "{inside}");
    assert!(inside["failsafes"].as_array().is_none_or(|f| f.is_empty()), "{inside}");

    let offloaded = fly_circle(&[&slow[..], &["--offload-outer"]].concat());
    assert_eq!(offloaded["crashed"], false, "{offloaded}");
    assert_eq!(offloaded["completed"], false, "the failsafe cut the mission short: {offloaded}");
    assert_eq!(offloaded["final_mode"], "disarmed", "{offloaded}");
    let failsafes = offloaded["failsafes"].to_string();
    assert!(failsafes.contains("outer loop failed 25 steps in a row: landing"), "{failsafes}");
    assert_eq!(offloaded["outer_fallbacks"], 25, "{offloaded}");
    let flown_s = offloaded["flight_time_s"].as_f64().unwrap();
    assert!(flown_s < inside["flight_time_s"].as_f64().unwrap() / 2.0, "landed early: {flown_s} s");
}

/// Geometric's update is cheap and never handed out: the flag changes nothing.
#[test]
fn geometric_is_never_handed_out() {
    let inside = fly_circle(&[]);
    let offloaded = fly_circle(&["--offload-outer"]);
    assert_eq!(flight_only(offloaded), flight_only(inside));
}
