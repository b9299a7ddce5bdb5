//! The upload state machine against lost, duplicated and reordered packets.

use super::upload::*;
use cyb_core::frames::Vec3;
use cyb_core::graph::Trajectory;
use cyb_core::time::TimeUs;
use cyb_core::trajectory::PolySegment;
use cyb_protocol::dialect::{
    CYB_TRAJECTORY_BEGIN_DATA, CYB_TRAJECTORY_SEGMENT_DATA, CybTrajectoryFlags, CybTrajectoryResult as R,
};
use cyb_protocol::trajectory_wire::{WireSegment, crc32_of};
use std::vec::Vec;

const GCS: Peer = Peer { system: 255, component: 190 };

fn segments(n: usize) -> Vec<WireSegment> {
    (0..n)
        .map(|i| {
            WireSegment::from_segment(&PolySegment::hold(Vec3::new(i as f32, 0.0, 1.0), 0.0, 1.0 + i as f32))
        })
        .collect()
}

fn begin(id: u32, segs: &[WireSegment]) -> CYB_TRAJECTORY_BEGIN_DATA {
    CYB_TRAJECTORY_BEGIN_DATA {
        target_system: 1,
        target_component: 1,
        trajectory_id: id,
        segment_count: segs.len() as u16,
        crc32: crc32_of(segs.iter().copied()),
        flags: CybTrajectoryFlags::empty(),
    }
}

fn seg(id: u32, segs: &[WireSegment], i: u16) -> CYB_TRAJECTORY_SEGMENT_DATA {
    segs[i as usize].to_message(1, 1, id, i)
}

struct Rx {
    r: UploadReceiver,
    events: Vec<UploadEvent>,
}

impl Rx {
    fn new() -> Self {
        Self { r: UploadReceiver::new(UploadConfig::default()), events: Vec::new() }
    }
    fn begin(&mut self, t: u64, m: &CYB_TRAJECTORY_BEGIN_DATA, busy: bool) -> Vec<UploadEvent> {
        let mut ev = Vec::new();
        self.r.on_begin(TimeUs(t), GCS, m, busy, &mut |e| ev.push(e));
        self.events.extend(ev.iter().copied());
        ev
    }
    fn seg(&mut self, t: u64, m: &CYB_TRAJECTORY_SEGMENT_DATA) -> Vec<UploadEvent> {
        let mut ev = Vec::new();
        self.r.on_segment(TimeUs(t), GCS, m, &mut |e| ev.push(e));
        ev
    }
    fn poll(&mut self, t: u64) -> Vec<UploadEvent> {
        let mut ev = Vec::new();
        self.r.poll(TimeUs(t), &mut |e| ev.push(e));
        ev
    }
}

fn request(seq: u16) -> UploadEvent {
    UploadEvent::Request { to: GCS, id: 7, seq }
}

fn result_of(events: &[UploadEvent]) -> Option<R> {
    events.iter().find_map(|e| match e {
        UploadEvent::Ack { result, .. } => Some(*result),
        _ => None,
    })
}

#[test]
fn a_clean_upload_requests_each_segment_then_completes() {
    let s = segments(4);
    let mut rx = Rx::new();
    assert_eq!(rx.begin(0, &begin(7, &s), false), [request(0)]);
    for i in 0..3 {
        assert_eq!(rx.seg(1000, &seg(7, &s, i)), [request(i + 1)]);
    }
    let done = rx.seg(2000, &seg(7, &s, 3));
    assert!(matches!(done[..], [UploadEvent::Complete { id: 7, .. }]), "{done:?}");
    assert_eq!(rx.r.staged().len(), 4);
    assert_eq!(rx.r.staged().duration_s(), 1.0 + 2.0 + 3.0 + 4.0);
    let ack = rx.r.finish(TimeUs(2500), R::CYB_TRAJECTORY_RESULT_ACCEPTED, NO_SEGMENT).unwrap();
    assert_eq!(result_of(&[ack]), Some(R::CYB_TRAJECTORY_RESULT_ACCEPTED));
    assert!(!rx.r.in_progress());
}

#[test]
fn duplicated_and_reordered_segments_are_ignored_and_the_wanted_one_asked_again() {
    let s = segments(3);
    let mut rx = Rx::new();
    rx.begin(0, &begin(7, &s), false);
    rx.seg(10, &seg(7, &s, 0));
    assert_eq!(rx.seg(20, &seg(7, &s, 0)), [request(1)], "duplicate");
    assert_eq!(rx.seg(30, &seg(7, &s, 2)), [request(1)], "out of order");
    rx.seg(40, &seg(7, &s, 1));
    let done = rx.seg(50, &seg(7, &s, 2));
    assert!(matches!(done[..], [UploadEvent::Complete { .. }]));
    assert_eq!(rx.r.ignored_segments(), 2);
    // The staged copy is exactly what was sent, in order.
    for (i, sent) in s.iter().enumerate() {
        assert_eq!(rx.r.staged().segment(i).unwrap().duration_s, sent.duration_s);
    }
}

#[test]
fn a_lost_segment_is_asked_for_again_until_the_retries_run_out() {
    let s = segments(2);
    let mut rx = Rx::new();
    rx.begin(0, &begin(7, &s), false);
    assert!(rx.poll(249_999).is_empty(), "not yet");
    assert_eq!(rx.poll(250_000), [request(0)]);
    for k in 2..=5 {
        assert_eq!(rx.poll(k * 250_000), [request(0)]);
    }
    let gave_up = rx.poll(6 * 250_000);
    assert_eq!(result_of(&gave_up), Some(R::CYB_TRAJECTORY_RESULT_CANCELLED));
    assert!(!rx.r.in_progress());
}

#[test]
fn a_retry_that_arrives_recovers_the_upload() {
    let s = segments(2);
    let mut rx = Rx::new();
    rx.begin(0, &begin(7, &s), false);
    rx.seg(1000, &seg(7, &s, 0));
    // Segment 1 is lost once; the request is repeated and the resend arrives.
    assert_eq!(rx.poll(251_000), [request(1)]);
    assert!(matches!(rx.seg(260_000, &seg(7, &s, 1))[..], [UploadEvent::Complete { .. }]));
}

#[test]
fn a_wrong_crc_is_refused_and_reports_the_crc_received() {
    let s = segments(2);
    let mut m = begin(7, &s);
    m.crc32 ^= 1;
    let mut rx = Rx::new();
    rx.begin(0, &m, false);
    rx.seg(1, &seg(7, &s, 0));
    let ev = rx.seg(2, &seg(7, &s, 1));
    assert_eq!(result_of(&ev), Some(R::CYB_TRAJECTORY_RESULT_CRC_MISMATCH));
    let UploadEvent::Ack { crc32, .. } = ev[0] else { panic!() };
    assert_eq!(crc32, crc32_of(s.iter().copied()));
}

#[test]
fn refusals_at_begin() {
    let s = segments(2);
    let mut rx = Rx::new();
    assert_eq!(result_of(&rx.begin(0, &begin(7, &s), true)), Some(R::CYB_TRAJECTORY_RESULT_BUSY));
    assert_eq!(result_of(&rx.begin(0, &begin(7, &[]), false)), Some(R::CYB_TRAJECTORY_RESULT_INVALID));
    let mut big = begin(7, &s);
    big.segment_count = (cyb_core::trajectory::MAX_SEGMENTS + 1) as u16;
    assert_eq!(result_of(&rx.begin(0, &big, false)), Some(R::CYB_TRAJECTORY_RESULT_TOO_MANY_SEGMENTS));
    assert!(!rx.r.in_progress());
}

#[test]
fn a_non_finite_segment_is_invalid_and_named() {
    let mut s = segments(3);
    s[1].coeffs_ned[0][2] = f32::NAN;
    let mut rx = Rx::new();
    rx.begin(0, &begin(7, &s), false);
    rx.seg(1, &seg(7, &s, 0));
    let ev = rx.seg(2, &seg(7, &s, 1));
    assert!(matches!(
        ev[..],
        [UploadEvent::Ack { result: R::CYB_TRAJECTORY_RESULT_INVALID, failed_segment: 1, .. }]
    ));
}

#[test]
fn a_lost_ack_is_recovered_by_repeating_the_last_segment_or_the_begin() {
    let s = segments(2);
    let mut rx = Rx::new();
    rx.begin(0, &begin(7, &s), false);
    rx.seg(1, &seg(7, &s, 0));
    rx.seg(2, &seg(7, &s, 1));
    rx.r.finish(TimeUs(2), R::CYB_TRAJECTORY_RESULT_ACCEPTED, NO_SEGMENT);
    let again = rx.seg(3, &seg(7, &s, 1));
    assert_eq!(result_of(&again), Some(R::CYB_TRAJECTORY_RESULT_ACCEPTED));
    let UploadEvent::Ack { crc32, .. } = again[0] else { panic!() };
    assert_eq!(crc32, crc32_of(s.iter().copied()), "the replay carries the CRC received");
    assert_eq!(result_of(&rx.begin(4, &begin(7, &s), false)), Some(R::CYB_TRAJECTORY_RESULT_ACCEPTED));
    assert!(!rx.r.in_progress(), "a repeated BEGIN of a finished upload does not restart it");
}

#[test]
fn a_refused_upload_can_be_retried_once_its_ack_is_old() {
    let s = segments(2);
    let mut m = begin(7, &s);
    m.crc32 ^= 1;
    let mut rx = Rx::new();
    rx.begin(0, &m, false);
    rx.seg(1, &seg(7, &s, 0));
    assert_eq!(result_of(&rx.seg(2, &seg(7, &s, 1))), Some(R::CYB_TRAJECTORY_RESULT_CRC_MISMATCH));
    assert_eq!(
        result_of(&rx.begin(100_000, &m, false)),
        Some(R::CYB_TRAJECTORY_RESULT_CRC_MISMATCH),
        "replayed"
    );
    assert_eq!(rx.begin(1_000_000, &m, false), [request(0)], "a new attempt later");
}

#[test]
fn hostile_sequence_numbers_and_durations_are_handled() {
    let s = segments(1);
    let mut rx = Rx::new();
    rx.begin(0, &begin(7, &s), false);
    rx.seg(1, &seg(7, &s, 0));
    rx.r.finish(TimeUs(2), R::CYB_TRAJECTORY_RESULT_ACCEPTED, NO_SEGMENT);
    let mut last = seg(7, &s, 0);
    last.seq = u16::MAX;
    assert!(rx.seg(3, &last).is_empty(), "seq 65535 neither overflows nor replays");
    let mut long = segments(1);
    long[0].duration_s = 1e30;
    rx.begin(10, &begin(8, &long), false);
    let ev = rx.seg(11, &long[0].to_message(1, 1, 8, 0));
    assert!(matches!(
        ev[..],
        [UploadEvent::Ack { result: R::CYB_TRAJECTORY_RESULT_INVALID, failed_segment: 0, .. }]
    ));
}

#[test]
fn a_repeated_begin_mid_upload_resends_the_request_and_a_new_one_cancels_the_old() {
    let s = segments(3);
    let mut rx = Rx::new();
    rx.begin(0, &begin(7, &s), false);
    rx.seg(1, &seg(7, &s, 0));
    assert_eq!(rx.begin(2, &begin(7, &s), false), [request(1)]);
    let ev = rx.begin(3, &begin(8, &s), false);
    assert_eq!(result_of(&ev), Some(R::CYB_TRAJECTORY_RESULT_CANCELLED));
    assert_eq!(ev[1], UploadEvent::Request { to: GCS, id: 8, seq: 0 });
    // Segments of the abandoned upload are ignored.
    assert!(rx.seg(4, &seg(7, &s, 1)).is_empty());
}

#[test]
fn only_the_sender_can_cancel() {
    let s = segments(3);
    let mut rx = Rx::new();
    rx.begin(0, &begin(7, &s), false);
    let mut c = begin(7, &s);
    c.flags = CybTrajectoryFlags::CYB_TRAJECTORY_FLAGS_CANCEL;
    let mut ev = Vec::new();
    rx.r.on_begin(TimeUs(1), Peer { system: 254, component: 1 }, &c, false, &mut |e| ev.push(e));
    assert!(rx.r.in_progress(), "another sender's cancel does not stop it");
    assert_eq!(result_of(&rx.begin(1, &c, false)), Some(R::CYB_TRAJECTORY_RESULT_CANCELLED));
    assert!(!rx.r.in_progress());
}

#[test]
fn a_check_in_progress_ends_with_a_new_upload_and_a_retried_begin_waits_for_it() {
    let v = cyb_core::vehicle::VehicleParams::reference();
    let s = segments(2);
    let mut rx = Rx::new();
    rx.begin(0, &begin(7, &s), false);
    rx.seg(1, &seg(7, &s, 0));
    rx.seg(2, &seg(7, &s, 1));
    rx.r.start_check(cyb_core::trajectory::feasibility::FeasibilityLimits::default());
    assert!(rx.r.check_step(&v, 3).is_none(), "not done after 3 samples");
    // The sender, waiting for its ACK, repeats the BEGIN: nothing changes, the check goes on.
    assert!(rx.begin(3, &begin(7, &s), false).is_empty());
    // Another upload starts: the first one's sender hears CANCELLED, and its check is gone.
    let ev = rx.begin(4, &begin(8, &s), false);
    assert_eq!(result_of(&ev), Some(R::CYB_TRAJECTORY_RESULT_CANCELLED));
    assert!(matches!(ev[0], UploadEvent::Ack { id: 7, .. }));
    assert!(rx.r.check_step(&v, usize::MAX).is_none(), "no stale verdict");
    // The new one is checked from its own start once complete.
    rx.seg(5, &seg(8, &s, 0));
    rx.seg(6, &seg(8, &s, 1));
    rx.r.start_check(cyb_core::trajectory::feasibility::FeasibilityLimits::default());
    let (id, _, verdict) = rx.r.check_step(&v, usize::MAX).unwrap();
    assert_eq!((id, verdict), (8, Ok(())));
}

#[test]
fn a_cancel_that_matches_nothing_is_ignored_not_answered() {
    let s = segments(2);
    let mut rx = Rx::new();
    let mut c = begin(9, &s);
    c.flags = CybTrajectoryFlags::CYB_TRAJECTORY_FLAGS_CANCEL;
    assert!(rx.begin(0, &c, false).is_empty());
    assert_eq!(rx.r.ignored_cancels(), 1);
}

#[test]
fn a_trajectory_longer_than_ten_minutes_is_invalid_at_the_segment_that_crosses() {
    let mut s = segments(3);
    for w in &mut s {
        w.duration_s = 250.0;
    }
    let mut rx = Rx::new();
    rx.begin(0, &begin(7, &s), false);
    rx.seg(1, &seg(7, &s, 0));
    rx.seg(2, &seg(7, &s, 1));
    let ev = rx.seg(3, &seg(7, &s, 2));
    assert!(matches!(
        ev[..],
        [UploadEvent::Ack { result: R::CYB_TRAJECTORY_RESULT_INVALID, failed_segment: 2, .. }]
    ));
}
