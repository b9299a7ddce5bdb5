//! [`Timeline`]: a log's MAVLink frames decoded once, and its planned paths, with their offsets
//! from the first frame.

use crate::client::Incoming;
use cyb_flightlog::LogContents;
use cyb_protocol::framing::Receiver;
use cyb_protocol::{MavHeader, MavMessage};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// One decoded frame of the log.
#[derive(Clone, Debug)]
pub struct TimedFrame {
    /// Since the log's first frame.
    pub offset: Duration,
    /// Sender and sequence.
    pub header: MavHeader,
    /// The message.
    pub message: MavMessage,
    /// The frame, byte for byte.
    pub raw: Arc<[u8]>,
}

impl TimedFrame {
    /// The frame as the client would have handed it over, arriving at `base + offset`.
    pub fn incoming(&self, base: Instant) -> Incoming {
        Incoming {
            header: self.header,
            message: self.message.clone(),
            at: base + self.offset,
            raw: self.raw.clone(),
        }
    }
}

/// A log's frames in log order (module docs).
#[derive(Clone, Debug, Default)]
pub struct Timeline {
    /// The frames that decode, in the order logged (their offsets never decrease).
    pub frames: Vec<TimedFrame>,
    /// Logged frames that did not decode as our dialect (left out, counted).
    pub undecoded: usize,
    /// The planned paths of the log's `/plan` channel (accepted uploads), in log order, with
    /// their offsets: local NED [m], as the TUI draws a plan.
    pub plans: Vec<(Duration, Vec<[f32; 3]>)>,
    /// From the first frame to the last.
    pub duration: Duration,
}

impl Timeline {
    /// The frames of `log`. Offsets count from its first frame; a frame logged earlier than the
    /// one before it (a clock step on the recording machine) is taken at the earlier one's time,
    /// so time never runs backwards in a replay.
    pub fn of_log(log: &LogContents) -> Self {
        let mut out = Self::default();
        let Some(first_ns) = log.frames.first().map(|f| f.log_time_ns) else { return out };
        let mut latest = Duration::ZERO;
        for logged in &log.frames {
            let offset = Duration::from_nanos(logged.log_time_ns.saturating_sub(first_ns)).max(latest);
            latest = offset;
            // A receiver per frame: a frame that does not decode cannot swallow the next one.
            let mut rx = Receiver::new();
            let mut decoded = false;
            rx.feed_frames(&logged.raw, |f| {
                decoded = true;
                out.frames.push(TimedFrame {
                    offset,
                    header: f.header,
                    raw: Arc::from(f.raw_bytes()),
                    message: f.message,
                });
            });
            out.undecoded += usize::from(!decoded);
        }
        out.duration = latest;
        out.plans = log
            .plans
            .iter()
            .map(|p| {
                let offset = Duration::from_nanos(p.log_time_ns.saturating_sub(first_ns));
                let ned = p.points_enu_m.iter().map(|&[e, n, u]| [n as f32, e as f32, -u as f32]).collect();
                (offset, ned)
            })
            .collect();
        out.plans.sort_by_key(|(offset, _)| *offset);
        out
    }
}
