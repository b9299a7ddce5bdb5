//! [`FlightTrack`] from a synthetic flight written with the log's own writer: hover, a circle
//! flown as a trajectory, hover again; with and without a `/plan`.

use cyb_flightlog::{
    FlightLogWriter, FlightSummary, FlightTrack, LogClock, PlanSource, TrackError, read_file,
};
use cyb_protocol::MavMessage;
use cyb_protocol::dialect::{
    CYB_CONTROLLER_STATUS_DATA, CYB_TRAJECTORY_PROGRESS_DATA, CybTrajectoryState, LOCAL_POSITION_NED_DATA,
    POSITION_TARGET_LOCAL_NED_DATA,
};
use cyb_protocol::framing::Encoder;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cyb-flightlog-track-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join("flight.mcap")
}

/// Ticks of 20 ms: 1 s hover, `active_ticks` on a 2-m circle at 1 m altitude (NED z = −1) with
/// an error of `0.01·(i mod 7)` m, then 1 s hover. Frames per tick: progress, position,
/// reference, controller status (the status before the position so the first active tick's
/// status counts, as the summary counts it).
fn flight(path: &Path, active_ticks: u32, plan: bool) {
    let t0 = Instant::now();
    let mut w = FlightLogWriter::create(path, "test", LogClock::new(t0, 1_000_000_000_000)).unwrap();
    let mut enc = Encoder::new(1, 1);
    if plan {
        // Straight east then north, NED: the plan is logged before the trajectory starts.
        w.plan(t0, &[[0.0, 0.0, -1.0], [0.0, 3.0, -1.0], [4.0, 3.0, -1.0]]).unwrap();
    }
    let hover = 50;
    let omega = 1.0_f32; // rad/s on r = 2 m: 2 m/s
    for i in 0..(2 * hover + active_ticks) {
        let at = t0 + Duration::from_millis(20 * u64::from(i) + 1);
        let k = i.saturating_sub(hover).min(active_ticks);
        let active = i >= hover && i < hover + active_ticks;
        let state = match (i < hover, active) {
            (true, _) => CybTrajectoryState::CYB_TRAJECTORY_STATE_LOADED,
            (_, true) => CybTrajectoryState::CYB_TRAJECTORY_STATE_ACTIVE,
            _ => CybTrajectoryState::CYB_TRAJECTORY_STATE_FINISHED,
        };
        let th = omega * 0.02 * k as f32;
        let (n, e) = (2.0 * th.cos(), 2.0 * th.sin());
        let (vn, ve) = if active { (-2.0 * omega * th.sin(), 2.0 * omega * th.cos()) } else { (0.0, 0.0) };
        let messages = [
            MavMessage::CYB_TRAJECTORY_PROGRESS(CYB_TRAJECTORY_PROGRESS_DATA { state, ..Default::default() }),
            MavMessage::CYB_CONTROLLER_STATUS(CYB_CONTROLLER_STATUS_DATA {
                tracking_error: 0.01 * (i % 7) as f32,
                ..Default::default()
            }),
            MavMessage::LOCAL_POSITION_NED(LOCAL_POSITION_NED_DATA {
                x: n,
                y: e,
                z: -1.0,
                vx: vn,
                vy: ve,
                vz: 0.0,
                ..Default::default()
            }),
            MavMessage::POSITION_TARGET_LOCAL_NED(POSITION_TARGET_LOCAL_NED_DATA {
                x: n,
                y: e,
                z: -1.0,
                ..Default::default()
            }),
        ];
        for m in messages {
            let raw = enc.encode(&m);
            w.frame(at, raw.raw_bytes(), &m).unwrap();
        }
    }
    w.finish().unwrap();
}

#[test]
fn the_track_is_the_flown_part_in_enu_and_its_error_is_the_summarys() {
    let path = temp("plan");
    flight(&path, 200, true);
    let log = read_file(&path).unwrap();
    assert_eq!(log.plans.len(), 1);
    let t = FlightTrack::of(&log).unwrap();

    // Exactly the active ticks: the tick whose progress says active counts its own position.
    assert_eq!(t.executed.len(), 200);
    assert_eq!(t.errors.len(), 200);
    let first = t.executed[0];
    assert_eq!(first.t_s, 0.0, "times start at the trajectory");
    // NED (2, 0, −1) is ENU (0, 2, 1).
    assert_eq!(first.enu_m, [0.0, 2.0, 1.0]);
    let last = t.executed[199];
    assert!((last.t_s - 199.0 * 0.02).abs() < 1e-6, "{}", last.t_s);
    assert!((t.mean_speed_mps() - 2.0).abs() < 1e-4, "{}", t.mean_speed_mps());
    assert!((t.max_speed_mps() - 2.0).abs() < 1e-4);
    assert!(t.executed.iter().all(|s| (s.enu_m[0].hypot(s.enu_m[1]) - 2.0).abs() < 1e-5));

    // The plan of the /plan channel, converted to ENU: 3 m east then 4 m north.
    assert_eq!(t.plan_source, PlanSource::Uploaded);
    assert_eq!(t.planned_enu_m, vec![[0.0, 0.0, 1.0], [3.0, 0.0, 1.0], [3.0, 4.0, 1.0]]);
    assert!((t.planned_length_m() - 7.0).abs() < 1e-9);

    // The same error samples as the summary, so the same mean and RMS.
    let s = FlightSummary::of(&log.frames);
    assert_eq!(t.error_stats(), s.tracking_m);
    assert!((t.trajectory_s - s.trajectory_s).abs() < 1e-12);
    assert!((t.trajectory_s - 4.0).abs() < 1e-6, "{}", t.trajectory_s);
}

#[test]
fn without_a_plan_the_reference_positions_are_the_planned_path() {
    let path = temp("reference");
    flight(&path, 100, false);
    let t = FlightTrack::of(&read_file(&path).unwrap()).unwrap();
    assert_eq!(t.plan_source, PlanSource::Reference);
    assert_eq!(t.planned_enu_m.len(), 100);
    assert_eq!(t.planned_enu_m[0], [0.0, 2.0, 1.0]);
}

#[test]
fn a_log_without_a_flown_trajectory_has_no_track() {
    let path = temp("hover");
    flight(&path, 0, true);
    assert_eq!(FlightTrack::of(&read_file(&path).unwrap()), Err(TrackError::NoTrajectory));

    let empty = temp("empty");
    let w = FlightLogWriter::create(&empty, "test", LogClock::new(Instant::now(), 1)).unwrap();
    w.finish().unwrap();
    assert_eq!(FlightTrack::of(&read_file(&empty).unwrap()), Err(TrackError::NoFrames));
}
