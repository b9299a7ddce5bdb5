//! The demonstrations as the trainer reads them: rows of little-endian `f32`, the features and then
//! the label, one row per outer step.

use cyb_core::control::outer::nn::Prior;
use cyb_core::control::outer::nn::features::{self, FEATURES, OUTPUTS};
use cyb_sitl::demonstrations::Demonstration;
use std::io::Write;
use std::path::Path;

/// Floats per row.
pub const ROW: usize = FEATURES + OUTPUTS;

/// Keeps one demonstration every `period_s` at most (the policy runs at 250 Hz, MPCTC at 100 Hz:
/// neighbouring steps say nearly the same thing).
pub fn thin(demos: &[Demonstration], period_s: f64) -> Vec<Demonstration> {
    let mut kept: Vec<Demonstration> = Vec::new();
    for d in demos {
        if kept.last().is_none_or(|k| d.time_s - k.time_s >= period_s - 1e-9) {
            kept.push(*d);
        }
    }
    kept
}

/// Writes `demos` to `path` (replaced): the features, then the target, the label less the prior
/// for a residual policy ([`Prior::Geometric`]) or the label itself ([`Prior::None`]).
pub fn write(path: &Path, demos: &[Demonstration], prior: Prior) -> Result<(), String> {
    let mut bytes = Vec::with_capacity(demos.len() * ROW * 4);
    for d in demos {
        for v in &d.features {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        for (label, base) in d.label.iter().zip(&d.prior) {
            let target = match prior {
                Prior::None => *label,
                Prior::Geometric => label - base,
            };
            bytes.extend_from_slice(&target.to_le_bytes());
        }
    }
    std::fs::File::create(path)
        .and_then(|mut f| f.write_all(&bytes))
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// The distance from the reference of one step [m], as the controller's envelope measures it.
pub fn position_error_m(d: &Demonstration) -> f32 {
    features::position_error_m(&d.features)
}

/// The largest distance from the reference among `demos` [m].
pub fn max_position_error_m(demos: &[Demonstration]) -> f32 {
    demos.iter().map(position_error_m).fold(0.0, f32::max)
}
