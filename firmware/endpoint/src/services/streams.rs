//! Telemetry streams: which message goes out how often (`SET_MESSAGE_INTERVAL`,
//! `GET_MESSAGE_INTERVAL`), and which are due.

use cyb_core::time::TimeUs;

/// One stream: a message id, its interval (0 = off) and its next deadline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stream {
    /// MAVLink message id.
    pub message_id: u32,
    /// Interval [µs]; 0 when the stream is off.
    pub interval_us: u64,
    /// Default interval [µs] (0 = off by default), restored by an interval of 0 on the wire.
    pub default_us: u64,
    next_due_us: u64,
}

/// Capacity of the table.
pub const MAX_STREAMS: usize = 16;

/// Why an interval was not set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IntervalRefused {
    /// The message is not one this vehicle streams.
    Unsupported,
    /// The interval is below the fastest this vehicle streams (1 ms) and not a special value.
    TooFast,
    /// The interval is above [`MAX_INTERVAL_US`] (or not finite).
    TooSlow,
}

/// Longest interval accepted [µs] (100 s); to stop a stream, send −1.
pub const MAX_INTERVAL_US: f32 = 1e8;

/// The stream table.
#[derive(Clone, Debug)]
pub struct Streams {
    streams: heapless::Vec<Stream, MAX_STREAMS>,
}

impl Streams {
    /// The table with each `(message id, default interval µs)`; entries past [`MAX_STREAMS`] are
    /// ignored (the endpoint's own table has 14).
    pub fn new(defaults: &[(u32, u64)]) -> Self {
        let mut streams = heapless::Vec::new();
        for &(message_id, default_us) in defaults {
            let _ = streams.push(Stream { message_id, interval_us: default_us, default_us, next_due_us: 0 });
        }
        Self { streams }
    }

    /// The interval of `message_id` [µs] (0 = off), or `None` when it is not a stream.
    pub fn interval_us(&self, message_id: u32) -> Option<u64> {
        self.streams.iter().find(|s| s.message_id == message_id).map(|s| s.interval_us)
    }

    /// Applies a `SET_MESSAGE_INTERVAL` value: −1 stops the stream, 0 restores its default, a
    /// positive value is the interval in µs.
    pub fn set_interval(
        &mut self,
        now: TimeUs,
        message_id: u32,
        interval_us: f32,
    ) -> Result<(), IntervalRefused> {
        let s = self
            .streams
            .iter_mut()
            .find(|s| s.message_id == message_id)
            .ok_or(IntervalRefused::Unsupported)?;
        let value = if interval_us < -0.5 {
            0
        } else if interval_us < 0.5 {
            s.default_us
        } else if interval_us.is_nan() || interval_us > MAX_INTERVAL_US {
            return Err(IntervalRefused::TooSlow);
        } else if interval_us < 1000.0 {
            return Err(IntervalRefused::TooFast);
        } else {
            interval_us as u64
        };
        s.interval_us = value;
        s.next_due_us = now.0;
        Ok(())
    }

    /// Calls `emit` for every stream due at `now` and schedules its next deadline. A stream that
    /// fell more than one interval behind restarts from `now` (no burst).
    pub fn due(&mut self, now: TimeUs, mut emit: impl FnMut(u32)) {
        for s in self.streams.iter_mut() {
            if s.interval_us == 0 || now.0 < s.next_due_us {
                continue;
            }
            emit(s.message_id);
            let next = s.next_due_us.saturating_add(s.interval_us);
            s.next_due_us = if next <= now.0 { now.0 + s.interval_us } else { next };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stream_runs_at_its_interval_and_can_be_changed_stopped_and_restored() {
        let mut s = Streams::new(&[(30, 20_000), (0, 1_000_000)]);
        let count = |s: &mut Streams, from: u64, to: u64| {
            let mut n = 0;
            for t in (from..to).step_by(1000) {
                s.due(TimeUs(t), |id| n += u32::from(id == 30));
            }
            n
        };
        assert_eq!(count(&mut s, 0, 1_000_000), 50);
        s.set_interval(TimeUs(1_000_000), 30, 10_000.0).unwrap();
        assert_eq!(count(&mut s, 1_000_000, 2_000_000), 100);
        s.set_interval(TimeUs(2_000_000), 30, -1.0).unwrap();
        assert_eq!(count(&mut s, 2_000_000, 3_000_000), 0);
        assert_eq!(s.interval_us(30), Some(0));
        s.set_interval(TimeUs(3_000_000), 30, 0.0).unwrap();
        assert_eq!(s.interval_us(30), Some(20_000));
        assert_eq!(s.set_interval(TimeUs(0), 99, 1e5), Err(IntervalRefused::Unsupported));
        assert_eq!(s.set_interval(TimeUs(0), 30, 10.0), Err(IntervalRefused::TooFast));
        assert_eq!(s.set_interval(TimeUs(0), 30, 1e20), Err(IntervalRefused::TooSlow));
        assert_eq!(s.set_interval(TimeUs(0), 30, f32::NAN), Err(IntervalRefused::TooSlow));
    }

    #[test]
    fn a_late_caller_gets_no_burst() {
        let mut s = Streams::new(&[(30, 10_000)]);
        let mut n = 0;
        s.due(TimeUs(0), |_| n += 1);
        s.due(TimeUs(500_000), |_| n += 1);
        s.due(TimeUs(505_000), |_| n += 1);
        assert_eq!(n, 2);
    }
}
