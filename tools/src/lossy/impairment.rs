//! The seeded per-datagram decision: drop, duplicate, delay, reorder.
//!
//! [`Impairment::decide`] is pure apart from its RNG: given the time a datagram was received
//! (since the proxy started) it returns the [`Fate`] of that datagram, the due times of the 0, 1 or
//! 2 copies to deliver. Each call draws exactly five uniforms `u ∈ [0, 1)`, in this order, whatever
//! the settings, so the k-th datagram of a direction always sees the same draws for a given seed:
//!
//! | draw | decides |
//! |---|---|
//! | `u_drop` | dropped iff `u_drop < drop_p` (then nothing else applies) |
//! | `u_dup` | a second copy iff `u_dup < duplicate_p` |
//! | `u_reorder` | held back iff `u_reorder < reorder_p` |
//! | `u_jitter_1` | jitter of the first copy |
//! | `u_jitter_2` | jitter of the second copy |
//!
//! A copy is due at `t_rx + delay + jitter_ms · u_jitter + (held back ? reorder_ms : 0)`. The
//! hold-back applies to both copies of a held-back datagram. A probability of 0 never fires and 1
//! always does (`u < 1` always holds).
//!
//! [`Impairment::corrupt`] applies the direction's bit flips ([`super::bit_flip`]) from a third,
//! separate RNG stream, before the decision.

use super::bit_flip::{BitFlips, Corruption};
use super::config::{Allowed, ConfigError, ImpairmentConfig};
use super::direction::Direction;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::time::Duration;

/// What happens to one received datagram.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fate {
    /// Not delivered at all.
    Dropped,
    /// Delivered once, or twice if `duplicate_due` is set.
    Delivered {
        /// Due time of the first copy, since the proxy started.
        due: Duration,
        /// Due time of the extra copy, if the datagram is duplicated.
        duplicate_due: Option<Duration>,
        /// Whether the datagram was held back by `reorder_ms` so later ones can overtake it.
        held_back: bool,
    },
}

impl Fate {
    /// The due times of the copies to deliver (none, one or two), first copy first.
    pub fn copies(&self) -> impl Iterator<Item = Duration> + use<> {
        let times = match *self {
            Fate::Dropped => [None, None],
            Fate::Delivered { due, duplicate_due, .. } => [Some(due), duplicate_due],
        };
        times.into_iter().flatten()
    }
}

/// The impairment of one direction: its settings and its own seeded RNG stream.
#[derive(Clone, Debug)]
pub struct Impairment {
    drop_p: f64,
    duplicate_p: f64,
    reorder_p: f64,
    delay: Duration,
    hold_back: Duration,
    jitter_max_s: f64,
    rng: Pcg64,
    bit_flips: BitFlips,
}

impl Impairment {
    /// The impairment of `direction` for `seed`, after checking `config`.
    ///
    /// Both directions start from the same seed but get different PCG-64 states and stream
    /// numbers, so their decisions are independent and each is reproducible on its own; the bit
    /// flips of each direction have a stream of their own too.
    pub fn new(config: &ImpairmentConfig, seed: u64, direction: Direction) -> Result<Self, ConfigError> {
        config.validate()?;
        Ok(Impairment {
            drop_p: config.drop_p,
            duplicate_p: config.duplicate_p,
            reorder_p: config.reorder_p,
            delay: milliseconds("--delay-ms", config.delay_ms)?,
            hold_back: milliseconds("--reorder-ms", config.reorder_ms)?,
            jitter_max_s: config.jitter_ms * 1e-3,
            rng: direction_rng(seed, direction, Purpose::Fate),
            bit_flips: BitFlips::new(config.bit_flip_p, direction_rng(seed, direction, Purpose::BitFlips)),
        })
    }

    /// Flips bits of `bytes`, just received, in place ([`super::bit_flip`]).
    pub fn corrupt(&mut self, bytes: &mut [u8]) -> Corruption {
        self.bit_flips.corrupt(bytes)
    }

    /// The fate of a datagram received at `received_at` (since the proxy started).
    pub fn decide(&mut self, received_at: Duration) -> Fate {
        let u_drop: f64 = self.rng.random();
        let u_dup: f64 = self.rng.random();
        let u_reorder: f64 = self.rng.random();
        let u_jitter_1: f64 = self.rng.random();
        let u_jitter_2: f64 = self.rng.random();
        if u_drop < self.drop_p {
            return Fate::Dropped;
        }
        let held_back = u_reorder < self.reorder_p;
        let base = received_at.saturating_add(self.delay);
        let base = if held_back { base.saturating_add(self.hold_back) } else { base };
        let due = base.saturating_add(self.jitter(u_jitter_1));
        let duplicate_due = (u_dup < self.duplicate_p).then(|| base.saturating_add(self.jitter(u_jitter_2)));
        Fate::Delivered { due, duplicate_due, held_back }
    }

    /// The jitter for a uniform draw `u ∈ [0, 1)`: `jitter_ms · u`, in `[0, jitter_ms)`.
    fn jitter(&self, u: f64) -> Duration {
        // Cannot fail: `jitter_max_s` is validated finite in [0, 3600] and `u` is in [0, 1).
        Duration::try_from_secs_f64(self.jitter_max_s * u).unwrap_or(Duration::ZERO)
    }
}

/// A validated millisecond setting as a `Duration`.
fn milliseconds(flag: &'static str, ms: f64) -> Result<Duration, ConfigError> {
    let ms = Allowed::Milliseconds.check(flag, ms)?;
    Duration::try_from_secs_f64(ms * 1e-3).map_err(|_| ConfigError {
        flag,
        value: ms,
        allowed: Allowed::Milliseconds,
    })
}

/// What an RNG stream decides.
#[derive(Clone, Copy, Debug)]
enum Purpose {
    /// The five draws per datagram.
    Fate,
    /// The bit flips.
    BitFlips,
}

/// An RNG of one direction: a seeder PCG-64 from `seed` draws one 128-bit state per direction and
/// purpose (fates first, then bit flips), and `2 · purpose + direction` is its PCG stream number.
fn direction_rng(seed: u64, direction: Direction, purpose: Purpose) -> Pcg64 {
    let mut seeder = Pcg64::seed_from_u64(seed);
    let states: [u128; 4] = [seeder.random(), seeder.random(), seeder.random(), seeder.random()];
    let slot = 2 * purpose as usize + direction.index();
    Pcg64::new(states[slot], slot as u128)
}

#[cfg(test)]
mod tests {
    use super::super::queue::DeliveryQueue;
    use super::*;

    const PACKETS: usize = 20_000;

    fn config(drop_p: f64, duplicate_p: f64, reorder_p: f64) -> ImpairmentConfig {
        ImpairmentConfig { drop_p, duplicate_p, reorder_p, ..ImpairmentConfig::NONE }
    }

    fn impairment(config: &ImpairmentConfig, seed: u64) -> Impairment {
        Impairment::new(config, seed, Direction::VehicleToGcs).unwrap()
    }

    /// Packet `i` arrives at `i` ms.
    fn arrival(i: usize) -> Duration {
        Duration::from_millis(i as u64)
    }

    fn fates(imp: &mut Impairment, n: usize) -> Vec<Fate> {
        (0..n).map(|i| imp.decide(arrival(i))).collect()
    }

    /// Sends `n` packets, one per ms, through the decision and a delivery queue; returns the
    /// packet numbers in delivery order and their due times.
    fn deliver(imp: &mut Impairment, n: usize) -> Vec<(usize, Duration)> {
        let mut queue = DeliveryQueue::new(2 * n);
        for i in 0..n {
            for due in imp.decide(arrival(i)).copies() {
                queue.try_push(due, (i, due)).unwrap();
            }
        }
        std::iter::from_fn(|| queue.pop_due(Duration::MAX)).collect()
    }

    /// Number of deliveries that come after a delivery of a later packet.
    fn overtaken(order: &[(usize, Duration)]) -> usize {
        let mut latest = None;
        let mut count = 0;
        for &(i, _) in order {
            match latest {
                Some(l) if i < l => count += 1,
                _ => latest = Some(i),
            }
        }
        count
    }

    #[test]
    fn a_fixed_seed_reproduces_every_decision() {
        let c = ImpairmentConfig { delay_ms: 5.0, jitter_ms: 3.0, ..config(0.3, 0.2, 0.1) };
        let a = fates(&mut impairment(&c, 42), 2_000);
        assert_eq!(a, fates(&mut impairment(&c, 42), 2_000));
        assert_ne!(a, fates(&mut impairment(&c, 43), 2_000), "another seed, other decisions");
        let mut back = Impairment::new(&c, 42, Direction::GcsToVehicle).unwrap();
        assert_ne!(a, fates(&mut back, 2_000), "the two directions have separate streams");
    }

    #[test]
    fn changing_one_probability_does_not_shift_the_other_draws() {
        let lossless = ImpairmentConfig { jitter_ms: 10.0, ..config(0.0, 0.0, 0.0) };
        let lossy = ImpairmentConfig { drop_p: 0.5, ..lossless };
        let all = fates(&mut impairment(&lossless, 7), 1_000);
        let some = fates(&mut impairment(&lossy, 7), 1_000);
        let mut survivors = 0;
        for (a, b) in all.iter().zip(&some) {
            if *b != Fate::Dropped {
                assert_eq!(a, b);
                survivors += 1;
            }
        }
        assert!(survivors > 300 && survivors < 700, "{survivors}");
    }

    #[test]
    fn bit_flips_do_not_shift_the_fate_draws() {
        let clean = ImpairmentConfig { jitter_ms: 5.0, ..config(0.3, 0.1, 0.1) };
        let noisy = ImpairmentConfig { bit_flip_p: 0.2, ..clean };
        let (mut a, mut b) = (impairment(&clean, 4), impairment(&noisy, 4));
        let mut flipped = 0;
        for i in 0..2_000 {
            let mut bytes = [0_u8; 32];
            assert!(!a.corrupt(&mut bytes).any());
            flipped += b.corrupt(&mut bytes).bits_flipped;
            assert_eq!(a.decide(arrival(i)), b.decide(arrival(i)));
        }
        // 64 000 bytes at 0.2: mean 12 800.
        assert!((12_000..13_600).contains(&flipped), "{flipped}");
    }

    #[test]
    fn drop_duplicate_and_reorder_fractions_match_the_settings() {
        let (drop_p, duplicate_p, reorder_p) = (0.3, 0.2, 0.1);
        let all = fates(&mut impairment(&config(drop_p, duplicate_p, reorder_p), 1), PACKETS);
        let dropped = all.iter().filter(|f| **f == Fate::Dropped).count();
        let kept: Vec<&Fate> = all.iter().filter(|f| **f != Fate::Dropped).collect();
        let duplicated = kept.iter().filter(|f| f.copies().count() == 2).count();
        let held = kept.iter().filter(|f| matches!(f, Fate::Delivered { held_back: true, .. })).count();
        // One binomial standard deviation is at most sqrt(0.25 / 14 000) ≈ 0.0042 here.
        let tolerance = 0.02;
        let fraction = |k: usize, n: usize| k as f64 / n as f64;
        assert!((fraction(dropped, PACKETS) - drop_p).abs() < tolerance, "{dropped}");
        assert!((fraction(duplicated, kept.len()) - duplicate_p).abs() < tolerance, "{duplicated}");
        assert!((fraction(held, kept.len()) - reorder_p).abs() < tolerance, "{held}");
    }

    #[test]
    fn certain_probabilities_always_fire() {
        let all = fates(&mut impairment(&config(1.0, 0.0, 0.0), 3), 1_000);
        assert!(all.iter().all(|f| *f == Fate::Dropped));
        let all = fates(&mut impairment(&config(0.0, 1.0, 1.0), 3), 1_000);
        assert!(all.iter().all(|f| f.copies().count() == 2));
        assert!(all.iter().all(|f| matches!(f, Fate::Delivered { held_back: true, .. })));
    }

    #[test]
    fn reordering_lets_later_packets_overtake() {
        let c = ImpairmentConfig { delay_ms: 5.0, reorder_ms: 20.0, ..config(0.0, 0.0, 0.1) };
        let order = deliver(&mut impairment(&c, 9), PACKETS);
        assert_eq!(order.len(), PACKETS);
        let overtaken = overtaken(&order);
        // About 10 % of packets are held back by 20 ms while a packet arrives every ms.
        assert!(overtaken > PACKETS / 20 && overtaken < PACKETS / 5, "{overtaken}");
    }

    #[test]
    fn without_reorder_or_jitter_the_order_is_kept() {
        let c = ImpairmentConfig { delay_ms: 5.0, ..config(0.2, 0.3, 0.0) };
        let order = deliver(&mut impairment(&c, 9), PACKETS);
        assert_eq!(overtaken(&order), 0);
        for (i, due) in order {
            assert_eq!(due, arrival(i) + Duration::from_millis(5));
        }
    }

    #[test]
    fn jitter_stays_within_its_bound() {
        let c = ImpairmentConfig { delay_ms: 10.0, jitter_ms: 4.0, ..config(0.0, 0.5, 0.0) };
        let mut imp = impairment(&c, 5);
        let mut widest = Duration::ZERO;
        for i in 0..PACKETS {
            for due in imp.decide(arrival(i)).copies() {
                let extra = due - arrival(i) - Duration::from_millis(10);
                assert!(extra < Duration::from_millis(4), "{extra:?}");
                widest = widest.max(extra);
            }
        }
        assert!(widest > Duration::from_micros(3_900), "the jitter spans its range: {widest:?}");
    }

    #[test]
    fn no_impairment_delivers_every_packet_once_in_order_on_time() {
        let order = deliver(&mut impairment(&ImpairmentConfig::NONE, 1), PACKETS);
        assert_eq!(order.len(), PACKETS);
        for (k, (i, due)) in order.into_iter().enumerate() {
            assert_eq!(i, k);
            assert_eq!(due, arrival(i));
        }
    }

    #[test]
    fn bad_settings_are_refused() {
        let e = Impairment::new(&config(0.0, -0.5, 0.0), 1, Direction::VehicleToGcs).unwrap_err();
        assert_eq!(e.flag, "--duplicate");
        let c = ImpairmentConfig { reorder_ms: f64::INFINITY, ..ImpairmentConfig::NONE };
        assert_eq!(Impairment::new(&c, 1, Direction::GcsToVehicle).unwrap_err().flag, "--reorder-ms");
    }
}
