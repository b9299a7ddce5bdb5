//! The trajectory upload, vehicle side: a state machine in the style of the mission protocol.
//!
//! ```text
//! GCS                                   vehicle
//! CYB_TRAJECTORY_BEGIN(id, n, crc) ──>  refuse at once (BUSY, INVALID, TOO_MANY_SEGMENTS) ─> ACK
//!                                  <──  REQUEST_SEGMENT(id, 0)
//! SEGMENT(id, 0)                   ──>
//!                                  <──  REQUEST_SEGMENT(id, 1)      (re-sent every `item_timeout`,
//! …                                                                   up to `max_retries` times)
//! SEGMENT(id, n−1)                 ──>  CRC, validity and feasibility checks on the staged copy
//!                                  <──  ACK(id, result)             (re-sent for a repeated final
//!                                                                    segment or BEGIN)
//! ```
//!
//! Segments land in a staging buffer of fixed capacity ([`MAX_SEGMENTS`]); the loaded trajectory is
//! replaced only after every check passed, in one assignment, so it is never half replaced. A
//! duplicated segment is ignored and the one wanted is asked for again; an out-of-order one is
//! ignored the same way. A BEGIN with a new id abandons the upload in progress (its sender gets a
//! CANCELLED ack). The CRC-32 runs over the bytes as received ([`cyb_protocol::trajectory_wire`]).
//! A repeat of a finished upload's BEGIN or last segment gets its ACK again (an acceptance always,
//! a refusal within two item timeouts); after that the same upload starts afresh.

use cyb_core::graph::Trajectory;
use cyb_core::time::TimeUs;
use cyb_core::trajectory::feasibility::{Checker, FeasibilityLimits, Infeasible};
use cyb_core::trajectory::{MAX_SEGMENTS, PiecewisePolynomial};
use cyb_core::vehicle::VehicleParams;
use cyb_protocol::dialect::{
    CYB_TRAJECTORY_BEGIN_DATA, CYB_TRAJECTORY_SEGMENT_DATA, CybTrajectoryFlags, CybTrajectoryResult,
};
use cyb_protocol::trajectory_wire::{CRC32, WireSegment};

/// Timing of the upload.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UploadConfig {
    /// How long to wait for a requested segment before asking again [µs].
    pub item_timeout_us: u64,
    /// How many times a segment is asked for again before the upload is cancelled.
    pub max_retries: u8,
}

impl Default for UploadConfig {
    fn default() -> Self {
        Self { item_timeout_us: 250_000, max_retries: 5 }
    }
}

/// Who sent the upload (replies are addressed to them).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Peer {
    /// System id.
    pub system: u8,
    /// Component id.
    pub component: u8,
}

/// What the receiver wants sent or done.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum UploadEvent {
    /// Ask `to` for segment `seq`.
    Request {
        /// Addressee.
        to: Peer,
        /// Upload id.
        id: u32,
        /// Segment wanted.
        seq: u16,
    },
    /// Tell `to` how the upload ended.
    Ack {
        /// Addressee.
        to: Peer,
        /// Upload id.
        id: u32,
        /// Result.
        result: CybTrajectoryResult,
        /// First segment at fault, `u16::MAX` when none.
        failed_segment: u16,
        /// CRC of what was received.
        crc32: u32,
    },
    /// Every segment arrived and the CRC matched: check [`UploadReceiver::staged`], then call
    /// [`UploadReceiver::finish`] with the verdict.
    Complete {
        /// Upload id.
        id: u32,
        /// Its CRC.
        crc32: u32,
    },
}

#[derive(Clone)]
enum State {
    Idle,
    Receiving {
        from: Peer,
        id: u32,
        count: u16,
        crc32: u32,
        flags: u8,
        next: u16,
        retries: u8,
        asked_at: TimeUs,
        digest: crc::Digest<'static, u32>,
    },
    /// Every segment arrived and the CRC matched: the feasibility check runs a slice per poll
    /// ([`UploadReceiver::check_step`]) against the limits of when it started. Leaving this state
    /// (a cancel, a newer upload) drops the check with it, so a stale check can never load anything.
    Checking {
        from: Peer,
        id: u32,
        count: u16,
        crc32: u32,
        flags: u8,
        /// `None` until [`UploadReceiver::start_check`].
        check: Option<(Checker, FeasibilityLimits)>,
    },
    Finished {
        from: Peer,
        id: u32,
        count: u16,
        crc32: u32,
        result: CybTrajectoryResult,
        failed_segment: u16,
        /// The CRC of what was received (0 when the upload ended before its last segment).
        received_crc: u32,
        at: TimeUs,
    },
}

/// The receiver (module docs).
#[derive(Clone)]
pub struct UploadReceiver {
    config: UploadConfig,
    state: State,
    staging: PiecewisePolynomial,
    /// Segments that were duplicates, out of order or for another upload.
    ignored_segments: u32,
    ignored_cancels: u32,
}

/// Sentinel for "no failed segment".
pub const NO_SEGMENT: u16 = u16::MAX;

/// Longest trajectory accepted [s]: a segment that takes the total past it is INVALID. At 200
/// samples per 1 kHz poll its feasibility check takes 0.3 s.
pub const MAX_TRAJECTORY_DURATION_S: f32 = cyb_core::trajectory::feasibility::MAX_UPLOAD_DURATION_S;

impl UploadReceiver {
    /// An idle receiver.
    pub fn new(config: UploadConfig) -> Self {
        Self {
            config,
            state: State::Idle,
            staging: PiecewisePolynomial::new(),
            ignored_segments: 0,
            ignored_cancels: 0,
        }
    }

    /// True while segments are being received or checked.
    pub fn in_progress(&self) -> bool {
        matches!(self.state, State::Receiving { .. } | State::Checking { .. })
    }

    /// Segments ignored so far (duplicates, out of order, stale).
    pub fn ignored_segments(&self) -> u32 {
        self.ignored_segments
    }

    /// Cancels that matched no upload of theirs, ignored.
    pub fn ignored_cancels(&self) -> u32 {
        self.ignored_cancels
    }

    /// Starts the feasibility check of the complete upload against `limits` (taken now, so a
    /// parameter change in the middle does not mix two sets of limits).
    pub fn start_check(&mut self, limits: FeasibilityLimits) {
        if let State::Checking { check, .. } = &mut self.state {
            *check = Some((Checker::new(), limits));
        }
    }

    /// Runs up to `budget` samples of the check; `Some((id, crc, verdict))` once it is known. The
    /// caller then loads the staged trajectory (or not) and calls [`UploadReceiver::finish`].
    pub fn check_step(
        &mut self,
        vehicle: &VehicleParams,
        budget: usize,
    ) -> Option<(u32, u32, Result<(), Infeasible>)> {
        let State::Checking { id, crc32, check: Some((checker, limits)), .. } = &mut self.state else {
            return None;
        };
        let verdict = checker.step(&self.staging, vehicle, limits, budget)?;
        Some((*id, *crc32, verdict))
    }

    /// The complete upload, after [`UploadEvent::Complete`].
    pub fn staged(&self) -> &PiecewisePolynomial {
        &self.staging
    }

    /// The flags of the upload being checked.
    pub fn staged_flags(&self) -> u8 {
        match self.state {
            State::Checking { flags, .. } => flags,
            _ => 0,
        }
    }

    fn ack(to: Peer, id: u32, result: CybTrajectoryResult, failed_segment: u16, crc32: u32) -> UploadEvent {
        UploadEvent::Ack { to, id, result, failed_segment, crc32 }
    }

    /// A BEGIN from `from`. `busy` refuses it (the vehicle is flying the loaded trajectory).
    pub fn on_begin(
        &mut self,
        now: TimeUs,
        from: Peer,
        m: &CYB_TRAJECTORY_BEGIN_DATA,
        busy: bool,
        out: &mut impl FnMut(UploadEvent),
    ) {
        let cancel = m.flags.contains(CybTrajectoryFlags::CYB_TRAJECTORY_FLAGS_CANCEL);
        // A repeated BEGIN: re-send what the first one got, change nothing.
        match self.state {
            // Being checked: the ACK follows when the check ends.
            State::Checking { from: f, id, count, crc32, .. }
                if !cancel
                    && f == from
                    && id == m.trajectory_id
                    && count == m.segment_count
                    && crc32 == m.crc32 =>
            {
                return;
            }
            State::Receiving { from: f, id, count, crc32, next, .. }
                if !cancel
                    && f == from
                    && id == m.trajectory_id
                    && count == m.segment_count
                    && crc32 == m.crc32 =>
            {
                return out(UploadEvent::Request { to: from, id, seq: next });
            }
            State::Finished { from: f, id, count, crc32, result, failed_segment, received_crc, at }
                if !cancel
                    && f == from
                    && id == m.trajectory_id
                    && count == m.segment_count
                    && crc32 == m.crc32
                    && Self::replays(self.config, result, now, at) =>
            {
                return out(Self::ack(from, id, result, failed_segment, received_crc));
            }
            _ => {}
        }
        if cancel {
            if let State::Receiving { from: f, id, .. } | State::Checking { from: f, id, .. } = self.state
                && id == m.trajectory_id
                && f == from
            {
                self.state = State::Idle;
                return out(Self::ack(
                    f,
                    id,
                    CybTrajectoryResult::CYB_TRAJECTORY_RESULT_CANCELLED,
                    NO_SEGMENT,
                    0,
                ));
            }
            // Nothing of this sender's with this id is in progress: there is nothing to cancel, and
            // saying CANCELLED would mislead a sender whose upload goes on.
            self.ignored_cancels = self.ignored_cancels.saturating_add(1);
            return;
        }
        let refuse = |result| Self::ack(from, m.trajectory_id, result, NO_SEGMENT, 0);
        if busy {
            return out(refuse(CybTrajectoryResult::CYB_TRAJECTORY_RESULT_BUSY));
        }
        if m.segment_count == 0 {
            return out(refuse(CybTrajectoryResult::CYB_TRAJECTORY_RESULT_INVALID));
        }
        if usize::from(m.segment_count) > MAX_SEGMENTS {
            return out(refuse(CybTrajectoryResult::CYB_TRAJECTORY_RESULT_TOO_MANY_SEGMENTS));
        }
        // A new upload abandons the one in progress (received or being checked), and says so to its
        // sender.
        if let State::Receiving { from: f, id, .. } | State::Checking { from: f, id, .. } = self.state {
            out(Self::ack(f, id, CybTrajectoryResult::CYB_TRAJECTORY_RESULT_CANCELLED, NO_SEGMENT, 0));
        }
        self.staging.clear();
        self.state = State::Receiving {
            from,
            id: m.trajectory_id,
            count: m.segment_count,
            crc32: m.crc32,
            flags: m.flags.bits(),
            next: 0,
            retries: 0,
            asked_at: now,
            digest: CRC32.digest(),
        };
        out(UploadEvent::Request { to: from, id: m.trajectory_id, seq: 0 });
    }

    /// A SEGMENT from `from`.
    pub fn on_segment(
        &mut self,
        now: TimeUs,
        from: Peer,
        m: &CYB_TRAJECTORY_SEGMENT_DATA,
        out: &mut impl FnMut(UploadEvent),
    ) {
        match &mut self.state {
            State::Receiving { from: f, id, count, crc32, flags, next, retries, asked_at, digest }
                if *f == from && *id == m.trajectory_id =>
            {
                if m.seq != *next {
                    // A duplicate or one out of order: ask again for the one wanted.
                    self.ignored_segments = self.ignored_segments.saturating_add(1);
                    *asked_at = now;
                    return out(UploadEvent::Request { to: from, id: *id, seq: *next });
                }
                let wire = WireSegment::from_message(m);
                wire.update_crc(digest);
                let (from, id, count, crc32, flags) = (*f, *id, *count, *crc32, *flags);
                // A NaN duration is refused by `try_push`.
                let too_long = self.staging.duration_s() + wire.duration_s > MAX_TRAJECTORY_DURATION_S;
                if too_long || self.staging.try_push(wire.to_segment()).is_err() {
                    self.state = State::Finished {
                        from,
                        id,
                        count,
                        crc32,
                        result: CybTrajectoryResult::CYB_TRAJECTORY_RESULT_INVALID,
                        failed_segment: m.seq,
                        received_crc: 0,
                        at: now,
                    };
                    return out(Self::ack(
                        from,
                        id,
                        CybTrajectoryResult::CYB_TRAJECTORY_RESULT_INVALID,
                        m.seq,
                        0,
                    ));
                }
                *next += 1;
                *retries = 0;
                *asked_at = now;
                if *next < count {
                    return out(UploadEvent::Request { to: from, id, seq: *next });
                }
                let got = digest.clone().finalize();
                if got != crc32 {
                    self.state = State::Finished {
                        from,
                        id,
                        count,
                        crc32,
                        result: CybTrajectoryResult::CYB_TRAJECTORY_RESULT_CRC_MISMATCH,
                        failed_segment: NO_SEGMENT,
                        received_crc: got,
                        at: now,
                    };
                    return out(Self::ack(
                        from,
                        id,
                        CybTrajectoryResult::CYB_TRAJECTORY_RESULT_CRC_MISMATCH,
                        NO_SEGMENT,
                        got,
                    ));
                }
                self.state = State::Checking { from, id, count, crc32, flags, check: None };
                out(UploadEvent::Complete { id, crc32 })
            }
            State::Finished { from: f, id, count, result, failed_segment, received_crc, at, .. }
                if *f == from
                    && *id == m.trajectory_id
                    && m.seq.checked_add(1) == Some(*count)
                    && Self::replays(self.config, *result, now, *at) =>
            {
                // The final segment again: our ACK was lost.
                out(Self::ack(from, *id, *result, *failed_segment, *received_crc))
            }
            _ => self.ignored_segments = self.ignored_segments.saturating_add(1),
        }
    }

    /// The verdict on a complete upload (its CRC matched); returns the ACK to send.
    pub fn finish(
        &mut self,
        now: TimeUs,
        result: CybTrajectoryResult,
        failed_segment: u16,
    ) -> Option<UploadEvent> {
        let State::Checking { from, id, count, crc32, .. } = self.state else { return None };
        self.state =
            State::Finished { from, id, count, crc32, result, failed_segment, received_crc: crc32, at: now };
        Some(Self::ack(from, id, result, failed_segment, crc32))
    }

    /// Whether a finished upload's ACK is sent again for a repeat of its BEGIN or last segment:
    /// an acceptance always (the sender missed it), any other result only within two item
    /// timeouts of it; later, the same upload is a new attempt (the limits may have changed).
    fn replays(config: UploadConfig, result: CybTrajectoryResult, now: TimeUs, at: TimeUs) -> bool {
        result == CybTrajectoryResult::CYB_TRAJECTORY_RESULT_ACCEPTED
            || now.0.saturating_sub(at.0) <= 2 * config.item_timeout_us
    }

    /// Re-asks for a segment that did not arrive, and gives up after the retries.
    pub fn poll(&mut self, now: TimeUs, out: &mut impl FnMut(UploadEvent)) {
        let State::Receiving { from, id, count, crc32, next, retries, asked_at, .. } = &mut self.state else {
            return;
        };
        if now.0.saturating_sub(asked_at.0) < self.config.item_timeout_us {
            return;
        }
        if *retries >= self.config.max_retries {
            let (from, id, count, crc32) = (*from, *id, *count, *crc32);
            let result = CybTrajectoryResult::CYB_TRAJECTORY_RESULT_CANCELLED;
            self.state = State::Finished {
                from,
                id,
                count,
                crc32,
                result,
                failed_segment: NO_SEGMENT,
                received_crc: 0,
                at: now,
            };
            return out(Self::ack(from, id, result, NO_SEGMENT, 0));
        }
        *retries += 1;
        *asked_at = now;
        out(UploadEvent::Request { to: *from, id: *id, seq: *next });
    }
}
