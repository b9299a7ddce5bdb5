//! `cyb-sitl fly --log`: the real binary writes a log in the ground station's format, which the
//! flight-log crate's reader and summary take as they take a `cyb record`; the summary and the
//! truth channel agree with the fly report; the same seed gives the same bytes; bad paths are
//! refused before anything flies.

use cyb_flightlog::{FlightSummary, read_file, topics};
use cyb_protocol::MavMessage;
use cyb_protocol::framing::Receiver;
use serde_json::Value;
use std::path::{Path, PathBuf};

const MISSION: &str = "missions/data/indoor_circle_mid.toml";

mod common;

use common::{root, sitl};

/// A scratch folder of this test process, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("cyb-sitl-log-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }
    fn file(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Flies the mission with `extra` flags and returns the JSON report.
fn fly(seed: &str, extra: &[&str]) -> Value {
    let mission = root().join(MISSION);
    let mut args = vec!["fly", "--mission", mission.to_str().unwrap(), "--seed", seed, "--json"];
    args.extend_from_slice(extra);
    let out = sitl(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

fn f(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("{key} missing in {v}"))
}

/// One `/truth/state` sample: log time [ns], position, velocity and acceleration, world ENU.
type TruthSample = (u64, [f64; 3], [f64; 3], [f64; 3]);

/// The `/truth/state` samples.
fn truth_samples(bytes: &[u8]) -> Vec<TruthSample> {
    let arr = |v: &Value| -> [f64; 3] { [0, 1, 2].map(|i| v[i].as_f64().unwrap()) };
    mcap::MessageStream::new(bytes)
        .unwrap()
        .map(|m| m.unwrap())
        .filter(|m| m.channel.topic == topics::TRUTH_STATE)
        .map(|m| {
            let v: Value = serde_json::from_slice(&m.data).unwrap();
            assert_eq!(v["time_us"].as_u64().unwrap() * 1000, m.log_time, "time_us is the log time");
            (
                m.log_time,
                arr(&v["position_enu_m"]),
                arr(&v["velocity_enu_mps"]),
                arr(&v["acceleration_enu_mps2"]),
            )
        })
        .collect()
}

/// The true position at `t_ns`, from the nearest truth sample at or before it, carried forward
/// by its velocity and acceleration (over at most 10 ms the jerk term is below 0.02 mm).
fn truth_at(truth: &[TruthSample], t_ns: u64) -> Option<[f64; 3]> {
    let i = truth.partition_point(|s| s.0 <= t_ns).checked_sub(1)?;
    let (t0, p, v, a) = truth[i];
    let dt = (t_ns - t0) as f64 * 1e-9;
    Some([0, 1, 2].map(|k| p[k] + v[k] * dt + 0.5 * a[k] * dt * dt))
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

#[test]
fn a_logged_flight_reads_as_a_recording_and_agrees_with_its_report() {
    let dir = Scratch::new("agree");
    let path = dir.file("flight.mcap");
    let report = fly("5", &["--log", path.to_str().unwrap()]);
    assert_eq!(report["completed"], true, "{report}");
    let log = read_file(&path).unwrap();
    assert!(log.has_summary && log.truncated.is_none());
    assert_eq!(report["log"]["frames"].as_u64(), Some(log.frames.len() as u64));
    for (topic, schema) in [
        ("/vehicle/pose", "foxglove.PoseInFrame"),
        ("/tf", "foxglove.FrameTransform"),
        ("/reference/pose", "foxglove.PoseInFrame"),
        ("/plan", "foxglove.PosesInFrame"),
        ("/controller", "CYB_CONTROLLER_STATUS"),
        ("/trajectory/progress", "CYB_TRAJECTORY_PROGRESS"),
        (topics::TRUTH_POSE, "foxglove.PoseInFrame"),
        (topics::TRUTH_TF, "foxglove.FrameTransform"),
        (topics::TRUTH_STATE, "cyb.TruthState"),
    ] {
        let c = log.channels.get(topic).unwrap_or_else(|| panic!("no {topic}: {:?}", log.channels.keys()));
        assert_eq!(c.schema, schema, "{topic}");
        assert!(c.messages > 0, "{topic} is empty");
    }
    let sim_s = f(&report, "sim_time_s");
    // The truth at 100 Hz of simulated time, from boot to the last step.
    let truth_n = log.channels[topics::TRUTH_STATE].messages as f64;
    assert!((truth_n - sim_s * 100.0).abs() <= 1.0, "{truth_n} truth samples over {sim_s} s");
    let vehicle = &log.metadata[topics::VEHICLE_METADATA];
    assert!(vehicle["vehicle"].contains("SITL") && vehicle["seed"] == "5", "{vehicle:?}");
    assert!(vehicle["mission_file"].ends_with("indoor_circle_mid.toml"), "{vehicle:?}");
    assert_eq!(log.metadata[topics::PARAMETERS_METADATA].len(), cyb_params::COUNT);
    // The selection flown, as the index of its label (a parameter file's form).
    let geometric = cyb_params::choices::OUTER_LABELS.iter().position(|l| *l == "geometric").unwrap();
    assert_eq!(log.metadata[topics::PARAMETERS_METADATA]["CTL_OUTER"], geometric.to_string());
    let sitl_meta = &log.metadata[topics::SITL_METADATA];
    assert_eq!(sitl_meta["truth_rate_hz"], "100");
    assert_eq!(log.attachments.iter().map(|a| a.0.as_str()).collect::<Vec<_>>(), ["trajectory-0.toml"]);

    // The summary's columns against the report's. Tracking: the same quantity (estimate to
    // reference, in f32 as CYB_CONTROLLER_STATUS computes it), which the report takes every
    // physics step while the trajectory flies and the summary from CYB_CONTROLLER_STATUS, every
    // 50 ms while CYB_TRAJECTORY_PROGRESS (5 Hz) says active. The reference is held between
    // outer-loop steps (4 ms for the geometric controller at 250 Hz) while the estimate moves at
    // up to 7.8 m/s, so the error has a sawtooth of a few centimetres within each outer step, and
    // a stream whose period is a multiple of 2 ms samples only some phases of it: the summary reads
    // 1.00 cm where every step gives 0.86 cm for this flight. 25 % allows that and still catches
    // a wrong signal (the contour error is about half) or a wrong unit.
    let s = FlightSummary::of(&log.frames);
    let t = s.tracking_m.expect("tracking samples");
    let (rms_report, max_report) = (f(&report, "tracking_rms_m"), f(&report, "tracking_max_m"));
    assert!((t.rms - rms_report).abs() <= 0.25 * rms_report, "summary {} vs report {rms_report}", t.rms);
    // Every summary sample is one of the report's (the same f32 value); the max of a subset.
    assert!(t.max <= max_report * (1.0 + 1e-6), "summary max {} > report max {max_report}", t.max);
    assert!(t.max >= 0.7 * max_report, "summary max {} vs {max_report}", t.max);
    // Speed: the summary's LOCAL_POSITION_NED samples (30 Hz) are the estimate's velocity, which the
    // report takes every step of the mission, where the peak is (takeoff and landing fly at
    // 1 m/s). So the summary is at most the report (up to f32 rounding); the nearest sample to the
    // peak is within 17 ms of it, where the speed is flat: 2 % below at most.
    let v_report = f(&report, "max_speed_mps");
    assert!(s.max_speed_mps <= v_report + 1e-4, "summary {} > report {v_report}", s.max_speed_mps);
    assert!(s.max_speed_mps >= 0.98 * v_report, "summary {} vs report {v_report}", s.max_speed_mps);
    assert!((s.duration_s - sim_s).abs() < 0.01, "{} vs {sim_s}", s.duration_s);

    // The truth against the estimate the vehicle sent: LOCAL_POSITION_NED minus the true position
    // at the same simulated time, over the armed flight, is the estimator's error, which the
    // report measures at 100 Hz against the simulator directly.
    let bytes = std::fs::read(&path).unwrap();
    let truth = truth_samples(&bytes);
    let armed_ns = (sitl_meta["armed_at_s"].parse::<f64>().unwrap() * 1e9) as u64;
    let mut rx = Receiver::new();
    let (mut errors, mut shifted) = (Vec::new(), Vec::new());
    let (mut estimate, mut to_target) = (None, Vec::new());
    for fr in &log.frames {
        let mut ms = Vec::new();
        rx.feed_frames(&fr.raw, |x| ms.push(x.message));
        for m in ms {
            // Estimate and reference of the same step (both streams at 30 Hz, the estimate
            // first): the tracking error.
            if let MavMessage::POSITION_TARGET_LOCAL_NED(r) = &m
                && let Some((_, p)) = estimate.filter(|(t_ns, _)| *t_ns == fr.log_time_ns)
            {
                let p: [f32; 3] = p;
                let d = [p[0] - r.x, p[1] - r.y, p[2] - r.z];
                to_target.push(f64::from((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()));
            }
            if let MavMessage::LOCAL_POSITION_NED(p) = m
                && fr.log_time_ns >= armed_ns
            {
                estimate = Some((fr.log_time_ns, [p.x, p.y, p.z]));
                let est = [f64::from(p.y), f64::from(p.x), -f64::from(p.z)];
                let d = |q: [f64; 3]| (0..3).map(|k| (est[k] - q[k]).powi(2)).sum::<f64>().sqrt();
                errors.push(d(truth_at(&truth, fr.log_time_ns).unwrap()));
                // The same, matched one LOCAL_POSITION_NED interval late: what a time base off by
                // a message would give.
                shifted.push(d(truth_at(&truth, fr.log_time_ns.saturating_sub(33_000_000)).unwrap()));
            }
        }
    }
    // The report's every-step tracking RMS from the log's own estimate and reference: a 30 Hz
    // subsample on steps of every phase of the outer loop, if not evenly (33 333 µs rounds up to
    // 34, 67, 100 ms, …): 0.96 cm here, within 15 %.
    let rms_to_target = rms(&to_target);
    assert!(to_target.len() > 300, "{} samples", to_target.len());
    assert!(
        (rms_to_target - rms_report).abs() <= 0.15 * rms_report,
        "LOCAL_POSITION_NED to POSITION_TARGET_LOCAL_NED {rms_to_target} vs report {rms_report}"
    );
    let est_rms = report["estimator"]["rms_pos_m"].as_f64().unwrap();
    let log_rms = rms(&errors);
    // Two samplings (30 Hz, 100 Hz) of the same error: within 30 % of each other, and 0.2 mm for
    // the f32 positions and the truth's carry-forward.
    assert!((log_rms - est_rms).abs() <= 0.3 * est_rms + 2e-4, "log {log_rms} m vs report {est_rms} m");
    assert!(rms(&shifted) > 10.0 * (est_rms + 2e-4), "a misaligned truth must not pass: {}", rms(&shifted));

    // Logging changes nothing about the flight.
    let plain = fly("5", &[]);
    for key in ["rms_error_m", "max_error_m", "tracking_rms_m", "max_speed_mps", "flight_time_s", "samples"] {
        assert_eq!(plain[key], report[key], "{key}");
    }
    assert_eq!(plain["estimator"], report["estimator"]);
}

#[test]
fn the_same_seed_gives_the_same_bytes() {
    let dir = Scratch::new("same");
    let [a, b, c] = ["a.mcap", "b.mcap", "c.mcap"].map(|n| dir.file(n));
    fly("3", &["--log", a.to_str().unwrap()]);
    fly("3", &["--log", b.to_str().unwrap()]);
    fly("4", &["--log", c.to_str().unwrap()]);
    let [a, b, c] = [a, b, c].map(|p| std::fs::read(p).unwrap());
    assert!(a == b, "two runs of seed 3 differ ({} and {} bytes)", a.len(), b.len());
    assert!(a != c, "seed 4 gives the same log as seed 3");
}

#[test]
fn bad_log_paths_are_refused_before_flying_and_an_old_file_is_replaced() {
    let dir = Scratch::new("bad");
    let mission = root().join(MISSION);
    let m = mission.to_str().unwrap();
    let missing = dir.file("no/such/folder/x.mcap");
    let folder = dir.0.to_str().unwrap().to_string();
    for (path, needle) in [(missing.to_str().unwrap(), "does not exist"), (folder.as_str(), "is a directory")]
    {
        let out = sitl(&["fly", "--mission", m, "--log", path]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && out.stdout.is_empty(), "{stderr}");
        assert!(stderr.contains("--log") && stderr.contains(path) && stderr.contains(needle), "{stderr}");
        assert!(!stderr.contains("panicked") && stderr.trim_end().lines().count() == 1, "{stderr}");
    }
    assert!(!missing.exists());
    // A device that takes no bytes (Linux's full device): the writer's error, with the reason.
    if Path::new("/dev/full").exists() {
        let out = sitl(&["fly", "--mission", m, "--log", "/dev/full"]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains("--log /dev/full") && stderr.contains("No space left"), "{stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
    // A file there is replaced, as `cyb record` replaces one.
    let old = dir.file("old.mcap");
    std::fs::write(&old, b"not a log").unwrap();
    fly("1", &["--log", old.to_str().unwrap()]);
    assert!(read_file(&old).unwrap().has_summary);
}
