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
pub fn load(path: &Path) -> Result<BTreeMap<String, PaperFlight>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}
