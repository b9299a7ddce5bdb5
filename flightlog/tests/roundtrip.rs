//! A log written, read back, cut short and recovered.

use cyb_flightlog::{FlightLogWriter, LogClock, read, read_file, recover, topics};
use cyb_protocol::MavMessage;
use cyb_protocol::dialect::{
    ATTITUDE_QUATERNION_DATA, CYB_CONTROLLER_STATUS_DATA, LOCAL_POSITION_NED_DATA, MavSeverity,
    STATUSTEXT_DATA,
};
use cyb_protocol::framing::Encoder;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::{Duration, Instant};

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cyb-flightlog-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join("flight.mcap")
}

/// Message `i` of a mix: position, attitude, controller status and, now and then, a text.
fn message(i: u32) -> MavMessage {
    match i % 4 {
        0 => MavMessage::LOCAL_POSITION_NED(LOCAL_POSITION_NED_DATA {
            time_boot_ms: i,
            x: i as f32,
            z: -1.0,
            ..Default::default()
        }),
        1 => MavMessage::ATTITUDE_QUATERNION(ATTITUDE_QUATERNION_DATA { q1: 1.0, ..Default::default() }),
        2 => MavMessage::CYB_CONTROLLER_STATUS(CYB_CONTROLLER_STATUS_DATA {
            tracking_error: 0.01 * i as f32,
            ..Default::default()
        }),
        _ => {
            let mut text = [0u8; 50];
            text[..5].copy_from_slice(b"hello");
            MavMessage::STATUSTEXT(STATUSTEXT_DATA {
                severity: MavSeverity::MAV_SEVERITY_INFO,
                text: text.into(),
                id: 0,
                chunk_seq: 0,
            })
        }
    }
}

/// Writes `n` frames 10 ms apart; returns the writer (not finished) and the frames' bytes.
fn write(path: &std::path::Path, n: u32) -> (FlightLogWriter, Vec<Vec<u8>>) {
    let t0 = Instant::now();
    let mut w = FlightLogWriter::create(path, "test", LogClock::new(t0, 1_000_000_000_000)).unwrap();
    let mut enc = Encoder::new(1, 1);
    let mut sent = Vec::new();
    for i in 0..n {
        let m = message(i);
        let raw = enc.encode(&m);
        w.frame(t0 + Duration::from_millis(10 * u64::from(i)), raw.raw_bytes(), &m).unwrap();
        sent.push(raw.raw_bytes().to_vec());
    }
    (w, sent)
}

#[test]
fn every_frame_reads_back_byte_for_byte_beside_the_decoded_channels() {
    let path = temp("whole");
    let (mut w, sent) = write(&path, 400);
    w.metadata(topics::PARAMETERS_METADATA, BTreeMap::from([("MPC_W_CONTOUR".into(), "3000".into())]))
        .unwrap();
    w.plan(Instant::now(), &[[0.0, 0.0, -1.0], [1.0, 0.0, -1.0]]).unwrap();
    w.attach(Instant::now(), "trajectory-7.toml", "application/toml", b"[[segment]]").unwrap();
    assert_eq!(w.finish().unwrap(), 400);
    let log = read_file(&path).unwrap();
    assert!(log.has_summary && log.truncated.is_none());
    assert_eq!(log.frames.iter().map(|f| f.raw.clone()).collect::<Vec<_>>(), sent);
    assert_eq!(log.frames[1].log_time_ns - log.frames[0].log_time_ns, 10_000_000);
    let c = &log.channels;
    assert_eq!((c["/mavlink"].message_encoding.as_str(), c["/mavlink"].messages), ("mavlink", 400));
    assert_eq!(c["/vehicle/pose"].schema, "foxglove.PoseInFrame");
    assert_eq!(c["/tf"].schema, "foxglove.FrameTransform");
    assert_eq!(c["/log"].schema, "foxglove.Log");
    assert_eq!(c["/plan"].schema, "foxglove.PosesInFrame");
    // The plan reads back in world ENU: NED (1, 0, −1) is east 0, north 1, up 1.
    assert_eq!(log.plans.len(), 1);
    assert_eq!(log.plans[0].points_enu_m, [[0.0, 0.0, 1.0], [0.0, 1.0, 1.0]]);
    assert_eq!(
        (c["/controller"].schema.as_str(), c["/controller"].message_encoding.as_str()),
        ("CYB_CONTROLLER_STATUS", "json")
    );
    assert_eq!(c["/controller"].messages, 100);
    // The first position comes before any attitude: 99 poses of 100 positions.
    assert_eq!(c["/vehicle/pose"].messages, 99);
    assert_eq!(log.metadata[topics::PARAMETERS_METADATA]["MPC_W_CONTOUR"], "3000");
    assert_eq!(log.attachments, [("trajectory-7.toml".to_string(), "application/toml".to_string(), 11)]);
}

#[test]
fn a_log_cut_short_loses_at_most_the_open_chunk_and_recovers_whole() {
    let path = temp("cut");
    // 5 s of frames at 100 Hz; the writer is dropped without finishing, as a killed one would be,
    // and the file is cut in the middle of its unfinished tail.
    let (w, sent) = write(&path, 500);
    std::mem::forget(w);
    let bytes = std::fs::read(&path).unwrap();
    let log = read(&bytes, &path).unwrap();
    assert!(!log.has_summary);
    let kept = log.frames.len();
    // Chunks close every second of log time: at most about a second (100 frames) is lost.
    assert!(kept >= sent.len() - 101, "kept {kept} of {}", sent.len());
    assert_eq!(log.frames.iter().map(|f| f.raw.clone()).collect::<Vec<_>>(), sent[..kept]);
    let cut = &bytes[..bytes.len() - 7];
    std::fs::write(&path, cut).unwrap();
    // Cut inside the unfinished tail: the closed chunks are whole, so the same frames read.
    assert_eq!(read(cut, &path).unwrap().frames.len(), kept);
    let out = path.with_extension("recovered.mcap");
    let r = recover(&path, &out).unwrap();
    let again = read_file(&out).unwrap();
    assert!(again.has_summary && again.truncated.is_none(), "{:?}", again.truncated);
    assert_eq!(again.frames.len(), kept);
    assert_eq!(again.frames, log.frames, "the same frames, with their times");
    assert_eq!(r.skipped, 0);
    assert!(r.messages > kept as u64, "the decoded channels come along");
}
