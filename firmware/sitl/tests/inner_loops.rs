//! The inner loops in SITL: INDI's body-rate step, and INDI against PID under unmodelled plant
//! errors (the INDI issue's bars, on a bounded set of missions so the suite stays fast; the full
//! table is `cyb-robust`).

use cyb_core::control::outer::GeometricGains;
use cyb_core::variants::InnerKind;
use cyb_sim::PlantErrors;
use cyb_sitl::model_errors::model_error_cases;
use cyb_sitl::rate_step::{RateStepOptions, rate_step};
use cyb_sitl::{FlightOptions, FlightReport, fly_file};
use std::path::{Path, PathBuf};

fn mission(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../missions/data/{name}.toml"))
}

/// Flies `name` with `inner`; `gains: None` takes the outer gains matched to the inner loop.
fn fly(
    name: &str,
    inner: InnerKind,
    gains: Option<GeometricGains>,
    plant_errors: PlantErrors,
) -> FlightReport {
    let mut o = FlightOptions { plant_errors, ..FlightOptions::default() };
    o.selection.inner = inner;
    o.stack.geometric_gains = gains;
    fly_file(&mission(name), &o).unwrap().report
}

#[test]
fn indi_roll_rate_step_rises_within_40_ms_and_overshoots_at_most_10_percent() {
    let r = rate_step(&RateStepOptions::default()).unwrap();
    let rise = r.rise_90_s.expect("the step must reach 90 %");
    assert!(rise <= 0.040, "90 % rise {:.1} ms", rise * 1e3);
    assert!(r.overshoot <= 0.10, "overshoot {:.1} %", r.overshoot * 100.0);
    assert!(r.settled_rms_radps < 0.05, "settled error {} rad/s", r.settled_rms_radps);
    assert!(r.cross_axis_max_radps < 0.1, "cross-axis rate {} rad/s", r.cross_axis_max_radps);
    // PID, for reference, is slower: INDI's advantage is real, not the harness's.
    let pid = rate_step(&RateStepOptions { inner: InnerKind::Pid, ..RateStepOptions::default() }).unwrap();
    assert!(pid.rise_90_s.is_none_or(|t| t > rise), "PID {:?} vs INDI {rise}", pid.rise_90_s);
}

/// Asserts `indi` halved `pid`'s RMS tracking error.
fn assert_halves(flag: &str, indi: &FlightReport, pid: &FlightReport) {
    assert!(
        indi.rms_error_m <= 0.5 * pid.rms_error_m,
        "{flag}: INDI {:.2} cm vs PID {:.2} cm",
        indi.rms_error_m * 100.0,
        pid.rms_error_m * 100.0
    );
}

/// On the same outer gains, INDI's own robustness: it halves PID's error under a payload, a CoG
/// offset and a large torque (where PID's integrators lag), and completes wherever PID does. (A
/// weak rotor and a 0.02 N·m torque barely move PID; there the inner loops are within 1.1× of each
/// other, which `cyb-robust` prints.)
#[test]
fn on_the_same_outer_gains_indi_rejects_what_pid_integrates_slowly() {
    for case in model_error_cases() {
        let (flag, errors) = (case.flag, case.errors);
        let pid = fly("indoor_circle_mid", InnerKind::Pid, Some(GeometricGains::default()), errors);
        let indi = fly("indoor_circle_mid", InnerKind::Indi, Some(GeometricGains::default()), errors);
        assert!(pid.completed, "{flag}: PID must survive for the comparison: {pid:?}");
        assert!(indi.completed && !indi.crashed, "{flag}: INDI must complete where PID does");
        assert!(indi.plant_errors.active && pid.plant_errors.active);
        let slow_for_pid = flag.starts_with("--payload-kg")
            || flag.starts_with("--cog-offset-m")
            || flag == "--torque-disturbance-nm 0.2,0,0";
        if slow_for_pid {
            assert_halves(flag, &indi, &pid);
        }
    }
}

/// The stacks as shipped, each on the outer gains matched to its inner loop (INDI on the agile
/// set, PID on the standard one): the bar, INDI ≤ 0.5 × PID, under each of its model
/// errors. The circle is the mid mission where the ratio is tightest.
#[test]
fn indi_as_shipped_halves_pid_s_error_under_every_model_error() {
    for case in model_error_cases() {
        let pid = fly("indoor_circle_mid", InnerKind::Pid, None, case.errors);
        let indi = fly("indoor_circle_mid", InnerKind::Indi, None, case.errors);
        assert!(pid.completed && indi.completed && !indi.crashed, "{}", case.flag);
        assert_eq!((indi.outer_gains.as_str(), pid.outer_gains.as_str()), ("agile", "standard"));
        assert_halves(case.flag, &indi, &pid);
    }
}

/// With eRPM telemetry lost for the whole flight, INDI runs on its motor model and still flies.
#[test]
fn indi_flies_on_the_motor_model_when_the_feedback_is_stale() {
    let mut o = FlightOptions::default();
    o.sim.sensors.erpm.timing = cyb_sim::sensors::SensorTiming::new(1.0, 0.5);
    // The ESC-telemetry failsafe would hand the flight to PID and land (tests/failsafe_scenarios.rs);
    // this test is of INDI's motor model, so the failsafe is off.
    o.stack.failsafe.esc_timeout_s = f32::INFINITY;
    let r = fly_file(&mission("indoor_circle_slow"), &o).unwrap().report;
    assert!(r.completed, "{r:?}");
    assert!(r.rms_error_m < 0.05, "RMS {} m", r.rms_error_m);
    let indi = r.indi.expect("INDI flew");
    assert!(
        indi.motor_model_ticks as f64 > 0.99 * indi.ticks as f64,
        "the motor model must have carried the flight: {indi:?}"
    );
    // With fresh telemetry it is not used in flight.
    let fresh = fly_file(&mission("indoor_circle_slow"), &FlightOptions::default()).unwrap().report;
    let f = fresh.indi.expect("INDI flew");
    assert!(f.motor_model_ticks < 5, "{f:?}");
}
