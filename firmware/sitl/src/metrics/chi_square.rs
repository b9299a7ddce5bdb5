//! Chi-square quantiles for consistency bands, by the Wilson–Hilferty cube-root approximation:
//!
//! `χ²_p(k) ≈ k (1 − 2/(9k) + z_p √(2/(9k)))³`, with `z_p` the standard-normal quantile.
//!
//! Its relative error is below 1e-3 for the hundreds of degrees of freedom a Monte-Carlo NEES band uses
//! (k = 15·runs), and within a few per cent down to k = 3.

/// The standard-normal quantile `z_p` for `0 < p < 1` (Acklam's rational approximation, |error| < 1.2e-9).
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969683028665376e1,
        2.209460984245205e2,
        -2.759285104469687e2,
        1.38357751867269e2,
        -3.066479806614716e1,
        2.506628277459239,
    ];
    const B: [f64; 5] = [
        -5.447609879822406e1,
        1.615858368580409e2,
        -1.556989798598866e2,
        6.680131188771972e1,
        -1.328068155288572e1,
    ];
    const C: [f64; 6] = [
        -7.784894002430293e-3,
        -3.223964580411365e-1,
        -2.400758277161838,
        -2.549732539343734,
        4.374664141464968,
        2.938163982698783,
    ];
    const D: [f64; 4] = [7.784695709041462e-3, 3.224671290700398e-1, 2.445134137142996, 3.754408661907416];
    let p = p.clamp(1e-300, 1.0 - 1e-16);
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if p < 0.02425 {
        tail((-2.0 * p.ln()).sqrt())
    } else if p > 1.0 - 0.02425 {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

/// The `p` quantile of the chi-square distribution with `dof` degrees of freedom.
pub fn chi_square_quantile(p: f64, dof: f64) -> f64 {
    let h = 2.0 / (9.0 * dof);
    let z = normal_quantile(p);
    (dof * (1.0 - h + z * h.sqrt()).powi(3)).max(0.0)
}

/// The two-sided 95 % band of the *average* NEES of `runs` independent runs of a `dim`-dimensional
/// error: `[χ²_0.025(dim·runs), χ²_0.975(dim·runs)] / runs`.
pub fn average_nees_band_95(dim: usize, runs: usize) -> (f64, f64) {
    let k = (dim * runs.max(1)) as f64;
    let n = runs.max(1) as f64;
    (chi_square_quantile(0.025, k) / n, chi_square_quantile(0.975, k) / n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_tabulated_quantiles() {
        assert!((normal_quantile(0.975) - 1.959964).abs() < 1e-6);
        assert!((normal_quantile(0.025) + 1.959964).abs() < 1e-6);
        // χ²_0.975(15) = 27.488, χ²_0.025(15) = 6.262; χ²_0.975(300) = 349.87, χ²_0.025(300) = 253.91.
        assert!((chi_square_quantile(0.975, 15.0) - 27.488).abs() < 0.1);
        assert!((chi_square_quantile(0.025, 15.0) - 6.262).abs() < 0.1);
        assert!((chi_square_quantile(0.975, 300.0) - 349.87).abs() < 0.2);
        assert!((chi_square_quantile(0.025, 300.0) - 253.91).abs() < 0.2);
        let (lo, hi) = average_nees_band_95(15, 20);
        assert!((lo - 12.70).abs() < 0.02 && (hi - 17.49).abs() < 0.02, "{lo} {hi}");
    }
}
