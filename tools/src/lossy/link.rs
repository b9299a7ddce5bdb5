//! One impaired direction, shared by the thread that receives its datagrams and the thread that
//! delivers them.
//!
//! The receive side calls [`Link::accept`]: the datagram is timestamped, its [`Fate`] decided and
//! its copies queued, then the delivery side is woken. The delivery side ([`Link::run_delivery`])
//! sends every copy that is due, then sleeps on a condition variable until the earliest of the next
//! due time, a newly queued copy, or [`IDLE_WAIT`] (to notice a stop request). The wait is a futex
//! with a high-resolution timeout, so copies leave within well under a millisecond of their due
//! time and nothing spins while idle.
//!
//! [`Fate`]: super::impairment::Fate

use super::counters::DirectionCounters;
use super::impairment::Impairment;
use super::queue::DeliveryQueue;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Condvar, Mutex, MutexGuard, PoisonError};
use std::time::{Duration, Instant};

/// Most copies one direction holds at once; more are refused and counted as `queue_full`.
pub const MAX_QUEUED_COPIES: usize = 16_384;

/// Longest sleep of the delivery side between checks of the stop flag.
pub const IDLE_WAIT: Duration = Duration::from_millis(50);

/// The impaired queue of one direction.
#[derive(Debug)]
pub struct Link {
    state: Mutex<LinkState>,
    wake: Condvar,
}

#[derive(Debug)]
struct LinkState {
    impairment: Impairment,
    queue: DeliveryQueue<Vec<u8>>,
    counters: DirectionCounters,
}

impl Link {
    /// An empty link impaired by `impairment`.
    pub fn new(impairment: Impairment) -> Self {
        let state = LinkState {
            impairment,
            queue: DeliveryQueue::new(MAX_QUEUED_COPIES),
            counters: DirectionCounters::default(),
        };
        Link { state: Mutex::new(state), wake: Condvar::new() }
    }

    /// Flips bits of `datagram` (a datagram, or a chunk of a stream), received at `received_at`
    /// (since the proxy started), decides its fate and queues its copies.
    pub fn accept(&self, datagram: &[u8], received_at: Duration) {
        let mut bytes = datagram.to_vec();
        let mut state = self.lock();
        let corruption = state.impairment.corrupt(&mut bytes);
        let fate = state.impairment.decide(received_at);
        state.counters.record(&fate, corruption);
        let copies = fate.copies().count();
        for (k, due) in fate.copies().enumerate() {
            let copy = if k + 1 == copies { std::mem::take(&mut bytes) } else { bytes.clone() };
            if state.queue.try_push(due, copy).is_err() {
                state.counters.queue_full += 1;
            }
        }
        drop(state);
        self.wake.notify_one();
    }

    /// Delivers due copies through `send` (which returns whether the copy was handed to the
    /// kernel) until `stop` is set. Times are measured from `epoch`, the proxy's start.
    pub fn run_delivery(&self, epoch: Instant, stop: &AtomicBool, mut send: impl FnMut(&[u8]) -> bool) {
        let mut state = self.lock();
        while !stop.load(Ordering::Acquire) {
            let now = epoch.elapsed();
            while let Some(datagram) = state.queue.pop_due(now) {
                if send(&datagram) {
                    state.counters.delivered += 1;
                } else {
                    state.counters.undeliverable += 1;
                }
            }
            let wait = state.queue.next_due().map_or(IDLE_WAIT, |due| due.saturating_sub(now)).min(IDLE_WAIT);
            state = self.wake.wait_timeout(state, wait).unwrap_or_else(PoisonError::into_inner).0;
        }
    }

    /// Gives up the copies still queued (their connection closed), counting them undeliverable.
    pub fn discard_pending(&self) {
        let mut state = self.lock();
        while state.queue.pop_due(Duration::MAX).is_some() {
            state.counters.undeliverable += 1;
        }
    }

    /// Wakes the delivery side, e.g. after a stop request.
    pub fn wake(&self) {
        self.wake.notify_all();
    }

    /// The counters so far, with `pending` set to the copies still queued.
    pub fn snapshot(&self) -> DirectionCounters {
        let state = self.lock();
        DirectionCounters { pending: state.queue.len() as u64, ..state.counters }
    }

    /// The state; a thread that panicked while holding it cannot leave it inconsistent (every
    /// update is a single push, pop or increment), so a poisoned lock is used as is.
    fn lock(&self) -> MutexGuard<'_, LinkState> {
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

#[cfg(test)]
mod tests {
    use super::super::config::ImpairmentConfig;
    use super::super::direction::Direction;
    use super::*;
    use std::sync::Arc;
    use std::thread;

    fn link(config: ImpairmentConfig) -> Arc<Link> {
        Arc::new(Link::new(Impairment::new(&config, 1, Direction::VehicleToGcs).unwrap()))
    }

    /// Runs the delivery side of `link` for `run`, recording what it sends and when.
    fn deliver_for(link: &Arc<Link>, epoch: Instant, run: Duration) -> Vec<(Vec<u8>, Duration)> {
        let stop = Arc::new(AtomicBool::new(false));
        let worker = {
            let (link, stop) = (Arc::clone(link), Arc::clone(&stop));
            thread::spawn(move || {
                let mut sent = Vec::new();
                link.run_delivery(epoch, &stop, |d| {
                    sent.push((d.to_vec(), epoch.elapsed()));
                    true
                });
                sent
            })
        };
        thread::sleep(run);
        stop.store(true, Ordering::Release);
        link.wake();
        worker.join().unwrap()
    }

    #[test]
    fn copies_leave_at_their_due_time_unaltered() {
        let l = link(ImpairmentConfig { delay_ms: 30.0, ..ImpairmentConfig::NONE });
        let epoch = Instant::now();
        l.accept(b"first", epoch.elapsed());
        l.accept(b"second", epoch.elapsed());
        let sent = deliver_for(&l, epoch, Duration::from_millis(200));
        let payloads: Vec<&[u8]> = sent.iter().map(|(d, _)| d.as_slice()).collect();
        assert_eq!(payloads, [b"first".as_slice(), b"second".as_slice()]);
        for (_, at) in &sent {
            assert!(*at >= Duration::from_millis(30), "{at:?}");
        }
        let c = l.snapshot();
        assert_eq!((c.received, c.delivered, c.pending), (2, 2, 0));
        assert!(c.is_balanced());
    }

    #[test]
    fn bit_flips_alter_the_delivered_bytes_and_are_counted() {
        let l = link(ImpairmentConfig { bit_flip_p: 0.5, ..ImpairmentConfig::NONE });
        let epoch = Instant::now();
        let sent_bytes = vec![0_u8; 400];
        l.accept(&sent_bytes, epoch.elapsed());
        l.accept(&[], epoch.elapsed());
        let sent = deliver_for(&l, epoch, Duration::from_millis(100));
        assert_eq!(sent.len(), 2);
        let ones: u32 = sent[0].0.iter().map(|b| b.count_ones()).sum();
        let c = l.snapshot();
        assert_eq!((c.corrupted, c.bits_flipped), (1, u64::from(ones)), "{c:?}");
        assert!((150..250).contains(&ones), "about half the bytes flip one bit: {ones}");
        assert!(c.is_balanced());
    }

    #[test]
    fn discarded_copies_count_as_undeliverable() {
        let l = link(ImpairmentConfig { delay_ms: 60_000.0, ..ImpairmentConfig::NONE });
        l.accept(b"a", Duration::ZERO);
        l.accept(b"b", Duration::ZERO);
        l.discard_pending();
        let c = l.snapshot();
        assert_eq!((c.pending, c.undeliverable), (0, 2));
        assert!(c.is_balanced());
    }

    #[test]
    fn a_stop_leaves_late_copies_pending() {
        let l = link(ImpairmentConfig { delay_ms: 60_000.0, ..ImpairmentConfig::NONE });
        let epoch = Instant::now();
        l.accept(b"late", epoch.elapsed());
        assert!(deliver_for(&l, epoch, Duration::from_millis(20)).is_empty());
        let c = l.snapshot();
        assert_eq!((c.delivered, c.pending), (0, 1));
        assert!(c.is_balanced());
    }
}
