//! The trajectory upload, ground side (the vehicle's side and the sequence are in
//! `docs/protocol.md`).
//!
//! The vehicle drives the upload by asking for segments; this side answers each request with that
//! segment. When the vehicle says nothing for the resend interval after our last send
//! ([`RESEND_AFTER`], or three smoothed round trips when that is longer, up to
//! [`RESEND_AFTER_MAX`], so a slow radio is not flooded; only answers to messages sent once are
//! timed), the last thing sent goes again (the
//! BEGIN before the first request, otherwise the last segment): the vehicle answers a repeated
//! BEGIN with its current request, a segment it already has by asking for the one it wants, and
//! the final segment of a finished upload with its ACK again. So every loss, in either direction,
//! costs one resend interval and nothing else. A request for a segment before the one last asked
//! for is stale, and a repeat of the last one within half an interval a duplicate: neither is
//! answered, so duplicated packets do not start an echo of extra segments. [`STALL_RESENDS`] resends in a row without
//! progress end the upload with a timeout. The ACK must carry our id and CRC to count.

use super::status_text::{Assembler, StatusText, collect_texts};
use super::subscription::Filter;
use super::{ClientError, VehicleClient};
use cyb_protocol::dialect::{
    CYB_TRAJECTORY_ACK_DATA, CYB_TRAJECTORY_BEGIN_DATA, CYB_TRAJECTORY_REQUEST_SEGMENT_DATA,
    CybTrajectoryFlags, CybTrajectoryResult, STATUSTEXT_DATA,
};
use cyb_protocol::trajectory_wire::{WireSegment, crc32_of};
use cyb_protocol::{MavMessage, MessageData};
use std::time::{Duration, Instant};

/// Silence after which the last message is sent again.
pub const RESEND_AFTER: Duration = Duration::from_millis(25);
/// The longest resend interval, however slow the link.
pub const RESEND_AFTER_MAX: Duration = Duration::from_millis(1000);
/// Resends in a row without progress before giving up (× the interval: at least 2 s, longer than
/// the vehicle's check of the longest trajectory).
pub const STALL_RESENDS: u32 = 80;

/// Where an upload is.
#[derive(Clone, Copy, Debug)]
pub struct UploadProgress {
    /// Segments the vehicle has asked for so far (the highest request + 1).
    pub requested: usize,
    /// Segments in the upload.
    pub count: usize,
}

/// How an upload ended.
#[derive(Clone, Debug)]
pub struct UploadReply {
    /// The upload id.
    pub id: u32,
    /// The CRC we sent.
    pub crc32: u32,
    /// The vehicle's verdict.
    pub result: CybTrajectoryResult,
    /// The first segment at fault, when the verdict names one.
    pub failed_segment: Option<u16>,
    /// The CRC the vehicle computed (0 when it ended before the last segment).
    pub vehicle_crc32: u32,
    /// Texts the vehicle sent meanwhile (an infeasibility's reason).
    pub texts: Vec<StatusText>,
    /// Segments sent, counting resends.
    pub segments_sent: usize,
    /// Resends after silence.
    pub resends: u32,
    /// From BEGIN to ACK.
    pub elapsed: Duration,
}

impl UploadReply {
    /// Accepted, with our CRC.
    pub fn accepted(&self) -> bool {
        self.result == CybTrajectoryResult::CYB_TRAJECTORY_RESULT_ACCEPTED && self.vehicle_crc32 == self.crc32
    }
}

/// A result's short name, e.g. `INFEASIBLE`.
pub fn result_name(r: CybTrajectoryResult) -> &'static str {
    match r {
        CybTrajectoryResult::CYB_TRAJECTORY_RESULT_ACCEPTED => "ACCEPTED",
        CybTrajectoryResult::CYB_TRAJECTORY_RESULT_CRC_MISMATCH => "CRC_MISMATCH",
        CybTrajectoryResult::CYB_TRAJECTORY_RESULT_TOO_MANY_SEGMENTS => "TOO_MANY_SEGMENTS",
        CybTrajectoryResult::CYB_TRAJECTORY_RESULT_INFEASIBLE => "INFEASIBLE",
        CybTrajectoryResult::CYB_TRAJECTORY_RESULT_BUSY => "BUSY",
        CybTrajectoryResult::CYB_TRAJECTORY_RESULT_INVALID => "INVALID",
        CybTrajectoryResult::CYB_TRAJECTORY_RESULT_CANCELLED => "CANCELLED",
    }
}

impl VehicleClient {
    /// Uploads `segments` as trajectory `id` (module docs). `start` asks the vehicle to fly it as
    /// soon as it is accepted.
    pub async fn upload_trajectory(
        &self,
        segments: &[WireSegment],
        id: u32,
        start: bool,
        mut progress: impl FnMut(UploadProgress),
    ) -> Result<UploadReply, ClientError> {
        let target = self.target()?;
        let count = u16::try_from(segments.len()).map_err(|_| {
            ClientError::Protocol(format!("{} segments: at most 65535 fit the protocol", segments.len()))
        })?;
        let crc32 = crc32_of(segments.iter().copied());
        let ids =
            vec![CYB_TRAJECTORY_REQUEST_SEGMENT_DATA::ID, CYB_TRAJECTORY_ACK_DATA::ID, STATUSTEXT_DATA::ID];
        let mut sub = self.subscribe(Filter::Ids(ids), 1024).await?;
        let mut texts = Assembler::default();
        let mut collected = Vec::new();
        let flags = if start {
            CybTrajectoryFlags::CYB_TRAJECTORY_FLAGS_START_ON_ACCEPT
        } else {
            CybTrajectoryFlags::empty()
        };
        let begin = MavMessage::CYB_TRAJECTORY_BEGIN(CYB_TRAJECTORY_BEGIN_DATA {
            trajectory_id: id,
            crc32,
            segment_count: count,
            target_system: target.system,
            target_component: target.component,
            flags,
        });
        let segment = |seq: u16| {
            MavMessage::CYB_TRAJECTORY_SEGMENT(segments[usize::from(seq)].to_message(
                target.system,
                target.component,
                id,
                seq,
            ))
        };
        let started = Instant::now();
        let mut last_sent = begin.clone();
        self.send(begin).await?;
        let (mut segments_sent, mut resends, mut stalled) = (0usize, 0u32, 0u32);
        let mut highest = 0usize;
        let mut last_send_at = Instant::now();
        let mut resend_after = RESEND_AFTER;
        let mut srtt: Option<Duration> = None;
        let mut resent = false;
        loop {
            let deadline = tokio::time::Instant::from_std(last_send_at + resend_after);
            match tokio::time::timeout_at(deadline, sub.recv()).await {
                Err(_) => {
                    resent = true;
                    stalled += 1;
                    if stalled > STALL_RESENDS {
                        return Err(ClientError::Timeout {
                            what: format!("trajectory upload (segment {highest} of {count})"),
                            attempts: stalled,
                            waited: started.elapsed(),
                        });
                    }
                    resends += 1;
                    if matches!(last_sent, MavMessage::CYB_TRAJECTORY_SEGMENT(_)) {
                        segments_sent += 1;
                    }
                    last_send_at = Instant::now();
                    self.send(last_sent.clone()).await?;
                }
                Ok(None) => return Err(ClientError::Closed(self.link_state().closed.unwrap_or_default())),
                Ok(Some(i)) => match i.message {
                    MavMessage::CYB_TRAJECTORY_REQUEST_SEGMENT(r) if r.trajectory_id == id => {
                        if r.seq >= count {
                            return Err(ClientError::Protocol(format!(
                                "the vehicle asked for segment {} of an upload of {count}",
                                r.seq
                            )));
                        }
                        let wanted = usize::from(r.seq) + 1;
                        if wanted > highest {
                            if !resent {
                                // Karn: only an answer to a message sent once times the round trip.
                                let sample = last_send_at.elapsed();
                                let s = srtt.map_or(sample, |s| (7 * s + sample) / 8);
                                srtt = Some(s);
                                resend_after = (3 * s).clamp(RESEND_AFTER, RESEND_AFTER_MAX);
                            }
                            resent = false;
                            highest = wanted;
                            stalled = 0;
                            progress(UploadProgress { requested: highest, count: segments.len() });
                        } else if wanted < highest || last_send_at.elapsed() < resend_after / 2 {
                            // A stale request (the vehicle never goes back), or a duplicate of the
                            // one just answered: answering it would only echo on.
                            continue;
                        } else {
                            // Asked again: the answer to this send does not time the link.
                            resent = true;
                        }
                        last_sent = segment(r.seq);
                        last_send_at = Instant::now();
                        segments_sent += 1;
                        self.send(last_sent.clone()).await?;
                    }
                    MavMessage::CYB_TRAJECTORY_ACK(a) if a.trajectory_id == id => {
                        if a.result != CybTrajectoryResult::CYB_TRAJECTORY_RESULT_ACCEPTED {
                            collect_texts(&mut sub, &mut texts, &mut collected).await;
                        } else {
                            progress(UploadProgress { requested: segments.len(), count: segments.len() });
                        }
                        return Ok(UploadReply {
                            id,
                            crc32,
                            result: a.result,
                            failed_segment: (a.failed_segment != u16::MAX).then_some(a.failed_segment),
                            vehicle_crc32: a.crc32,
                            texts: collected,
                            segments_sent,
                            resends,
                            elapsed: started.elapsed(),
                        });
                    }
                    MavMessage::STATUSTEXT(t) => collected.extend(texts.push(&t)),
                    _ => {}
                },
            }
        }
    }
}
