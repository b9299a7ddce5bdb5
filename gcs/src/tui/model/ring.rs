//! A bounded history: the newest `capacity` items, oldest first.
//!
//! Telemetry arrives for as long as the link is up, so every history of the TUI is one of these:
//! memory is fixed by the capacity, not by the length of the session. A push past the capacity
//! drops the oldest item and counts it, so a panel can say how much it no longer shows.

use std::collections::VecDeque;

/// Items preallocated at construction, at most (the rest grow on demand, up to the capacity).
const PREALLOCATED: usize = 1024;

/// The newest `capacity` items pushed (module docs).
///
/// Invariant: `len() <= capacity()`, and `capacity() >= 1`.
#[derive(Clone, Debug)]
pub struct Ring<T> {
    items: VecDeque<T>,
    capacity: usize,
    dropped: u64,
}

impl<T> Ring<T> {
    /// An empty history of at most `capacity` items.
    ///
    /// # Panics
    /// When `capacity` is 0: a history that holds nothing is a mistake of the caller.
    pub fn with_capacity(capacity: usize) -> Self {
        assert!(capacity > 0, "a ring needs room for one item at least");
        Self { items: VecDeque::with_capacity(capacity.min(PREALLOCATED)), capacity, dropped: 0 }
    }

    /// Adds `item` as the newest; once full, drops the oldest and returns it.
    pub fn push(&mut self, item: T) -> Option<T> {
        let evicted = if self.items.len() == self.capacity {
            self.dropped += 1;
            self.items.pop_front()
        } else {
            None
        };
        self.items.push_back(item);
        evicted
    }

    /// Items held.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// Whether nothing is held.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// The most items held at once.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Items dropped to make room since construction (or the last [`Ring::clear`]).
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    /// The newest item.
    pub fn last(&self) -> Option<&T> {
        self.items.back()
    }

    /// Every item, oldest first.
    pub fn iter(&self) -> impl DoubleEndedIterator<Item = &T> + ExactSizeIterator {
        self.items.iter()
    }

    /// The newest `n` items (fewer when fewer are held), oldest first.
    pub fn newest(&self, n: usize) -> impl DoubleEndedIterator<Item = &T> + ExactSizeIterator {
        self.items.range(self.items.len().saturating_sub(n)..)
    }

    /// The item `i` places from the oldest.
    pub fn get(&self, i: usize) -> Option<&T> {
        self.items.get(i)
    }

    /// Forgets every item and the drop count.
    pub fn clear(&mut self) {
        self.items.clear();
        self.dropped = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_full_ring_drops_the_oldest_and_counts_it() {
        let mut r = Ring::with_capacity(3);
        assert_eq!((r.push(1), r.push(2), r.push(3)), (None, None, None));
        assert_eq!(r.push(4), Some(1));
        assert_eq!(r.iter().copied().collect::<Vec<_>>(), [2, 3, 4]);
        assert_eq!((r.len(), r.capacity(), r.dropped(), r.last()), (3, 3, 1, Some(&4)));
        assert_eq!(r.newest(2).copied().collect::<Vec<_>>(), [3, 4]);
        assert_eq!(r.newest(10).count(), 3);
        r.clear();
        assert!(r.is_empty() && r.dropped() == 0);
    }

    #[test]
    #[should_panic(expected = "room for one item")]
    fn a_ring_of_nothing_is_refused() {
        let _ = Ring::<u8>::with_capacity(0);
    }
}
