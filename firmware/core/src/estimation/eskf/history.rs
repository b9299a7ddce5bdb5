//! The fixed-capacity history used for latency compensation.
//!
//! Steps are numbered from the initialisation (step 0). Step `s` is the filter state after the
//! predict input `u_s` (which moved it from `s − 1` to `s`) and after every update fused at `s`.
//!
//! - The **input ring** keeps the last [`INPUT_CAPACITY`] predict inputs `u_s`.
//! - The **checkpoint ring** keeps the full state `(x̂_s, P_s)` of every [`CHECKPOINT_STRIDE`]-th
//!   step (and step 0).
//!
//! A measurement taken at `t_m < now` is fused by restoring the newest checkpoint at or before
//! `t_m`, replaying the stored inputs up to `t_m`, updating there, and replaying the rest to now,
//! overwriting every checkpoint on the way. Propagation is deterministic, so the result equals
//! fusing the measurement at its own time in the first place.
//!
//! Guaranteed horizon: [`HISTORY_STEPS`] = 256 steps (256 ms at 1 kHz with no decimation). Memory:
//! `INPUT_CAPACITY · size_of::<PredictInput>()` ≈ 264 · 40 B ≈ 10.6 kB plus
//! `CHECKPOINT_CAPACITY · size_of::<Checkpoint>()` ≈ 34 · 1 kB ≈ 34 kB (the whole `Eskf`, with the measurement log, is ≈ 56 kB);
//! storing `P` with every step instead would cost ≈ 250 kB. The price is up to `CHECKPOINT_STRIDE − 1` extra predict steps
//! per delayed update.

use super::nominal::{Matrix15, NominalState};
use super::propagation::PredictInput;
use crate::time::TimeUs;

/// Steps a delayed measurement may always reach back.
pub const HISTORY_STEPS: usize = 256;
/// A full-state checkpoint every this many steps.
pub const CHECKPOINT_STRIDE: usize = 8;
/// Inputs kept: the horizon plus one checkpoint stride.
pub const INPUT_CAPACITY: usize = HISTORY_STEPS + CHECKPOINT_STRIDE;
/// Checkpoints kept: every stride-th step across the input ring, plus one.
pub const CHECKPOINT_CAPACITY: usize = INPUT_CAPACITY / CHECKPOINT_STRIDE + 1;

/// The full filter state at one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Checkpoint {
    /// The step.
    pub step: u64,
    /// Its time (the input's end time; the initialisation time for step 0).
    pub time: TimeUs,
    /// Nominal state.
    pub nominal: NominalState,
    /// Error-state covariance.
    pub covariance: Matrix15,
}

/// The rings (module docs).
#[derive(Clone, Debug)]
pub struct History {
    inputs: [PredictInput; INPUT_CAPACITY],
    checkpoints: [Checkpoint; CHECKPOINT_CAPACITY],
    newest_step: u64,
}

const fn stride() -> u64 {
    CHECKPOINT_STRIDE as u64
}

impl History {
    /// An empty history whose step 0 is `(time, nominal, covariance)`.
    pub fn new(time: TimeUs, nominal: NominalState, covariance: Matrix15) -> Self {
        let c = Checkpoint { step: u64::MAX, time, nominal, covariance };
        let mut h = Self {
            inputs: [PredictInput::EMPTY; INPUT_CAPACITY],
            checkpoints: [c; CHECKPOINT_CAPACITY],
            newest_step: 0,
        };
        h.reset(time, nominal, covariance);
        h
    }

    /// Forgets everything; step 0 becomes `(time, nominal, covariance)`.
    pub fn reset(&mut self, time: TimeUs, nominal: NominalState, covariance: Matrix15) {
        for c in self.checkpoints.iter_mut() {
            c.step = u64::MAX;
        }
        self.newest_step = 0;
        self.store_checkpoint(&Checkpoint { step: 0, time, nominal, covariance });
    }

    /// The current step.
    pub fn newest_step(&self) -> u64 {
        self.newest_step
    }

    /// Appends the input `u` that produced the new current state `(nominal, covariance)`.
    pub fn push(&mut self, u: &PredictInput, nominal: &NominalState, covariance: &Matrix15) {
        self.newest_step += 1;
        let s = self.newest_step;
        if let Some(slot) = self.inputs.get_mut((s % INPUT_CAPACITY as u64) as usize) {
            *slot = *u;
        }
        self.checkpoint_if_due(s, u.time, nominal, covariance);
    }

    /// Stores `(nominal, covariance)` as the checkpoint of step `s` when `s` is a checkpoint step.
    pub fn checkpoint_if_due(&mut self, s: u64, time: TimeUs, nominal: &NominalState, covariance: &Matrix15) {
        if s.is_multiple_of(stride()) {
            self.store_checkpoint(&Checkpoint { step: s, time, nominal: *nominal, covariance: *covariance });
        }
    }

    fn store_checkpoint(&mut self, c: &Checkpoint) {
        let slot = ((c.step / stride()) % CHECKPOINT_CAPACITY as u64) as usize;
        if let Some(dst) = self.checkpoints.get_mut(slot) {
            *dst = *c;
        }
    }

    /// The input of step `s` (`1 ≤ s ≤ newest`, within the ring).
    pub fn input(&self, s: u64) -> Option<&PredictInput> {
        let in_ring = s >= 1 && s <= self.newest_step && self.newest_step - s < INPUT_CAPACITY as u64;
        if !in_ring {
            return None;
        }
        self.inputs.get((s % INPUT_CAPACITY as u64) as usize)
    }

    /// The newest checkpoint at or before `time` from which every later input is still stored,
    /// or `None` when `time` is older than the history.
    pub fn checkpoint_before(&self, time: TimeUs) -> Option<&Checkpoint> {
        let mut s = self.newest_step - self.newest_step % stride();
        loop {
            let slot = ((s / stride()) % CHECKPOINT_CAPACITY as u64) as usize;
            let c = self.checkpoints.get(slot)?;
            // Replaying from `s` needs inputs s+1 ..= newest in the ring.
            let replayable = self.newest_step - s < INPUT_CAPACITY as u64;
            if c.step != s || !replayable {
                return None;
            }
            if c.time <= time {
                return Some(c);
            }
            s = s.checked_sub(stride())?;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(t: u64) -> PredictInput {
        PredictInput { time: TimeUs(t), dt_s: 0.001, ..PredictInput::EMPTY }
    }

    #[test]
    fn checkpoints_cover_the_horizon_and_no_more() {
        let x = NominalState::zero();
        let p = Matrix15::identity();
        let mut h = History::new(TimeUs(0), x, p);
        for s in 1..=1000u64 {
            h.push(&input(s * 1000), &x, &p);
        }
        // 256 steps back is always reachable.
        let t = TimeUs((1000 - HISTORY_STEPS as u64) * 1000);
        let c = h.checkpoint_before(t).map(|c| c.step);
        assert!(c.is_some_and(|s| s <= 1000 - HISTORY_STEPS as u64 && s % 8 == 0), "{c:?}");
        assert!(h.checkpoint_before(TimeUs(500_000)).is_none());
        assert!(h.input(1000 - INPUT_CAPACITY as u64).is_none());
        assert!(h.input(1000 - INPUT_CAPACITY as u64 + 1).is_some());
        assert_eq!(h.checkpoint_before(TimeUs(999_500)).map(|c| c.step), Some(992));
    }
}
