//! The GNSS adapter: a receiver's [`GnssFix`] (WGS-84 position, NED velocity) to a world-frame
//! [`Odometry`] (local ENU).
//!
//! The world frame is the [`LocalEnu`] tangent frame at a geodetic origin: either given (so the world
//! matches a surveyed arena or a simulator's world) or, when `None`, the first fix that passes the
//! quality gate. For an accepted fix:
//!
//! ```text
//! p_world = R₀·(r_ecef(fix.position) − r₀)              [m, f64, then narrowed to f32]
//! v_world = R₀·R_fixᵀ·[v_e, v_n, −v_d]                   [m/s] (NED at the antenna → world ENU)
//! σ_p     = max(σ_h / √2, σ_v)                           per-axis position 1-σ, conservative
//! σ_vel   = speed accuracy                               per-axis velocity 1-σ
//! ```
//!
//! `σ_h` is the receiver's 2-D RMS horizontal accuracy, so `σ_h/√2` is its per-axis share; the larger
//! of that and the vertical accuracy is used because [`Odometry`] has one σ for all three axes.
//!
//! This is the only place where GNSS NED velocity becomes ENU: everything downstream sees the world.
//!
//! A fix is refused, in this order, when it has no solution ([`GnssRejection::NoFix`]), when a field
//! is not finite, the latitude is beyond ±90° or an accuracy is negative ([`GnssRejection::NonFinite`]),
//! when it is worse than [`GnssAdapterConfig::min_fix`] ([`GnssRejection::BelowMinQuality`]), and when
//! it lies farther from the origin than [`GnssAdapterConfig::max_distance_from_origin_m`]
//! ([`GnssRejection::TooFarFromOrigin`]; the world position is `f32`, whose resolution at 100 km
//! is about 8 mm). A refused fix never anchors the frame.

use crate::frames::Vec3;
use crate::geodesy::{Llh, LocalEnu};
use crate::types::{GnssFix, GnssFixType, Odometry, OdometrySource};
use core::fmt;

/// Adapter settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GnssAdapterConfig {
    /// Worst fix quality that is used, and that may anchor the frame (default RTK fixed).
    pub min_fix: GnssFixType,
    /// Farthest accepted distance from the origin, 3-D [m] (default 100 km).
    pub max_distance_from_origin_m: f64,
}

impl Default for GnssAdapterConfig {
    fn default() -> Self {
        Self { min_fix: GnssFixType::RtkFixed, max_distance_from_origin_m: 100_000.0 }
    }
}

/// Why a fix was not turned into odometry.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GnssRejection {
    /// The receiver has no position solution.
    NoFix,
    /// The solution is worse than [`GnssAdapterConfig::min_fix`].
    BelowMinQuality,
    /// A position, velocity or accuracy is NaN or infinite, the latitude is beyond ±90°, or an
    /// accuracy is negative.
    NonFinite,
    /// The fix is farther from the origin than [`GnssAdapterConfig::max_distance_from_origin_m`].
    TooFarFromOrigin,
}

impl fmt::Display for GnssRejection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            GnssRejection::NoFix => "GNSS fix rejected: no position solution",
            GnssRejection::BelowMinQuality => "GNSS fix rejected: below the minimum fix quality",
            GnssRejection::NonFinite => "GNSS fix rejected: non-finite or out-of-range field",
            GnssRejection::TooFarFromOrigin => "GNSS fix rejected: too far from the local origin",
        })
    }
}

/// Converts receiver fixes to world-frame odometry, anchoring the world at a geodetic origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GnssAdapter {
    config: GnssAdapterConfig,
    frame: Option<LocalEnu>,
}

impl GnssAdapter {
    /// An adapter with the default settings whose world is the ENU frame at `origin`, or, with `None`,
    /// at the first fix that passes the quality gate.
    pub fn new(origin: Option<Llh>) -> Self {
        Self::with_config(origin, GnssAdapterConfig::default())
    }

    /// As [`GnssAdapter::new`], with `config`.
    pub fn with_config(origin: Option<Llh>, config: GnssAdapterConfig) -> Self {
        Self { config, frame: origin.map(LocalEnu::new) }
    }

    /// The settings.
    pub fn config(&self) -> &GnssAdapterConfig {
        &self.config
    }

    /// The world frame, once anchored.
    pub fn frame(&self) -> Option<&LocalEnu> {
        self.frame.as_ref()
    }

    /// The geodetic origin of the world, once anchored.
    pub fn origin(&self) -> Option<Llh> {
        self.frame.map(|f| f.origin())
    }

    /// The world-frame odometry of `fix`, or why it is refused (see the module docs). Anchors the
    /// frame at `fix` when there is none yet and `fix` is accepted.
    pub fn convert(&mut self, fix: &GnssFix) -> Result<Odometry, GnssRejection> {
        if fix.fix == GnssFixType::NoFix {
            return Err(GnssRejection::NoFix);
        }
        if !is_well_formed(fix) {
            return Err(GnssRejection::NonFinite);
        }
        if fix.fix < self.config.min_fix {
            return Err(GnssRejection::BelowMinQuality);
        }
        let frame = match self.frame {
            Some(f) => f,
            None => LocalEnu::new(fix.position),
        };
        let p = frame.to_enu(&fix.position);
        let v_ned = fix.velocity_ned_mps.map(f64::from);
        let v = frame.ned_at_to_enu(&fix.position, v_ned);
        if !p.iter().chain(v.iter()).all(|c| c.is_finite()) {
            return Err(GnssRejection::NonFinite);
        }
        let distance_m = libm::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        // A NaN limit refuses everything rather than nothing.
        let limit_m = self.config.max_distance_from_origin_m;
        if distance_m > limit_m || limit_m.is_nan() {
            return Err(GnssRejection::TooFarFromOrigin);
        }
        self.frame = Some(frame);
        let per_axis_horizontal_m = fix.horizontal_accuracy_m * core::f32::consts::FRAC_1_SQRT_2;
        Ok(Odometry {
            time: fix.time,
            source: OdometrySource::Gnss,
            position_m: Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32),
            position_std_m: per_axis_horizontal_m.max(fix.vertical_accuracy_m),
            attitude: None,
            attitude_std_rad: 0.0,
            velocity_mps: Some(Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32)),
            velocity_std_mps: fix.speed_accuracy_mps,
        })
    }
}

/// Every field finite, latitude within ±90°, accuracies non-negative.
fn is_well_formed(fix: &GnssFix) -> bool {
    let accuracies = [fix.horizontal_accuracy_m, fix.vertical_accuracy_m, fix.speed_accuracy_mps];
    fix.position.is_valid()
        && fix.velocity_ned_mps.iter().all(|c| c.is_finite())
        && accuracies.iter().all(|a| a.is_finite() && *a >= 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::time::TimeUs;

    fn origin() -> Llh {
        Llh::from_degrees(43.6629, -79.3957, 100.0)
    }

    fn fix_at(position: Llh, fix: GnssFixType) -> GnssFix {
        GnssFix {
            time: TimeUs(1_234_567),
            position,
            velocity_ned_mps: [0.0; 3],
            horizontal_accuracy_m: 0.02 * core::f32::consts::SQRT_2,
            vertical_accuracy_m: 0.03,
            speed_accuracy_mps: 0.05,
            fix,
            satellites: 21,
        }
    }

    #[test]
    fn ned_velocity_north_becomes_world_y_and_down_becomes_minus_z() {
        let mut a = GnssAdapter::new(Some(origin()));
        let mut f = fix_at(origin(), GnssFixType::RtkFixed);
        f.velocity_ned_mps = [1.0, 0.0, 0.0];
        let v = a.convert(&f).unwrap().velocity_mps.unwrap();
        assert!((v - Vec3::new(0.0, 1.0, 0.0)).norm() < 1e-6, "{v:?}");
        f.velocity_ned_mps = [0.0, 2.0, 3.0];
        let v = a.convert(&f).unwrap().velocity_mps.unwrap();
        assert!((v - Vec3::new(2.0, 0.0, -3.0)).norm() < 1e-6, "{v:?}");
    }

    #[test]
    fn fills_the_odometry_from_the_fix() {
        let mut a = GnssAdapter::new(Some(origin()));
        let frame = LocalEnu::new(origin());
        let f = fix_at(frame.to_llh([12.5, -40.0, 3.0]), GnssFixType::RtkFixed);
        let o = a.convert(&f).unwrap();
        assert_eq!(o.time, f.time);
        assert_eq!(o.source, OdometrySource::Gnss);
        assert!(o.attitude.is_none());
        assert!((o.position_m - Vec3::new(12.5, -40.0, 3.0)).norm() < 1e-4, "{:?}", o.position_m);
        // max(σ_h/√2, σ_v) = max(0.02, 0.03).
        assert!((o.position_std_m - 0.03).abs() < 1e-7);
        assert_eq!(o.velocity_std_mps, 0.05);
    }

    #[test]
    fn anchors_at_the_first_fix_good_enough_and_not_before() {
        let truth = LocalEnu::new(origin());
        let mut a = GnssAdapter::new(None);
        assert_eq!(a.origin(), None);
        let float = fix_at(origin(), GnssFixType::RtkFloat);
        assert_eq!(a.convert(&float), Err(GnssRejection::BelowMinQuality));
        assert_eq!(a.origin(), None);
        let anchor = fix_at(truth.to_llh([5.0, 5.0, 0.0]), GnssFixType::RtkFixed);
        let o = a.convert(&anchor).unwrap();
        assert!(o.position_m.norm() < 1e-6);
        assert_eq!(a.origin(), Some(anchor.position));
        // Later fixes are relative to the anchor, not re-anchored.
        let later = fix_at(truth.to_llh([5.0, 15.0, 2.0]), GnssFixType::RtkFixed);
        let o = a.convert(&later).unwrap();
        assert!((o.position_m - Vec3::new(0.0, 10.0, 2.0)).norm() < 1e-3, "{:?}", o.position_m);
        assert_eq!(a.origin(), Some(anchor.position));
    }

    #[test]
    fn no_fix_is_rejected_and_does_not_anchor() {
        let mut a = GnssAdapter::new(None);
        assert_eq!(a.convert(&fix_at(origin(), GnssFixType::NoFix)), Err(GnssRejection::NoFix));
        // A receiver without a solution often reports zeros or garbage; still `NoFix`.
        let mut garbage = fix_at(Llh::new(f64::NAN, 0.0, 0.0), GnssFixType::NoFix);
        garbage.horizontal_accuracy_m = f32::INFINITY;
        assert_eq!(a.convert(&garbage), Err(GnssRejection::NoFix));
        assert_eq!(a.origin(), None);
    }

    #[test]
    fn malformed_fixes_are_rejected_and_do_not_anchor() {
        let mut a = GnssAdapter::new(None);
        let good = fix_at(origin(), GnssFixType::RtkFixed);
        let bad = [
            GnssFix { position: Llh { lat_rad: f64::NAN, ..origin() }, ..good },
            GnssFix { position: Llh { lat_rad: 1.6, ..origin() }, ..good },
            GnssFix { position: Llh { alt_m: f64::INFINITY, ..origin() }, ..good },
            GnssFix { velocity_ned_mps: [0.0, f32::NAN, 0.0], ..good },
            GnssFix { vertical_accuracy_m: -0.1, ..good },
            GnssFix { speed_accuracy_mps: f32::NAN, ..good },
        ];
        for f in &bad {
            assert_eq!(a.convert(f), Err(GnssRejection::NonFinite), "{f:?}");
        }
        assert_eq!(a.origin(), None);
    }

    #[test]
    fn fixes_beyond_the_range_are_rejected() {
        let mut a = GnssAdapter::new(Some(origin()));
        let frame = LocalEnu::new(origin());
        let near = fix_at(frame.to_llh([0.0, 99_000.0, 0.0]), GnssFixType::RtkFixed);
        assert!(a.convert(&near).is_ok());
        let far = fix_at(frame.to_llh([0.0, 101_000.0, 0.0]), GnssFixType::RtkFixed);
        assert_eq!(a.convert(&far), Err(GnssRejection::TooFarFromOrigin));
    }

    #[test]
    fn a_lower_minimum_accepts_lower_fixes() {
        let config = GnssAdapterConfig { min_fix: GnssFixType::Fix3d, ..GnssAdapterConfig::default() };
        let mut a = GnssAdapter::with_config(None, config);
        assert!(a.convert(&fix_at(origin(), GnssFixType::Fix3d)).is_ok());
        assert_eq!(a.origin(), Some(origin()));
        assert_eq!(a.convert(&fix_at(origin(), GnssFixType::NoFix)), Err(GnssRejection::NoFix));
    }

    #[test]
    fn rejections_describe_themselves() {
        extern crate std;
        use std::string::ToString;
        assert!(GnssRejection::TooFarFromOrigin.to_string().contains("too far"));
        assert!(GnssRejection::BelowMinQuality.to_string().contains("minimum"));
    }
}
