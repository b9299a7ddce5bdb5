//! Shared pieces of the developer tools: finding the reference missions and reading the paper's
//! per-flight metrics.

pub mod lossy;
pub mod mpc_instances;
pub mod nn;
pub mod paper;
pub mod parallel;

use std::path::{Path, PathBuf};

/// The workspace root (the tools crate sits one level below it).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

/// The missions a tool flies when given none: `missions` itself, or else the four indoor mid
/// missions (circle, figure-8, slalom, Split-S).
pub fn missions_or_indoor_mid(missions: &[PathBuf]) -> Vec<PathBuf> {
    if !missions.is_empty() {
        return missions.to_vec();
    }
    let root = workspace_root();
    ["circle", "figure8", "slalom", "splits"]
        .iter()
        .map(|s| root.join(format!("missions/data/indoor_{s}_mid.toml")))
        .collect()
}

/// Median of `values` (NaN for an empty slice).
pub fn median(values: &[f64]) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mut v = values.to_vec();
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) }
}

#[cfg(test)]
mod tests {
    #[test]
    fn median_of_odd_and_even() {
        assert_eq!(super::median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(super::median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        assert!(super::median(&[]).is_nan());
    }
}
