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

/// True (and says so) when QEMU is missing, so the test that needs it passes without running.
fn skip_without_qemu() -> bool {
    let missing = !qemu_present();
    if missing {
        eprintln!(
            "skipped: {} is not installed (apt-get install qemu-system-arm)",
            cyb_sitl::pil::qemu::QEMU
        );
    }
    missing
}

/// `cyb-sitl fly --json ARGS` of the slow circle, and its report.
fn fly_circle(extra: &[&str]) -> serde_json::Value {
    let mission = root().join("missions/data/indoor_circle_slow.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_cyb-sitl"))
        .args(["fly", "--mission", mission.to_str().unwrap(), "--json"])
        .args(extra)
        .output()
        .expect("cyb-sitl runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("one JSON report")
}

#[test]
fn the_firmware_in_qemu_flies_the_slow_circle_as_the_sitl_does() {
    if skip_without_qemu() {
        return;
    }
    let elf = build_firmware();
    let sitl = fly_circle(&[]);
    let pil = fly_circle(&["--pil", "--pil-elf", elf.to_str().unwrap()]);
    let f = |r: &serde_json::Value, k: &str| r[k].as_f64().unwrap_or_else(|| panic!("{k} in {r}"));
    eprintln!(
        "tracking RMS: SITL {:.5} m, PIL {:.5} m; PIL {:.1} s wall for {:.1} s simulated (RTF {:.2})",
        f(&sitl, "tracking_rms_m"),
        f(&pil, "tracking_rms_m"),
        f(&pil, "wall_time_s"),
        f(&pil, "sim_time_s"),
        f(&pil, "realtime_factor")
    );
    for r in [&sitl, &pil] {
        assert_eq!(r["completed"], true, "{r}");
        assert_eq!(r["crashed"], false, "{r}");
        assert_eq!(r["final_mode"], "disarmed", "{r}");
    }
    assert!(f(&pil, "tracking_samples") > 1000.0, "the trajectory flew: {pil}");
    for k in ["tracking_rms_m", "tracking_max_m", "rms_error_true_m"] {
        let (a, b) = (f(&pil, k), f(&sitl, k));
        assert!((a - b).abs() <= 0.2 * b, "{k}: PIL {a} against SITL {b}");
    }
    // The report's counters come from the firmware's stack: the same inputs give the same counts.
    assert_eq!(pil["estimator"]["applied"], sitl["estimator"]["applied"]);
    assert_eq!(pil["indi"]["ticks"], sitl["indi"]["ticks"]);
    assert!(f(&pil["indi"], "ticks") > 10_000.0, "{pil}");
}

#[test]
fn a_firmware_that_stops_answering_fails_naming_the_step_and_its_time() {
    use cyb_core::trajectory::{PiecewisePolynomial, PolySegment};
    use cyb_pil_protocol::Step;
    use cyb_sitl::flight_core::FlightCore;
    if skip_without_qemu() {
        return;
    }
    let elf = build_firmware();
    let table = cyb_params::ParamTable::new(&cyb_core::vehicle::VehicleParams::reference());
    let hold = PolySegment::hold(cyb_core::frames::Vec3::zeros(), 0.0, 1.0);
    let trajectory = PiecewisePolynomial::from_segments(&[hold]).unwrap();
    let mut core = cyb_sitl::pil::PilCore::start(&elf, &table, true, &trajectory, Vec::new())
        .expect("the firmware starts");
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
