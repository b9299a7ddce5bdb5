//! Seeded bit flips: each byte is corrupted with probability `p` (`--bit-flip P`).
//!
//! For every byte, in the order the direction received them, one uniform `u ∈ [0, 1)` is drawn;
//! if `u < p`, one more draw picks which of its 8 bits to invert. So exactly one bit of a
//! corrupted byte flips, the k-th received byte of a direction sees the same draws for a given
//! seed however the bytes were cut into datagrams or chunks, and `p = 0` never flips anything.
//! The bit error rate is `p / 8`; a frame of `n` bytes arrives intact with probability `(1 − p)^n`.
//!
//! The flips have their own RNG stream per direction (not the one of [`super::impairment`]'s five
//! draws), so turning them on does not change which datagrams are dropped, duplicated or delayed.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// The bit flips of one direction.
#[derive(Clone, Debug)]
pub struct BitFlips {
    p: f64,
    rng: Pcg64,
}

/// What [`BitFlips::corrupt`] did to one datagram or chunk.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Corruption {
    /// Bytes corrupted (one bit each).
    pub bits_flipped: u32,
}

impl Corruption {
    /// Whether anything was changed.
    pub fn any(&self) -> bool {
        self.bits_flipped > 0
    }
}

impl BitFlips {
    /// Flips with probability `p` per byte (already validated in `[0, 1]`), drawing from `rng`.
    pub fn new(p: f64, rng: Pcg64) -> Self {
        BitFlips { p, rng }
    }

    /// A flipper from a seed alone, for tests.
    pub fn seeded(p: f64, seed: u64) -> Self {
        BitFlips::new(p, Pcg64::seed_from_u64(seed))
    }

    /// Corrupts `bytes` in place (module docs) and says how many bits it flipped.
    pub fn corrupt(&mut self, bytes: &mut [u8]) -> Corruption {
        if self.p <= 0.0 {
            return Corruption::default();
        }
        let mut flipped = 0;
        for byte in bytes {
            let u: f64 = self.rng.random();
            if u < self.p {
                let bit: u32 = self.rng.random_range(0..8);
                *byte ^= 1 << bit;
                flipped += 1;
            }
        }
        Corruption { bits_flipped: flipped }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BYTES: usize = 200_000;

    #[test]
    fn the_flip_rate_matches_the_setting_and_one_bit_flips_per_corrupted_byte() {
        let p = 1e-2;
        let original: Vec<u8> = (0..BYTES).map(|i| (i * 37 % 251) as u8).collect();
        let mut data = original.clone();
        let c = BitFlips::seeded(p, 3).corrupt(&mut data);
        let changed: Vec<u32> = original.iter().zip(&data).map(|(a, b)| (a ^ b).count_ones()).collect();
        assert!(changed.iter().all(|&bits| bits <= 1), "one bit per corrupted byte");
        let corrupted = changed.iter().filter(|&&bits| bits == 1).count();
        assert_eq!(corrupted as u32, c.bits_flipped);
        // Binomial: mean 2000, standard deviation about 44.
        assert!((1_800..2_200).contains(&corrupted), "{corrupted}");
        let mut per_bit = [0_usize; 8];
        for (a, b) in original.iter().zip(&data) {
            if a != b {
                per_bit[(a ^ b).trailing_zeros() as usize] += 1;
            }
        }
        assert!(per_bit.iter().all(|&n| n > 150), "every bit position is hit: {per_bit:?}");
    }

    #[test]
    fn a_seed_reproduces_the_flips_however_the_bytes_are_cut() {
        let data = vec![0x55_u8; 10_000];
        let mut whole = data.clone();
        BitFlips::seeded(0.05, 11).corrupt(&mut whole);
        let mut pieces = data.clone();
        let mut flips = BitFlips::seeded(0.05, 11);
        for chunk in pieces.chunks_mut(7) {
            flips.corrupt(chunk);
        }
        assert_eq!(whole, pieces);
        let mut other = data.clone();
        BitFlips::seeded(0.05, 12).corrupt(&mut other);
        assert_ne!(whole, other, "another seed, other flips");
        assert_ne!(whole, data, "something flipped");
    }

    #[test]
    fn zero_never_flips_and_one_flips_every_byte() {
        let mut data = vec![0_u8; 1_000];
        assert!(!BitFlips::seeded(0.0, 1).corrupt(&mut data).any());
        assert!(data.iter().all(|&b| b == 0));
        let c = BitFlips::seeded(1.0, 1).corrupt(&mut data);
        assert_eq!(c.bits_flipped, 1_000);
        assert!(data.iter().all(|&b| b.count_ones() == 1));
    }
}
