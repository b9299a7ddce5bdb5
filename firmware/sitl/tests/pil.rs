//! Processor in the loop, end to end: the firmware built for the Cortex-M7 (`cyb-pil-fw`) flies
//! the slow indoor circle in `qemu-system-arm -M mps2-an500`, stepped over its emulated UART by
//! the SITL's own flight loop, and its report is held against the same flight in this process.
//!
//! Needs QEMU (`apt-get install qemu-system-arm`; without it the test says so and passes) and the
//! `thumbv7em-none-eabihf` target (the test builds the release ELF with cargo). About 80 s.

use cyb_sitl::{FlightOptions, fly_file};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Builds the firmware (release, as `cyb-sitl fly --pil` expects it) and returns its ELF.
fn build_firmware() -> PathBuf {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(root())
        .args(["build", "--quiet", "--release", "-p", "cyb-pil-fw", "--target", "thumbv7em-none-eabihf"])
        .status()
        .expect("cargo runs");
    assert!(status.success(), "building cyb-pil-fw for thumbv7em-none-eabihf failed");
    cyb_sitl::pil::default_elf()
}

fn qemu_present() -> bool {
    Command::new(cyb_sitl::pil::qemu::QEMU).arg("--version").output().is_ok_and(|o| o.status.success())
}

#[test]
fn the_firmware_in_qemu_flies_the_slow_circle_as_the_sitl_does() {
    if !qemu_present() {
        eprintln!(
            "skipped: {} is not installed (apt-get install qemu-system-arm)",
            cyb_sitl::pil::qemu::QEMU
        );
        return;
    }
    let elf = build_firmware();
    let mission = root().join("missions/data/indoor_circle_slow.toml");
    let sitl = fly_file(&mission, &FlightOptions::default()).expect("the SITL flies").report;
    let options = FlightOptions { pil: Some(elf), ..FlightOptions::default() };
    let pil = fly_file(&mission, &options).expect("the PIL flight flies").report;
    eprintln!(
        "tracking RMS: SITL {:.5} m, PIL {:.5} m; PIL {:.1} s wall for {:.1} s simulated (RTF {:.2})",
        sitl.tracking_rms_m, pil.tracking_rms_m, pil.wall_time_s, pil.sim_time_s, pil.realtime_factor
    );
    assert!(sitl.completed && !sitl.crashed, "{sitl}");
    assert!(pil.completed && !pil.crashed, "{pil}");
    assert_eq!(pil.final_mode, "disarmed");
    assert!(pil.tracking_samples > 1000, "the trajectory flew: {} samples", pil.tracking_samples);
    let within = |a: f64, b: f64| (a - b).abs() <= 0.2 * b;
    assert!(
        within(pil.tracking_rms_m, sitl.tracking_rms_m),
        "{} vs {}",
        pil.tracking_rms_m,
        sitl.tracking_rms_m
    );
    assert!(
        within(pil.rms_error_true_m, sitl.rms_error_true_m),
        "{} vs {}",
        pil.rms_error_true_m,
        sitl.rms_error_true_m
    );
    // The report's counters come from the firmware's stack: the same inputs give the same counts.
    assert_eq!(pil.estimator.applied, sitl.estimator.applied);
    assert_eq!(pil.indi.as_ref().map(|i| i.ticks), sitl.indi.as_ref().map(|i| i.ticks));
    assert!(pil.indi.as_ref().is_some_and(|i| i.ticks > 10_000));
}

#[test]
fn a_firmware_that_stops_answering_fails_naming_the_step_and_its_time() {
    use cyb_core::trajectory::{PiecewisePolynomial, PolySegment};
    use cyb_pil_protocol::Step;
    use cyb_sitl::flight_core::FlightCore;
    if !qemu_present() {
        eprintln!(
            "skipped: {} is not installed (apt-get install qemu-system-arm)",
            cyb_sitl::pil::qemu::QEMU
        );
        return;
    }
    let elf = build_firmware();
    let table = cyb_params::ParamTable::new(&cyb_core::vehicle::VehicleParams::reference());
    let hold = PolySegment::hold(cyb_core::frames::Vec3::zeros(), 0.0, 1.0);
    let trajectory = PiecewisePolynomial::from_segments(&[hold]).unwrap();
    let mut core =
        cyb_sitl::pil::PilCore::start(&elf, &table, true, &trajectory).expect("the firmware starts");
    let step =
        |time_us| Step { time_us, samples: Default::default(), arm_and_start: false, covariance: false };
    let reply = core.step(&step(0)).expect("a running firmware answers");
    assert!(!reply.armed);
    // Freeze the emulator (it is killed when `core` drops, stopped or not).
    let frozen = Command::new("kill").args(["-STOP", &core.qemu_pid().to_string()]).status().unwrap();
    assert!(frozen.success());
    core.set_timeout(std::time::Duration::from_millis(500)).unwrap();
    let e = core.step(&step(1000)).expect_err("a frozen firmware does not answer");
    assert_eq!(e, "--pil: step 1 (sim time 0.001 s): no answer within 0.5 s");
}

#[test]
fn a_missing_firmware_says_how_to_build_it() {
    let dir = std::env::temp_dir().join(format!("cyb-pil-test-{}", std::process::id()));
    let elf = dir.join("no-such-firmware.elf");
    let mission = root().join("missions/data/indoor_circle_slow.toml");
    let options = FlightOptions { pil: Some(elf.clone()), ..FlightOptions::default() };
    let e = fly_file(&mission, &options).expect_err("no firmware, no flight").to_string();
    assert!(e.contains(&elf.display().to_string()), "{e}");
    assert!(e.contains("cargo build --release -p cyb-pil-fw --target thumbv7em-none-eabihf"), "{e}");
}

#[test]
fn what_the_firmware_cannot_fly_is_refused_before_qemu_starts() {
    let mission = root().join("missions/data/indoor_circle_slow.toml");
    // The ELF need not exist: the refusal comes first.
    let pil = Some(PathBuf::from("unused.elf"));
    let mut options = FlightOptions { pil: pil.clone(), record_mpc_every: 5, ..FlightOptions::default() };
    let e = fly_file(&mission, &options).expect_err("refused").to_string();
    assert!(e.contains("recording MPC problems"), "{e}");
    options.record_mpc_every = 0;
    options.stack.mpc.horizon = 7;
    let e = fly_file(&mission, &options).expect_err("refused").to_string();
    assert!(e.contains("not the table's (set it with --param)"), "{e}");
}

#[test]
fn without_qemu_the_error_says_how_to_install_it() {
    // Any existing file passes the ELF check; with no QEMU on the PATH the start fails.
    let empty = std::env::temp_dir().join(format!("cyb-pil-empty-path-{}", std::process::id()));
    std::fs::create_dir_all(&empty).unwrap();
    let mission = root().join("missions/data/indoor_circle_slow.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_cyb-sitl"))
        .args([
            "fly",
            "--mission",
            mission.to_str().unwrap(),
            "--pil",
            "--pil-elf",
            mission.to_str().unwrap(),
        ])
        .env("PATH", &empty)
        .output()
        .expect("cyb-sitl runs");
    let _ = std::fs::remove_dir_all(&empty);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("qemu-system-arm is not installed"), "{stderr}");
    assert!(stderr.contains("apt-get install qemu-system-arm"), "{stderr}");
}
