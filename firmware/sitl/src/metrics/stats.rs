//! RMS, 95th percentile and maximum of a set of errors.

use serde::Serialize;

/// Summary of a set of non-negative errors [m].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Default)]
pub struct ErrorStats {
    /// Root mean square.
    pub rms: f64,
    /// 95th percentile (nearest rank).
    pub p95: f64,
    /// Maximum.
    pub max: f64,
    /// Number of samples.
    pub count: usize,
}

impl ErrorStats {
    /// Statistics of `errors`; all zero for an empty set. Non-finite entries count as infinite errors.
    pub fn of(errors: &[f64]) -> Self {
        if errors.is_empty() {
            return Self::default();
        }
        let mut sorted: Vec<f64> =
            errors.iter().map(|e| if e.is_finite() { *e } else { f64::INFINITY }).collect();
        sorted.sort_by(|a, b| a.total_cmp(b));
        let n = sorted.len();
        let rms = (sorted.iter().map(|e| e * e).sum::<f64>() / n as f64).sqrt();
        let rank = ((0.95 * n as f64).ceil() as usize).clamp(1, n);
        Self { rms, p95: sorted[rank - 1], max: sorted[n - 1], count: n }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values() {
        let e: Vec<f64> = (1..=100).map(|i| i as f64).collect();
        let s = ErrorStats::of(&e);
        assert_eq!(s.max, 100.0);
        assert_eq!(s.p95, 95.0);
        assert!((s.rms - (338350.0f64 / 100.0).sqrt()).abs() < 1e-9);
        assert_eq!(ErrorStats::of(&[]).count, 0);
    }
}
