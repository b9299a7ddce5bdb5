//! The counters of one direction and their printed line.
//!
//! Every received datagram is counted once, and every copy it becomes ends in exactly one of
//! delivered, queue-full, undeliverable or still pending, so at any snapshot
//!
//! `received − dropped + duplicated = delivered + queue_full + undeliverable + pending`
//!
//! ([`DirectionCounters::is_balanced`]). Bit flips are counted apart: `corrupted` datagrams (or
//! stream chunks) not dropped that had at least one bit flipped, and the `bits_flipped` in them.

use super::bit_flip::Corruption;
use super::direction::Direction;
use super::impairment::Fate;

/// What happened to the datagrams of one direction so far.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DirectionCounters {
    /// Datagrams received from the sender.
    pub received: u64,
    /// Datagrams dropped by the impairment.
    pub dropped: u64,
    /// Datagrams given an extra copy.
    pub duplicated: u64,
    /// Datagrams held back by `reorder_ms`.
    pub reordered: u64,
    /// Copies handed to the kernel for the receiver.
    pub delivered: u64,
    /// Copies refused because the delivery queue was full.
    pub queue_full: u64,
    /// Copies that could not be sent: the send failed, or no vehicle address was known yet.
    pub undeliverable: u64,
    /// Copies still queued when the snapshot was taken.
    pub pending: u64,
    /// Datagrams (or chunks) not dropped with at least one bit flipped.
    pub corrupted: u64,
    /// Bits flipped in those.
    pub bits_flipped: u64,
}

impl DirectionCounters {
    /// Counts one received datagram, its bit flips and the decision taken for it.
    pub fn record(&mut self, fate: &Fate, corruption: Corruption) {
        self.received += 1;
        match *fate {
            Fate::Dropped => self.dropped += 1,
            Fate::Delivered { duplicate_due, held_back, .. } => {
                self.duplicated += u64::from(duplicate_due.is_some());
                self.reordered += u64::from(held_back);
                self.corrupted += u64::from(corruption.any());
                self.bits_flipped += u64::from(corruption.bits_flipped);
            }
        }
    }

    /// Whether every copy is accounted for (the invariant in the module docs).
    pub fn is_balanced(&self) -> bool {
        let copies = (self.received + self.duplicated).checked_sub(self.dropped);
        copies == Some(self.delivered + self.queue_full + self.undeliverable + self.pending)
    }

    /// The printed line, e.g. `cyb-lossy-proxy: vehicle->gcs received=10 dropped=2 duplicated=1
    /// reordered=0 delivered=9 queue_full=0 undeliverable=0 pending=0 corrupted=0 bits_flipped=0`
    /// (one line).
    pub fn line(&self, direction: Direction) -> String {
        format!(
            "cyb-lossy-proxy: {} received={} dropped={} duplicated={} reordered={} delivered={} queue_full={} \
             undeliverable={} pending={} corrupted={} bits_flipped={}",
            direction.label(),
            self.received,
            self.dropped,
            self.duplicated,
            self.reordered,
            self.delivered,
            self.queue_full,
            self.undeliverable,
            self.pending,
            self.corrupted,
            self.bits_flipped
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn the_line_lists_every_counter() {
        let c = DirectionCounters {
            received: 10,
            dropped: 2,
            duplicated: 1,
            reordered: 3,
            delivered: 8,
            queue_full: 0,
            undeliverable: 1,
            pending: 0,
            corrupted: 2,
            bits_flipped: 3,
        };
        assert_eq!(
            c.line(Direction::GcsToVehicle),
            "cyb-lossy-proxy: gcs->vehicle received=10 dropped=2 duplicated=1 reordered=3 delivered=8 \
             queue_full=0 undeliverable=1 pending=0 corrupted=2 bits_flipped=3"
        );
        assert!(c.is_balanced());
        assert!(!DirectionCounters { pending: 1, ..c }.is_balanced());
    }

    #[test]
    fn recording_counts_the_fate() {
        let mut c = DirectionCounters::default();
        let flipped = Corruption { bits_flipped: 2 };
        c.record(&Fate::Dropped, flipped);
        let due = Duration::from_millis(1);
        c.record(&Fate::Delivered { due, duplicate_due: Some(due), held_back: true }, flipped);
        c.record(&Fate::Delivered { due, duplicate_due: None, held_back: false }, Corruption::default());
        assert_eq!((c.received, c.dropped, c.duplicated, c.reordered), (3, 1, 1, 1));
        assert_eq!((c.corrupted, c.bits_flipped), (1, 2), "a dropped datagram's flips do not count");
        assert!(!c.is_balanced(), "three copies are not accounted for yet");
        c.pending = 3;
        assert!(c.is_balanced());
    }
}
