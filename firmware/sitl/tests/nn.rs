//! The learned outer controller in the SITL: the baked policy flies the slow circle through the
//! `cyb-sitl` binary, a damaged policy file is refused before takeoff, and the demonstrations the
//! trainer learns from are what the expert commanded.

mod common;

use common::{fly_circle, root, sitl};
use cyb_core::control::outer::MpcTuning;
use cyb_core::scheduler::Selection;
use cyb_core::variants::{EstimatorKind, InnerKind, OuterKind};
use cyb_sitl::{FlightError, FlightOptions, fly_file};

#[test]
fn the_baked_policy_flies_the_slow_circle() {
    let r = fly_circle(&["--outer", "nn"]);
    assert_eq!(r["outer"], "nn");
    assert_eq!(r["completed"], true, "{r}");
    assert_eq!(r["crashed"], false, "{r}");
    // The geometric fallback may serve a step, not the flight.
    assert!(r["outer_fallbacks"].as_u64().unwrap() < 10, "{r}");
    let rms = r["rms_error_m"].as_f64().unwrap();
    assert!(rms > 0.0 && rms < 0.05, "contour error {rms} m");
}

#[test]
fn a_damaged_policy_file_is_refused_naming_the_file() {
    let dir = std::env::temp_dir().join(format!("cyb-sitl-nn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut bytes = std::fs::read(root().join("firmware/core/policies/nn_outer.cybnn")).unwrap();
    let good = dir.join("good.cybnn");
    std::fs::write(&good, &bytes).unwrap();
    let mid = bytes.len() / 2;
    bytes[mid] ^= 0x04;
    let bad = dir.join("bad.cybnn");
    std::fs::write(&bad, &bytes).unwrap();
    let mission = root().join("missions/data/indoor_circle_slow.toml");
    let m = mission.to_str().unwrap();
    let out = sitl(&["fly", "--mission", m, "--outer", "nn", "--nn-policy", bad.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("bad.cybnn") && err.contains("CRC mismatch"), "{err}");
    assert!(out.stdout.is_empty(), "nothing flew");
    // The same bytes undamaged fly.
    let r = fly_circle(&["--outer", "nn", "--nn-policy", good.to_str().unwrap()]);
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(r["completed"], true, "{r}");
}

fn circle() -> std::path::PathBuf {
    root().join("missions/data/indoor_circle_slow.toml")
}

fn mpctc_options() -> FlightOptions {
    let d = FlightOptions::default();
    FlightOptions {
        selection: Selection {
            outer: OuterKind::Mpctc,
            inner: InnerKind::Indi,
            estimator: EstimatorKind::Eskf,
        },
        record_demonstrations: true,
        ..d
    }
}

#[test]
fn self_labelled_demonstrations_are_the_commands_flown() {
    // The flying MPCTC labels its own steps: its command must be the one in force, so the solve
    // delay must be off.
    let mut o = mpctc_options();
    assert!(matches!(fly_file(&circle(), &o), Err(FlightError::DemonstrationsWithDelay)));
    o.stack.emulate_solve_delay = false;
    let out = fly_file(&circle(), &o).unwrap();
    let d = &out.demonstrations;
    // The MPC runs at 100 Hz over a trajectory of about 19 s.
    assert!(d.len() > 1500 && d.len() < 2000, "{} demonstrations", d.len());
    assert!(d.windows(2).all(|w| w[1].time_s > w[0].time_s));
    assert!(d.iter().all(|x| x.features.iter().chain(&x.label).chain(&x.prior).all(|v| v.is_finite())));
    // Mean thrust acceleration above g (the circle's centripetal acceleration adds to it) and
    // below 2 g; the vehicle tracks closely, so p_r − p stays small.
    let thrust: f32 = d.iter().map(|x| x.label[0]).sum::<f32>() / d.len() as f32;
    assert!(thrust > 9.81 && thrust < 19.6, "mean T/m {thrust}");
    assert!(d.iter().all(|x| x.features[..3].iter().all(|e| e.abs() < 0.3)));
}

#[test]
fn a_riding_expert_labels_the_states_the_learner_reached() {
    // The nn policy flies; an MPCTC rides along. Its labels differ from what flew (the policy's
    // commands), but agree with the flying MPCTC's own on average: both are MPCTC on the same path.
    let mut o = mpctc_options();
    o.selection.outer = OuterKind::Nn;
    o.demonstration_expert = Some(MpcTuning::default());
    let out = fly_file(&circle(), &o).unwrap();
    assert!(out.report.completed && !out.report.crashed);
    let d = &out.demonstrations;
    // The policy runs at 250 Hz and every step is labelled.
    assert!(d.len() > 4000, "{} demonstrations", d.len());
    let differ = d.iter().filter(|x| (x.label[1] - x.prior[1]).abs() > 1e-3).count();
    assert!(differ > d.len() / 2, "the expert's rates are not the geometric prior's");
}
