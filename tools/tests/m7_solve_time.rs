//! The solve time the MPCs assume by default (and the SITL emulates) is the Cortex-M7 figure: the
//! committed instruction-count baseline at 480 MHz, one instruction per cycle.

use cyb_core::control::outer::{M7_SOLVE_US, MpcTuning};

#[test]
fn the_default_solve_time_is_the_committed_cortex_m7_count_at_480_mhz() {
    let path = cyb_tools::workspace_root().join("tools/m7-baseline.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let v: serde_json::Value = serde_json::from_str(&text).expect("the baseline is JSON");
    let rows = v["rows"].as_array().expect("rows");
    let solve = rows
        .iter()
        .find(|r| r["row"] == "MPCTC solve (N=20)")
        .and_then(|r| r["median"].as_f64())
        .expect("the baseline has the N = 20 solve");
    let us = solve / 480.0;
    let ratio = M7_SOLVE_US as f64 / us;
    assert!(
        (0.9..=1.1).contains(&ratio),
        "M7_SOLVE_US {M7_SOLVE_US} µs against {us:.0} µs from the baseline"
    );
    assert_eq!(MpcTuning::default().solve_delay_us, M7_SOLVE_US);
}
