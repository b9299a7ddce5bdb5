//! Seeded noise streams: one master seed, one independent PCG stream per noise source.
//!
//! Stream `k` of seed `s` is a [`Pcg64`] whose state is `splitmix64(s ⊕ k·φ)` widened to 128 bits and
//! whose increment selects PCG stream `k`. Both the state and the stream differ between sources, so
//! no two sources share a sequence, and adding a source never shifts the others' draws. The same seed
//! gives a bit-identical run.

use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64;

/// Every consumer of random numbers, each with its own stream.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoiseSource {
    /// Wind gusts.
    Wind,
    /// IMU white noise and bias walks.
    Imu,
    /// Barometer noise and drift.
    Baro,
    /// Magnetometer noise.
    Mag,
    /// eRPM telemetry noise.
    Erpm,
    /// Motion-capture pose noise.
    MoCap,
    /// GNSS position and velocity noise.
    Gnss,
    /// Noise the SITL adds to the true state for the diagnostic `truth` estimator.
    TruthEstimate,
}

impl NoiseSource {
    fn stream_id(self) -> u64 {
        match self {
            NoiseSource::Wind => 1,
            NoiseSource::Imu => 2,
            NoiseSource::Baro => 3,
            NoiseSource::Mag => 4,
            NoiseSource::Erpm => 5,
            NoiseSource::MoCap => 6,
            NoiseSource::Gnss => 7,
            NoiseSource::TruthEstimate => 8,
        }
    }
}

/// SplitMix64 finaliser: a bijective 64-bit mixer.
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A Gaussian noise generator for one source.
#[derive(Clone, Debug)]
pub struct NoiseStream {
    rng: Pcg64,
}

impl NoiseStream {
    /// The stream of `source` under `master_seed`.
    pub fn new(master_seed: u64, source: NoiseSource) -> Self {
        let k = source.stream_id();
        let lo = splitmix64(master_seed ^ k.wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let hi = splitmix64(lo ^ 0xD1B5_4A32_D192_ED03);
        let state = (u128::from(hi) << 64) | u128::from(lo);
        Self { rng: Pcg64::new(state, u128::from(k)) }
    }

    /// One draw of `N(0, σ²)`; `σ = 0` costs nothing and returns 0.
    pub fn gaussian(&mut self, std: f64) -> f64 {
        if std == 0.0 {
            return 0.0;
        }
        let n: f64 = StandardNormal.sample(&mut self.rng);
        n * std
    }

    /// Three independent draws of `N(0, σ_i²)`.
    pub fn gaussian3(&mut self, std: &nalgebra::Vector3<f64>) -> nalgebra::Vector3<f64> {
        nalgebra::Vector3::new(self.gaussian(std.x), self.gaussian(std.y), self.gaussian(std.z))
    }

    /// Three independent draws of `N(0, σ²)`.
    pub fn gaussian3_iso(&mut self, std: f64) -> nalgebra::Vector3<f64> {
        nalgebra::Vector3::new(self.gaussian(std), self.gaussian(std), self.gaussian(std))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let mut a = NoiseStream::new(7, NoiseSource::Imu);
        let mut b = NoiseStream::new(7, NoiseSource::Imu);
        let mut c = NoiseStream::new(7, NoiseSource::Baro);
        let mut d = NoiseStream::new(8, NoiseSource::Imu);
        let xa: Vec<f64> = (0..8).map(|_| a.gaussian(1.0)).collect();
        let xb: Vec<f64> = (0..8).map(|_| b.gaussian(1.0)).collect();
        let xc: Vec<f64> = (0..8).map(|_| c.gaussian(1.0)).collect();
        let xd: Vec<f64> = (0..8).map(|_| d.gaussian(1.0)).collect();
        assert_eq!(xa, xb);
        assert_ne!(xa, xc);
        assert_ne!(xa, xd);
    }
}
