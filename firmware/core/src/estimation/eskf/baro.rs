//! Barometer altitude, with its offset tracked outside the error state.
//!
//! Model: `h_baro = p_z + b + n`. The offset `b` (power-on reference, weather drift, ground effect)
//! is **not** a 16th error state. It is a scalar tracked beside the nominal state:
//!
//! ```text
//! first sample after initialisation:   b ← h_baro − p̂_z          (no update; baro is relative)
//! every later sample:
//!     ν = (h_baro − b) − p̂_z,   H = [0 0 1 | 0 … 0],   R = σ_baro² + σ_b²
//!     (gated, Joseph update as every other source)
//!     b ← b + α (h_baro − p̂_z⁺ − b),   α = min(Δt / τ_b, 1)      (also after a rejection)
//! ```
//!
//! `σ_b²` inflates the noise for the offset's own uncertainty, which the 15-state `P` does not
//! carry. With an absolute position source (MoCap, GNSS) the tracker follows the slow baro drift
//! with time constant `τ_b`; without one the baro damps the vertical channel over times shorter
//! than `τ_b` but cannot hold absolute height. Tracking after a rejection lets a lasting step (e.g.
//! ground effect) be absorbed instead of locking the baro out for good.

use super::config::BaroConfig;
use super::nominal::{BaroOffset, IDX_POSITION, NominalState};
use super::update::{Linearised, UpdateFailure};
use nalgebra::{SMatrix, SVector};

/// The altitude update against a set offset.
pub fn linearise(x: &NominalState, altitude_m: f32, offset_m: f32, cfg: &BaroConfig) -> Linearised<1> {
    let mut h = SMatrix::<f32, 1, 15>::zeros();
    h[(0, IDX_POSITION + 2)] = 1.0;
    let r = cfg.noise_std_m * cfg.noise_std_m + cfg.offset_std_m * cfg.offset_std_m;
    Linearised {
        innovation: SVector::from([altitude_m - offset_m - x.position_m.z]),
        jacobian: h,
        noise: SMatrix::from([[r]]),
    }
}

/// Moves the offset towards `h_baro − p̂_z` (module docs), or sets it on the first sample.
pub fn track_offset(x: &mut NominalState, altitude_m: f32, time_us: u64, cfg: &BaroConfig) {
    let target = altitude_m - x.position_m.z;
    let offset_m = match x.baro_offset {
        None => target,
        Some(b) => {
            let dt_s = time_us.saturating_sub(b.last_time_us) as f32 * 1e-6;
            let alpha =
                if cfg.offset_time_const_s > 0.0 { (dt_s / cfg.offset_time_const_s).min(1.0) } else { 1.0 };
            b.offset_m + alpha * (target - b.offset_m)
        }
    };
    if offset_m.is_finite() {
        x.baro_offset = Some(BaroOffset { offset_m, last_time_us: time_us });
    }
}

/// Checks the sample before use.
pub fn check(altitude_m: f32) -> Result<(), UpdateFailure> {
    if altitude_m.is_finite() { Ok(()) } else { Err(UpdateFailure::NonFinite) }
}

#[cfg(test)]
mod tests {
    use super::super::nominal::{ERROR_STATE_DIM, Vector15};
    use super::*;

    #[test]
    fn jacobian_matches_finite_differences_and_offset_tracks() {
        let cfg = BaroConfig::default();
        let mut x = NominalState::zero();
        x.position_m.z = 3.0;
        let h = linearise(&x, 0.0, 0.0, &cfg).jacobian;
        let eps = 1e-2;
        for i in 0..ERROR_STATE_DIM {
            let mut dx = Vector15::zeros();
            dx[i] = eps;
            let t = x.boxplus(&dx);
            let nu = linearise(&x, t.position_m.z + 1.5, 1.5, &cfg).innovation[0] / eps;
            assert!((nu - h[(0, i)]).abs() < 1e-3, "column {i}");
        }
        track_offset(&mut x, 5.0, 0, &cfg);
        assert_eq!(x.baro_offset.map(|b| b.offset_m), Some(2.0));
        track_offset(&mut x, 6.0, 10_000_000, &cfg);
        assert!(x.baro_offset.is_some_and(|b| (b.offset_m - 2.5).abs() < 1e-5));
    }
}
