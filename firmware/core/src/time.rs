//! Time stamps: microseconds since boot.

use core::ops::{Add, Sub};

/// A time stamp in microseconds since boot. Monotonic; the board clock and the SITL clock both count
/// from zero at start-up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct TimeUs(pub u64);

/// A signed span of time in microseconds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct DurationUs(pub i64);

impl TimeUs {
    /// Boot.
    pub const ZERO: TimeUs = TimeUs(0);

    /// Seconds since boot, as `f64` (exact for any flight length).
    pub fn as_secs_f64(self) -> f64 {
        self.0 as f64 * 1e-6
    }

    /// From seconds since boot, rounded to the nearest microsecond; negative inputs clamp to zero.
    pub fn from_secs_f64(s: f64) -> TimeUs {
        if s.is_finite() && s > 0.0 { TimeUs((s * 1e6 + 0.5) as u64) } else { TimeUs(0) }
    }

    /// `self − earlier`, saturating at zero, in seconds.
    pub fn secs_since(self, earlier: TimeUs) -> f32 {
        self.0.saturating_sub(earlier.0) as f32 * 1e-6
    }
}

impl DurationUs {
    /// Seconds, as `f32`.
    pub fn as_secs_f32(self) -> f32 {
        self.0 as f32 * 1e-6
    }
    /// From a rate in hertz: the period, rounded to the nearest microsecond (at least 1 µs).
    pub fn from_rate_hz(rate_hz: f32) -> DurationUs {
        if rate_hz.is_finite() && rate_hz > 0.0 {
            let p = (1.0e6 / rate_hz + 0.5) as i64;
            DurationUs(p.max(1))
        } else {
            DurationUs(i64::MAX)
        }
    }
}

impl Add<DurationUs> for TimeUs {
    type Output = TimeUs;
    fn add(self, d: DurationUs) -> TimeUs {
        TimeUs(self.0.saturating_add_signed(d.0))
    }
}

impl Sub for TimeUs {
    type Output = DurationUs;
    fn sub(self, rhs: TimeUs) -> DurationUs {
        DurationUs(self.0 as i64 - rhs.0 as i64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn period_from_rate_rounds() {
        assert_eq!(DurationUs::from_rate_hz(1000.0), DurationUs(1000));
        assert_eq!(DurationUs::from_rate_hz(300.0), DurationUs(3333));
        assert_eq!(DurationUs::from_rate_hz(0.0), DurationUs(i64::MAX));
    }

    #[test]
    fn arithmetic_saturates() {
        assert_eq!(TimeUs(5) + DurationUs(-10), TimeUs(0));
        assert_eq!((TimeUs(3) - TimeUs(10)).0, -7);
        assert_eq!(TimeUs(3).secs_since(TimeUs(10)), 0.0);
    }
}
