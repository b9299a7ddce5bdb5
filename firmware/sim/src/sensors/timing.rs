//! When a sensor samples: its rate, its latency, and the clock that turns them into sample instants.
//!
//! Samples are taken at physics-step instants. A sensor of period `P` samples at the first step at or
//! after each `k·P` (k = 1, 2, …), so its mean rate is exact even when `P` is not a multiple of the
//! physics step `h`; a period shorter than `h` is raised to `h` (at most one sample per step).

use crate::config::ConfigError;
use cyb_core::time::TimeUs;

/// Rate and latency of one sensor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorTiming {
    /// When false the sensor produces nothing.
    pub enabled: bool,
    /// Sample rate [Hz].
    pub rate_hz: f64,
    /// Delay from sampling to delivery [s].
    pub latency_s: f64,
}

impl SensorTiming {
    /// An enabled sensor at `rate_hz` with `latency_s`.
    pub const fn new(rate_hz: f64, latency_s: f64) -> Self {
        Self { enabled: true, rate_hz, latency_s }
    }

    /// The same timing, disabled.
    pub const fn disabled(self) -> Self {
        Self { enabled: false, ..self }
    }

    /// Checks rate and latency of an enabled sensor called `name`.
    pub fn validate(&self, name: &'static str) -> Result<(), ConfigError> {
        let ok = self.rate_hz.is_finite()
            && self.rate_hz > 0.0
            && self.latency_s.is_finite()
            && self.latency_s >= 0.0
            && self.latency_s < 3600.0;
        if self.enabled && !ok { Err(ConfigError::SensorTiming(name)) } else { Ok(()) }
    }

    /// Sample period [µs], at least the physics step.
    pub fn period_us(&self, physics_period_us: u64) -> u64 {
        let p = if self.rate_hz > 0.0 { (1.0e6 / self.rate_hz).round() } else { f64::MAX };
        (p.min(u64::MAX as f64) as u64).max(physics_period_us).max(1)
    }

    /// Latency [µs].
    pub fn latency_us(&self) -> u64 {
        (self.latency_s.max(0.0) * 1.0e6).round() as u64
    }
}

/// The sample instants of one sensor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SampleClock {
    period_us: u64,
    next_us: u64,
}

impl SampleClock {
    /// First sample at `period_us`, then every `period_us`.
    pub fn new(period_us: u64) -> Self {
        Self { period_us, next_us: period_us }
    }

    /// Sample period [µs].
    pub fn period_us(&self) -> u64 {
        self.period_us
    }

    /// True (and the clock advances) when a sample is due at `now`.
    pub fn due(&mut self, now: TimeUs) -> bool {
        if now.0 < self.next_us {
            return false;
        }
        self.next_us = self.next_us.saturating_add(self.period_us);
        if self.next_us <= now.0 {
            // Fell behind by more than a period: resynchronise instead of bursting.
            self.next_us = now.0.saturating_add(self.period_us);
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_300_hz_sensor_on_a_1_khz_step_keeps_its_mean_rate() {
        let mut c = SampleClock::new(SensorTiming::new(300.0, 0.0).period_us(1000));
        let n = (1..=3000u64).filter(|k| c.due(TimeUs(k * 1000))).count();
        assert_eq!(n, 900);
    }

    #[test]
    fn faster_than_physics_is_one_sample_per_step() {
        assert_eq!(SensorTiming::new(4000.0, 0.0).period_us(1000), 1000);
        let mut c = SampleClock::new(1000);
        assert!((1..=10u64).all(|k| c.due(TimeUs(k * 1000))));
    }
}
