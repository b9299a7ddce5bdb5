//! The figures the control panel derives from its histories.
//!
//! - Tracking error RMS over the flight: `sqrt(Σ e² / n)` over every CYB_CONTROLLER_STATUS
//!   received while the vehicle flies a plan (takeoff, hold, trajectory, land), from the last
//!   arming on. A running sum, so it covers the whole flight, not only what the history holds.
//! - Solve time over the newest [`SOLVE_WINDOW`] measured samples (0 means "not measured" on the
//!   wire and is left out): the mean, the 99th percentile by nearest rank (the smallest sample
//!   with at least 99 % of the samples at or below it: index `⌈0.99 n⌉ − 1` of the sorted
//!   samples), and the maximum.

/// Samples the solve-time figures cover: 30 s of CYB_CONTROLLER_STATUS at 20 Hz.
pub const SOLVE_WINDOW: usize = 600;

/// A root mean square accumulated one sample at a time (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunningRms {
    sum_sq: f64,
    count: u64,
}

impl RunningRms {
    /// Adds a sample; a non-finite one is left out, as it would poison the sum.
    pub fn push(&mut self, x: f32) {
        if x.is_finite() {
            self.sum_sq += f64::from(x) * f64::from(x);
            self.count += 1;
        }
    }

    /// The RMS so far; `None` before the first sample.
    pub fn value(&self) -> Option<f64> {
        (self.count > 0).then(|| (self.sum_sq / self.count as f64).sqrt())
    }

    /// Samples in it.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Starts over.
    pub fn reset(&mut self) {
        *self = Self::default();
    }
}

/// Solve-time figures over a window of samples (module docs) [µs].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveTimeStats {
    /// Mean [µs].
    pub mean_us: f64,
    /// 99th percentile, nearest rank [µs].
    pub p99_us: u32,
    /// Maximum [µs].
    pub max_us: u32,
    /// Measured samples the figures cover.
    pub samples: usize,
}

impl SolveTimeStats {
    /// The figures of `solve_times_us`, zeros left out; `None` when nothing was measured.
    pub fn of(solve_times_us: impl IntoIterator<Item = u32>) -> Option<Self> {
        let mut v: Vec<u32> = solve_times_us.into_iter().filter(|&t| t > 0).collect();
        if v.is_empty() {
            return None;
        }
        v.sort_unstable();
        let n = v.len();
        let sum: u64 = v.iter().map(|&t| u64::from(t)).sum();
        let rank = (n * 99).div_ceil(100); // ⌈0.99 n⌉ ≥ 1 as n ≥ 1
        Some(Self { mean_us: sum as f64 / n as f64, p99_us: v[rank - 1], max_us: v[n - 1], samples: n })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rms_of_a_constant_is_the_constant_and_nan_is_left_out() {
        let mut r = RunningRms::default();
        assert_eq!(r.value(), None);
        for x in [3.0, -3.0, f32::NAN, 3.0] {
            r.push(x);
        }
        assert_eq!((r.value(), r.count()), (Some(3.0), 3));
        r.push(0.0);
        assert!((r.value().unwrap() - (27.0f64 / 4.0).sqrt()).abs() < 1e-12);
        r.reset();
        assert_eq!(r.value(), None);
    }

    #[test]
    fn the_99th_percentile_is_by_nearest_rank_and_zeros_are_not_measurements() {
        // 1..=100: ⌈99⌉ → the 99th smallest.
        let s = SolveTimeStats::of(1..=100).unwrap();
        assert_eq!((s.p99_us, s.max_us, s.samples), (99, 100, 100));
        assert!((s.mean_us - 50.5).abs() < 1e-12);
        // 1..=1000: ⌈990⌉ → 990.
        assert_eq!(SolveTimeStats::of(1..=1000).unwrap().p99_us, 990);
        // One sample is every percentile.
        let one = SolveTimeStats::of([0, 0, 700]).unwrap();
        assert_eq!((one.p99_us, one.max_us, one.mean_us, one.samples), (700, 700, 700.0, 1));
        assert_eq!(SolveTimeStats::of([0, 0]), None);
        // Ten outliers in 1000 are above the p99, eleven are not all above it.
        let mut v = vec![100u32; 990];
        v.extend([5000; 10]);
        assert_eq!(SolveTimeStats::of(v.clone()).unwrap().p99_us, 100);
        v[0] = 5000;
        assert_eq!(SolveTimeStats::of(v).unwrap().p99_us, 5000);
    }
}
