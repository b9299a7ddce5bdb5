//! The time-ordered delivery queue of one direction.
//!
//! Copies leave in order of `(due, seq)`, where `seq` counts pushes: copies due at the same time
//! leave in the order they were queued, so an unimpaired link keeps its order exactly. The queue
//! holds at most `limit` copies; a push beyond that is refused and the caller counts it.

use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::time::Duration;

/// The queue was full; the copy was not queued.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct QueueFull;

/// A bounded min-queue of items keyed by due time, stable for equal due times.
#[derive(Debug)]
pub struct DeliveryQueue<T> {
    heap: BinaryHeap<Entry<T>>,
    next_seq: u64,
    limit: usize,
}

impl<T> DeliveryQueue<T> {
    /// An empty queue that holds at most `limit` items.
    pub fn new(limit: usize) -> Self {
        DeliveryQueue { heap: BinaryHeap::new(), next_seq: 0, limit }
    }

    /// Queues `item` for `due` (since the proxy started), unless the queue is full.
    pub fn try_push(&mut self, due: Duration, item: T) -> Result<(), QueueFull> {
        if self.heap.len() >= self.limit {
            return Err(QueueFull);
        }
        self.heap.push(Entry { due, seq: self.next_seq, item });
        self.next_seq = self.next_seq.wrapping_add(1);
        Ok(())
    }

    /// The earliest due time, if anything is queued.
    pub fn next_due(&self) -> Option<Duration> {
        self.heap.peek().map(|e| e.due)
    }

    /// Removes and returns the earliest item if it is due at `now`.
    pub fn pop_due(&mut self, now: Duration) -> Option<T> {
        if self.next_due()? > now {
            return None;
        }
        self.heap.pop().map(|e| e.item)
    }

    /// Number of queued items.
    pub fn len(&self) -> usize {
        self.heap.len()
    }

    /// Whether nothing is queued.
    pub fn is_empty(&self) -> bool {
        self.heap.is_empty()
    }
}

/// One queued item; ordered so that `BinaryHeap` (a max-heap) yields the smallest `(due, seq)`.
#[derive(Debug)]
struct Entry<T> {
    due: Duration,
    seq: u64,
    item: T,
}

impl<T> Entry<T> {
    fn key(&self) -> (Duration, u64) {
        (self.due, self.seq)
    }
}

impl<T> PartialEq for Entry<T> {
    fn eq(&self, other: &Self) -> bool {
        self.key() == other.key()
    }
}

impl<T> Eq for Entry<T> {}

impl<T> PartialOrd for Entry<T> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl<T> Ord for Entry<T> {
    fn cmp(&self, other: &Self) -> Ordering {
        other.key().cmp(&self.key())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ms(v: u64) -> Duration {
        Duration::from_millis(v)
    }

    #[test]
    fn items_leave_by_due_time_then_push_order() {
        let mut q = DeliveryQueue::new(10);
        for (due, item) in [(30, 'a'), (10, 'b'), (20, 'c'), (10, 'd'), (20, 'e')] {
            q.try_push(ms(due), item).unwrap();
        }
        let order: Vec<char> = std::iter::from_fn(|| q.pop_due(ms(100))).collect();
        assert_eq!(order, ['b', 'd', 'c', 'e', 'a']);
        assert!(q.is_empty());
    }

    #[test]
    fn nothing_leaves_before_it_is_due() {
        let mut q = DeliveryQueue::new(10);
        q.try_push(ms(20), 1).unwrap();
        q.try_push(ms(10), 2).unwrap();
        assert_eq!(q.next_due(), Some(ms(10)));
        assert_eq!(q.pop_due(ms(9)), None);
        assert_eq!(q.pop_due(ms(10)), Some(2));
        assert_eq!(q.pop_due(ms(19)), None);
        assert_eq!(q.len(), 1);
        assert_eq!(q.pop_due(ms(25)), Some(1));
        assert_eq!(q.next_due(), None);
    }

    #[test]
    fn a_full_queue_refuses_pushes() {
        let mut q = DeliveryQueue::new(2);
        assert_eq!(q.try_push(ms(1), ()), Ok(()));
        assert_eq!(q.try_push(ms(2), ()), Ok(()));
        assert_eq!(q.try_push(ms(3), ()), Err(QueueFull));
        assert_eq!(q.len(), 2);
    }
}
