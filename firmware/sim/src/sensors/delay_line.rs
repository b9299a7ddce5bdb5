//! A bounded delay queue: samples wait here until their delivery time.
//!
//! Capacity is fixed at construction (enough for `latency / period + 2` samples), so pushing never
//! allocates. If it ever fills, the oldest sample is dropped and counted.

use cyb_core::time::TimeUs;
use std::collections::VecDeque;

/// Items in delivery order, each released once its delivery time is reached.
#[derive(Clone, Debug)]
pub struct DelayLine<T> {
    queue: VecDeque<(TimeUs, T)>,
    capacity: usize,
    dropped: u64,
}

impl<T> DelayLine<T> {
    /// Room for the samples in flight with `latency_us` at one per `period_us`.
    pub fn for_latency(latency_us: u64, period_us: u64) -> Self {
        let in_flight = latency_us / period_us.max(1);
        let capacity = usize::try_from(in_flight).unwrap_or(usize::MAX).saturating_add(2).min(1 << 16);
        Self { queue: VecDeque::with_capacity(capacity), capacity, dropped: 0 }
    }

    /// Queues `item` for delivery at `deliver_at`. Delivery times must not decrease.
    pub fn push(&mut self, deliver_at: TimeUs, item: T) {
        if self.queue.len() >= self.capacity {
            self.queue.pop_front();
            self.dropped = self.dropped.saturating_add(1);
        }
        self.queue.push_back((deliver_at, item));
    }

    /// The oldest item whose delivery time is at or before `now`.
    pub fn pop_ready(&mut self, now: TimeUs) -> Option<T> {
        match self.queue.front() {
            Some((t, _)) if *t <= now => self.queue.pop_front().map(|(_, item)| item),
            _ => None,
        }
    }

    /// Items waiting.
    pub fn len(&self) -> usize {
        self.queue.len()
    }

    /// True when nothing waits.
    pub fn is_empty(&self) -> bool {
        self.queue.is_empty()
    }

    /// Items dropped because the queue was full.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn releases_in_order_after_the_delay_and_drops_the_oldest_when_full() {
        let mut d = DelayLine::for_latency(5000, 5000);
        assert_eq!(d.capacity, 3);
        d.push(TimeUs(10), 'a');
        d.push(TimeUs(20), 'b');
        assert_eq!(d.pop_ready(TimeUs(9)), None);
        assert_eq!(d.pop_ready(TimeUs(10)), Some('a'));
        assert_eq!(d.pop_ready(TimeUs(15)), None);
        d.push(TimeUs(30), 'c');
        d.push(TimeUs(40), 'd');
        d.push(TimeUs(50), 'e');
        assert_eq!(d.dropped(), 1);
        assert_eq!(d.pop_ready(TimeUs(100)), Some('c'));
    }
}
