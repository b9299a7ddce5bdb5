//! The sender's signing timestamp.
//!
//! Invariant: every timestamp [`SigningClock::next`] hands out is greater than every one before it
//! and than any the clock has [`SigningClock::observe`]d, so a peer's per-stream rule never sees
//! our stream go backwards, even when the host's time source steps back.

use super::TIMESTAMP_MAX;

/// A monotonic signing clock [10 µs since 2015-01-01].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SigningClock {
    last_10us: u64,
}

impl SigningClock {
    /// A clock that starts at `t_10us` (e.g. a stored timestamp).
    pub const fn starting_at(t_10us: u64) -> Self {
        Self { last_10us: t_10us }
    }

    /// Moves the clock forward to `t_10us` if that is later (a time source, or an accepted
    /// timestamp of a peer, as the spec asks); never back.
    pub fn observe(&mut self, t_10us: u64) {
        self.last_10us = self.last_10us.max(t_10us.min(TIMESTAMP_MAX));
    }

    /// The clock now (the latest time seen or handed out).
    pub const fn now(&self) -> u64 {
        self.last_10us
    }

    /// The timestamp for the next signed frame at host time `t_10us`: the later of `t_10us` and
    /// one more than the last.
    pub fn next(&mut self, t_10us: u64) -> u64 {
        self.last_10us = t_10us.max(self.last_10us.saturating_add(1)).min(TIMESTAMP_MAX);
        self.last_10us
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timestamps_strictly_increase_even_when_the_source_steps_back() {
        let mut c = SigningClock::starting_at(100);
        assert_eq!(c.next(50), 101);
        assert_eq!(c.next(50), 102);
        assert_eq!(c.next(1_000), 1_000);
        c.observe(2_000);
        assert_eq!(c.next(1_500), 2_001);
        c.observe(10);
        assert_eq!(c.now(), 2_001);
    }
}
