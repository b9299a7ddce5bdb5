//! Per-motor counts of the eRPM replies: how many decoded, how many were corrupt, how many never
//! came, and how many captures ran out of time.
//!
//! The flight task keeps one [`ReplyCounters`] (in the DShot output) and adds every frame's
//! replies to it, then copies it into a [`PublishedReplyCounters`] static that other tasks and a
//! debugger can read without reaching into the flight task. The counts saturate at `u32::MAX`
//! (at 1 kHz, 49 days) instead of wrapping.

use super::capture::{MOTORS, Reply};
use core::sync::atomic::{AtomicU32, Ordering};

/// The counts (module docs), indexed by motor (S1 … S4).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ReplyCounters {
    /// Replies that decoded to a period.
    pub good: [u32; MOTORS],
    /// Replies whose line fell but that did not decode (timing, GCR code or checksum).
    pub corrupt: [u32; MOTORS],
    /// Frames the motor did not answer within the window.
    pub missing: [u32; MOTORS],
    /// Captures whose DMA streams had not finished when their time was up (the samples they
    /// did take were still decoded).
    pub timeouts: u32,
}

impl ReplyCounters {
    /// Adds one frame's replies.
    pub fn record(&mut self, replies: &[Reply; MOTORS]) {
        for (m, reply) in replies.iter().enumerate() {
            let count = match reply {
                Reply::Period(_) => &mut self.good[m],
                Reply::Corrupt(_) => &mut self.corrupt[m],
                Reply::Missing => &mut self.missing[m],
            };
            *count = count.saturating_add(1);
        }
    }

    /// Adds one capture that ran out of time.
    pub fn record_timeout(&mut self) {
        self.timeouts = self.timeouts.saturating_add(1);
    }

    /// Frames counted for motor `m` (good + corrupt + missing); 0 for a motor that is not there.
    pub fn frames(&self, m: usize) -> u64 {
        match (self.good.get(m), self.corrupt.get(m), self.missing.get(m)) {
            (Some(g), Some(c), Some(x)) => u64::from(*g) + u64::from(*c) + u64::from(*x),
            _ => 0,
        }
    }
}

/// A copy of [`ReplyCounters`] in atomics, for a `static` (module docs). Each count is read and
/// written whole; a reader between two publications may see some motors' counts one frame apart.
#[derive(Debug)]
pub struct PublishedReplyCounters {
    good: [AtomicU32; MOTORS],
    corrupt: [AtomicU32; MOTORS],
    missing: [AtomicU32; MOTORS],
    timeouts: AtomicU32,
}

impl PublishedReplyCounters {
    /// All zero.
    pub const fn new() -> Self {
        Self {
            good: [const { AtomicU32::new(0) }; MOTORS],
            corrupt: [const { AtomicU32::new(0) }; MOTORS],
            missing: [const { AtomicU32::new(0) }; MOTORS],
            timeouts: AtomicU32::new(0),
        }
    }

    /// Replaces the copy with `counters`.
    pub fn publish(&self, counters: &ReplyCounters) {
        for m in 0..MOTORS {
            self.good[m].store(counters.good[m], Ordering::Relaxed);
            self.corrupt[m].store(counters.corrupt[m], Ordering::Relaxed);
            self.missing[m].store(counters.missing[m], Ordering::Relaxed);
        }
        self.timeouts.store(counters.timeouts, Ordering::Relaxed);
    }

    /// The last published counts.
    pub fn snapshot(&self) -> ReplyCounters {
        let load = |a: &[AtomicU32; MOTORS]| core::array::from_fn(|m| a[m].load(Ordering::Relaxed));
        ReplyCounters {
            good: load(&self.good),
            corrupt: load(&self.corrupt),
            missing: load(&self.missing),
            timeouts: self.timeouts.load(Ordering::Relaxed),
        }
    }
}

impl Default for PublishedReplyCounters {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dshot::erpm::TelemetryError;

    #[test]
    fn each_motor_counts_its_own_outcomes() {
        let mut c = ReplyCounters::default();
        let frame = [
            Reply::Period(1000),
            Reply::Missing,
            Reply::Corrupt(TelemetryError::BadChecksum(0x4FAF)),
            Reply::Period(65_408),
        ];
        c.record(&frame);
        c.record(&frame);
        c.record(&[Reply::Missing; MOTORS]);
        assert_eq!(c.good, [2, 0, 0, 2]);
        assert_eq!(c.missing, [1, 3, 1, 1]);
        assert_eq!(c.corrupt, [0, 0, 2, 0]);
        assert_eq!(c.timeouts, 0);
        assert!((0..MOTORS).all(|m| c.frames(m) == 3));
        assert_eq!(c.frames(MOTORS), 0);
    }

    #[test]
    fn the_published_copy_reads_back_what_was_published() {
        let shared = PublishedReplyCounters::new();
        assert_eq!(shared.snapshot(), ReplyCounters::default());
        let c = ReplyCounters {
            good: [1, 2, 3, 4],
            corrupt: [5, 6, 7, 8],
            missing: [9, 10, 11, 12],
            timeouts: 13,
        };
        shared.publish(&c);
        assert_eq!(shared.snapshot(), c);
    }

    #[test]
    fn counts_saturate_instead_of_wrapping() {
        let mut c = ReplyCounters { good: [u32::MAX; MOTORS], timeouts: u32::MAX, ..Default::default() };
        c.record(&[Reply::Period(1000); MOTORS]);
        c.record_timeout();
        assert_eq!(c.good, [u32::MAX; MOTORS]);
        assert_eq!(c.timeouts, u32::MAX);
    }
}
