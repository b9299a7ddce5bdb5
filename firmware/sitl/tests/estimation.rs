//! The ESKF in closed loop against the simulator's truth: accuracy, consistency, robustness.
//!
//! Each test flies real SITL flights (geometric + INDI on the ESKF, the default) and checks the bars of the
//! estimation issue, with a bounded number of seeds so the suite stays fast.

use cyb_sitl::metrics::average_nees_band_95;
use cyb_sitl::{FlightOptions, FlightReport, PositionSource, fly_file};
use std::path::{Path, PathBuf};

fn mission(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../missions/data/{name}.toml"))
}

fn fly(name: &str, options: &FlightOptions) -> FlightReport {
    fly_file(&mission(name), options).unwrap().report
}

#[test]
fn mocap_mid_missions_meet_the_accuracy_bar_and_track_as_well_as_truth() {
    for m in ["indoor_circle_mid", "indoor_slalom_mid"] {
        let eskf = fly(m, &FlightOptions::default());
        let truth = fly(
            m,
            &FlightOptions {
                selection: cyb_core::scheduler::Selection {
                    estimator: cyb_core::variants::EstimatorKind::Truth,
                    ..FlightOptions::default().selection
                },
                ..FlightOptions::default()
            },
        );
        let e = &eskf.estimator;
        assert!(eskf.completed && !eskf.crashed, "{m}: {eskf:?}");
        assert_eq!(e.name, "eskf");
        assert!(e.flight.rms_pos_m <= 0.005, "{m}: position RMS {} m", e.flight.rms_pos_m);
        assert!(e.flight.rms_att_deg <= 0.3, "{m}: attitude RMS {}°", e.flight.rms_att_deg);
        assert!(e.flight.rms_vel_mps <= 0.03, "{m}: velocity RMS {} m/s", e.flight.rms_vel_mps);
        assert!(
            eskf.rms_error_m <= 1.2 * truth.rms_error_m,
            "{m}: tracking {} m on the ESKF against {} m on truth",
            eskf.rms_error_m,
            truth.rms_error_m
        );
    }
}

#[test]
fn gnss_position_and_velocity_and_latency_compensation_pays() {
    let mut o = FlightOptions { position_source: Some(PositionSource::Gnss), ..FlightOptions::default() };
    // The comparison is of the estimator, so both flights need a controller that survives the
    // uncompensated estimate: geometric + PID with its gentler gains does; over INDI's agile gains
    // the uncompensated flight diverges and does not finish (SITL, seed 1).
    o.selection.inner = cyb_core::variants::InnerKind::Pid;
    // The uncompensated estimate is refused by its own gate for long stretches: the position
    // failsafes would land that flight, and the comparison is of the estimator, so they are off.
    o.stack.failsafe.position_timeout_s = f32::INFINITY;
    o.stack.failsafe.reject_timeout_s = f32::INFINITY;
    let with = fly("indoor_figure8_mid", &o);
    o.eskf.latency_compensation = false;
    let without = fly("indoor_figure8_mid", &o);
    let e = &with.estimator;
    assert!(with.completed, "{with:?}");
    // Fusing stale fixes on arrival, the estimate ends metres away, so the landing is not confirmed
    // (it flies until the time limit); what matters is that it flew the whole plan without crashing.
    assert!(
        !without.crashed && without.flight_time_s >= with.flight_time_s,
        "the comparison flight must have flown: {without:?}"
    );
    assert_eq!(e.position_source, "gnss");
    assert!(e.flight.rms_pos_m <= 0.025, "position RMS {} m", e.flight.rms_pos_m);
    assert!(e.flight.rms_vel_mps <= 0.05, "velocity RMS {} m/s", e.flight.rms_vel_mps);
    assert!(
        e.flight.rms_pos_m <= 0.5 * without.estimator.flight.rms_pos_m,
        "compensated {} m vs on arrival {} m",
        e.flight.rms_pos_m,
        without.estimator.flight.rms_pos_m
    );
}

#[test]
fn nees_over_seeds_lies_in_the_chi_square_band() {
    let seeds = 4u64;
    let (lo, hi) = average_nees_band_95(15, seeds as usize);
    for m in ["indoor_figure8_mid", "indoor_splits_mid"] {
        let mut sum = 0.0;
        for seed in 1..=seeds {
            let r = fly(m, &FlightOptions { seed, ..FlightOptions::default() });
            sum += r.estimator.flight.nees_mean.expect("the ESKF has a covariance");
        }
        let avg = sum / seeds as f64;
        assert!((lo..=hi).contains(&avg), "{m}: average NEES {avg:.2} outside [{lo:.2}, {hi:.2}]");
    }
}

#[test]
fn a_two_second_dropout_grows_the_covariance_and_reacquires_without_a_jump() {
    let base = fly("indoor_circle_mid", &FlightOptions::default());
    let mut o = FlightOptions::default();
    // Mid-mission: the mission starts about 4.6 s after boot.
    o.odometry_faults.dropout = Some((8.0, 2.0));
    // The estimator is under test here, not the position failsafe, which would land the vehicle
    // 0.5 s into the dropout (`failsafe_scenarios.rs` tests that).
    o.stack.failsafe.position_timeout_s = 3.0;
    let r = fly("indoor_circle_mid", &o);
    let e = &r.estimator;
    assert!(r.completed && !r.crashed, "{r:?}");
    assert!(e.fixes_dropped_by_injection >= 390, "dropped {}", e.fixes_dropped_by_injection);
    assert!(
        e.max_position_std_m > 3.0 * base.estimator.max_position_std_m,
        "σ grew only to {} m (base {} m)",
        e.max_position_std_m,
        base.estimator.max_position_std_m
    );
    // The bar is 10 cm; the filter does far better, so hold it to 5 cm.
    assert!(e.max_error_step_m <= 0.05, "estimate jumped {} m on re-acquisition", e.max_error_step_m);
    assert!(e.mission.rms_pos_m <= 0.01, "mission position RMS {} m with the dropout", e.mission.rms_pos_m);
}

#[test]
fn one_metre_outliers_are_rejected_counted_and_harmless() {
    let base = fly("indoor_circle_mid", &FlightOptions::default());
    let mut o = FlightOptions::default();
    o.odometry_faults.outlier_period_s = Some(2.0);
    o.odometry_faults.outlier_offset_m = 1.0;
    let r = fly("indoor_circle_mid", &o);
    let e = &r.estimator;
    assert!(e.outliers_injected >= 7, "{}", e.outliers_injected);
    assert!(
        e.rejected >= base.estimator.rejected + e.outliers_injected,
        "rejected {} (base {}), outliers {}",
        e.rejected,
        base.estimator.rejected,
        e.outliers_injected
    );
    assert!(e.max_error_step_m <= 0.01, "an outlier moved the estimate by {} m", e.max_error_step_m);
    assert!(
        (e.flight.rms_pos_m - base.estimator.flight.rms_pos_m).abs() <= 0.001,
        "{} vs {}",
        e.flight.rms_pos_m,
        base.estimator.flight.rms_pos_m
    );
}
