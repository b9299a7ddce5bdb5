//! The paper's per-flight metrics (`missions/reference/paper/metrics.json`, Apache-2.0, from the
//! public cybflight repository; see `missions/reference/NOTICE.md`).

use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// One real flight of the paper.
#[derive(Clone, Debug, Deserialize)]
pub struct PaperFlight {
    /// Contour RMS [m].
    pub contour_rmse_m: f64,
    /// Contour 95th percentile [m].
    pub contour_p95_m: f64,
    /// Contour maximum [m].
    pub contour_max_m: f64,
    /// Largest flown speed [m/s].
    pub v_max_m_s: f64,
    /// Largest planned speed [m/s].
    pub v_ref_max_m_s: f64,
}

/// The paper's flights keyed `shape/speed/variant` (e.g. `circle/slow/nominal`).
///
/// The upstream file writes missing statistics as bare `NaN`, which is not JSON; every `NaN` becomes `null`
/// before parsing (no field read here is ever `NaN`).
pub fn load(path: &Path) -> Result<BTreeMap<String, PaperFlight>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let text = text.replace("NaN", "null");
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_vendored_metrics_load_with_the_indoor_flights() {
        let m = super::load(&crate::workspace_root().join("missions/reference/paper/metrics.json")).unwrap();
        let circle = m.get("circle/slow/nominal").expect("circle/slow/nominal");
        assert!((circle.contour_rmse_m - 0.111).abs() < 1e-3);
        assert_eq!(m.keys().filter(|k| k.ends_with("/nominal")).count(), 12);
    }
}
