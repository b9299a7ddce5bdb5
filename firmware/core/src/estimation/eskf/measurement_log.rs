//! The log of fused measurements that latency compensation replays.
//!
//! Rolling the filter back to a checkpoint to fuse a late measurement must not forget the
//! measurements fused *after* that checkpoint (MoCap fixes a few ms apart, barometer and
//! magnetometer samples). Every measurement that changed the state while compensation is on is
//! logged with the **step it was fused at**, and a replay re-applies it right after predicting that
//! step. Keying by step (not by sample time) keeps a measurement stamped ahead of the IMU, fused at
//! the current step, from being replayed at a later step a second time.
//!
//! Capacity [`LOG_CAPACITY`] covers the 256 ms history at 200 Hz MoCap plus 50 Hz baro and
//! magnetometer and 10 Hz GNSS (≈ 51 + 13 + 13 + 3) with margin. When the oldest entry is
//! overwritten the log remembers its step: a replay that would have to start at or before it can no
//! longer be exact, and is refused (the measurement counts as too old).

use crate::time::TimeUs;
use crate::types::{BaroSample, MagSample, Odometry};

/// Entries kept.
pub const LOG_CAPACITY: usize = 128;

/// One fused measurement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Measurement {
    /// MoCap or GNSS fix.
    Odometry(Odometry),
    /// Barometer sample.
    Baro(BaroSample),
    /// Magnetometer sample.
    Mag(MagSample),
}

impl Measurement {
    /// Sample time.
    pub fn time(&self) -> TimeUs {
        match self {
            Measurement::Odometry(o) => o.time,
            Measurement::Baro(b) => b.time,
            Measurement::Mag(m) => m.time,
        }
    }
}

/// One logged measurement and the step it was fused at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Logged {
    /// The predict step whose state the measurement was fused into.
    pub step: u64,
    /// The measurement.
    pub measurement: Measurement,
}

/// The ring of logged measurements (module docs).
#[derive(Clone, Debug)]
pub struct MeasurementLog {
    entries: [Option<Logged>; LOG_CAPACITY],
    next: usize,
    /// Newest step of an entry the ring has overwritten.
    lost_through_step: Option<u64>,
}

impl Default for MeasurementLog {
    fn default() -> Self {
        Self { entries: [None; LOG_CAPACITY], next: 0, lost_through_step: None }
    }
}

impl MeasurementLog {
    /// Forgets everything.
    pub fn clear(&mut self) {
        *self = Self::default();
    }

    /// Logs `measurement` as fused at `step`, overwriting the oldest entry when full.
    pub fn push(&mut self, step: u64, measurement: Measurement) {
        if let Some(slot) = self.entries.get_mut(self.next) {
            if let Some(old) = slot {
                self.lost_through_step = Some(self.lost_through_step.map_or(old.step, |s| s.max(old.step)));
            }
            *slot = Some(Logged { step, measurement });
        }
        self.next = (self.next + 1) % LOG_CAPACITY;
    }

    /// True when every measurement fused after step `from` is still in the log, so a replay from a
    /// checkpoint at `from` is exact.
    pub fn complete_after(&self, from: u64) -> bool {
        self.lost_through_step.is_none_or(|lost| lost <= from)
    }

    /// The measurements fused at `step`, in the order they were fused.
    pub fn at_step(&self, step: u64) -> impl Iterator<Item = &Measurement> {
        let n = LOG_CAPACITY;
        (0..n)
            .filter_map(move |k| self.entries.get((self.next + k) % n)?.as_ref())
            .filter(move |l| l.step == step)
            .map(|l| &l.measurement)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn baro(t: u64) -> Measurement {
        Measurement::Baro(BaroSample { time: TimeUs(t), altitude_m: t as f32 })
    }

    #[test]
    fn entries_replay_by_step_and_overflow_is_remembered() {
        let mut log = MeasurementLog::default();
        log.push(3, baro(100));
        log.push(4, baro(50)); // a late sample fused at an earlier time but a later step
        log.push(3, baro(101));
        let mut at3 = log.at_step(3).map(|m| m.time().0);
        assert_eq!((at3.next(), at3.next(), at3.next()), (Some(100), Some(101), None));
        drop(at3);
        assert_eq!(log.at_step(4).count(), 1);
        assert!(log.complete_after(0));
        for k in 0..LOG_CAPACITY as u64 {
            log.push(10 + k, baro(k));
        }
        // The three oldest entries (steps 3, 4, 3) were overwritten.
        assert!(!log.complete_after(3));
        assert!(log.complete_after(4));
        assert_eq!(log.at_step(3).count(), 0);
        log.clear();
        assert!(log.complete_after(0));
    }
}
