//! The log of fused measurements that latency compensation replays.
//!
//! Rolling the filter back to a checkpoint to fuse a late measurement must not forget the
//! measurements fused *after* that checkpoint (MoCap fixes a few ms apart, barometer and
//! magnetometer samples). Every measurement fused while compensation is on is logged here with its
//! sample time and replayed at its own step. A logged measurement belongs to the newest step whose
//! time is at or before its sample time (the step it was fused at).
//!
//! Capacity [`LOG_CAPACITY`] covers the 256 ms history at 200 Hz MoCap plus 50 Hz baro and
//! magnetometer and 10 Hz GNSS (≈ 51 + 13 + 13 + 3) with margin; the oldest entry is overwritten.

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

/// The ring of logged measurements (module docs).
#[derive(Clone, Debug)]
pub struct MeasurementLog {
    entries: [Option<Measurement>; LOG_CAPACITY],
    next: usize,
}

impl Default for MeasurementLog {
    fn default() -> Self {
        Self { entries: [None; LOG_CAPACITY], next: 0 }
    }
}

impl MeasurementLog {
    /// Forgets everything.
    pub fn clear(&mut self) {
        self.entries = [None; LOG_CAPACITY];
        self.next = 0;
    }

    /// Logs `m`, overwriting the oldest entry when full.
    pub fn push(&mut self, m: Measurement) {
        if let Some(slot) = self.entries.get_mut(self.next) {
            *slot = Some(m);
        }
        self.next = (self.next + 1) % LOG_CAPACITY;
    }

    /// The logged measurements with `from ≤ time < until` (`until = None`: no upper bound), oldest
    /// first, in logging order (which is arrival order for equal times).
    pub fn in_window(&self, from: TimeUs, until: Option<TimeUs>) -> impl Iterator<Item = &Measurement> {
        let n = LOG_CAPACITY;
        (0..n).filter_map(move |k| self.entries.get((self.next + k) % n)?.as_ref()).filter(move |m| {
            let t = m.time();
            t >= from && until.is_none_or(|u| t < u)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn baro(t: u64) -> Measurement {
        Measurement::Baro(BaroSample { time: TimeUs(t), altitude_m: t as f32 })
    }

    #[test]
    fn window_is_half_open_and_the_ring_forgets_the_oldest() {
        let mut log = MeasurementLog::default();
        for t in 0..(LOG_CAPACITY as u64 + 10) {
            log.push(baro(t));
        }
        let mut times = log.in_window(TimeUs(0), Some(TimeUs(15))).map(|m| m.time().0);
        for want in 10..15 {
            assert_eq!(times.next(), Some(want));
        }
        assert_eq!(times.next(), None);
        drop(times);
        assert_eq!(log.in_window(TimeUs(130), None).count(), 8);
        log.clear();
        assert_eq!(log.in_window(TimeUs(0), None).count(), 0);
    }
}
