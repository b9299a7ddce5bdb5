//! A sensor channel: one sensor model behind its sample clock and its delay line.

use super::delay_line::DelayLine;
use super::timing::{SampleClock, SensorTiming};
use crate::truth::Truth;
use cyb_core::time::TimeUs;

/// A sensor model: turns the truth at a sample instant into a (noisy) sample.
pub trait SensorModel {
    /// The core type the sensor produces.
    type Sample: Copy;
    /// Measures `truth` (sampled at `truth.time`).
    fn measure(&mut self, truth: &Truth) -> Self::Sample;
}

/// A model sampled on its clock and delivered after its latency.
#[derive(Clone, Debug)]
pub struct SensorChannel<S: SensorModel> {
    model: S,
    enabled: bool,
    clock: SampleClock,
    latency_us: u64,
    delay: DelayLine<S::Sample>,
    sampled: u64,
}

impl<S: SensorModel> SensorChannel<S> {
    /// `model` with `timing`; `period_us` is the effective period (see [`SensorTiming::period_us`]).
    pub fn new(model: S, timing: &SensorTiming, period_us: u64) -> Self {
        let latency_us = timing.latency_us();
        Self {
            model,
            enabled: timing.enabled,
            clock: SampleClock::new(period_us),
            latency_us,
            delay: DelayLine::for_latency(latency_us, period_us),
            sampled: 0,
        }
    }

    /// Samples when due at `truth.time`.
    pub fn update(&mut self, truth: &Truth) {
        if self.enabled && self.clock.due(truth.time) {
            let sample = self.model.measure(truth);
            self.delay.push(TimeUs(truth.time.0.saturating_add(self.latency_us)), sample);
            self.sampled = self.sampled.saturating_add(1);
        }
    }

    /// The next sample delivered by `now`.
    pub fn pop_ready(&mut self, now: TimeUs) -> Option<S::Sample> {
        self.delay.pop_ready(now)
    }

    /// The model (for its state, e.g. biases).
    pub fn model(&self) -> &S {
        &self.model
    }

    /// Samples taken so far.
    pub fn sampled(&self) -> u64 {
        self.sampled
    }

    /// Samples lost to a full delay line.
    pub fn dropped(&self) -> u64 {
        self.delay.dropped()
    }
}
