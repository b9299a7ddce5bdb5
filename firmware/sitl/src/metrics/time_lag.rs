//! The time lag behind the plan, the second figure the paper reports beside the contour error.

use super::PlannedPath;
use nalgebra::Vector3;

/// The time lag behind the plan, for a path sampled evenly from plan time `t0` to `t1`: each estimate's clock time minus the plan time of its nearest path
/// point, the nearest point found by a monotone alignment (each search starts at the previous match
/// and looks at most half a second ahead), so a lagging vehicle is not matched to a later crossing
/// of the path. RMS and largest magnitude [s].
pub fn time_lag(path: &PlannedPath, t0: f64, t1: f64, estimated: &[Vector3<f64>], at: &[f64]) -> (f64, f64) {
    let steps = (path.len().max(2) - 1) as f64;
    let dt = (t1 - t0) / steps;
    let window = (0.5 / dt.max(1e-6)) as usize;
    let mut index = 0;
    let mut sum_sq = 0.0;
    let mut max: f64 = 0.0;
    for (p, t) in estimated.iter().zip(at) {
        index = path.nearest_index_after(p, index, window);
        let lag = t - (t0 + index as f64 * dt);
        sum_sq += lag * lag;
        max = max.max(lag.abs());
    }
    let n = estimated.len().max(1) as f64;
    ((sum_sq / n).sqrt(), max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_vehicle_flying_the_path_late_lags_by_that_much() {
        // A straight path at 1 m/s over 10 s, sampled every 10 ms; the vehicle flies it 0.2 s late.
        let pts: Vec<_> = (0..=1000).map(|i| Vector3::new(i as f64 * 0.01, 0.0, 0.0)).collect();
        let path = PlannedPath::new(pts);
        let at: Vec<f64> = (20..=1000).map(|i| i as f64 * 0.01).collect();
        let est: Vec<_> = at.iter().map(|t| Vector3::new(t - 0.2, 0.0, 0.0)).collect();
        let (rms, max) = time_lag(&path, 0.0, 10.0, &est, &at);
        assert!((rms - 0.2).abs() < 0.011 && (max - 0.2).abs() < 0.011, "{rms} {max}");
        let (rms0, _) = time_lag(
            &path,
            0.0,
            10.0,
            &at.iter().map(|t| Vector3::new(*t, 0.0, 0.0)).collect::<Vec<_>>(),
            &at,
        );
        assert!(rms0 < 0.011, "{rms0}");
    }
}
