//! The WGS-84 reference ellipsoid: its two defining constants and the quantities derived from them.
//!
//! ```text
//! a   = 6 378 137 m                 semi-major axis (defining)
//! f   = 1 / 298.257 223 563         flattening (defining)
//! b   = a·(1 − f)                   semi-minor axis     ≈ 6 356 752.3142 m
//! e²  = f·(2 − f)                   first eccentricity squared
//! e'² = e² / (1 − e²)               second eccentricity squared
//! N(φ) = a / √(1 − e²·sin²φ)         prime-vertical radius of curvature
//! M(φ) = a·(1 − e²) / (1 − e²·sin²φ)^(3/2)   meridian radius of curvature
//! ```

/// Semi-major (equatorial) axis `a` [m].
pub const SEMI_MAJOR_AXIS_M: f64 = 6_378_137.0;
/// Flattening `f = (a − b) / a`.
pub const FLATTENING: f64 = 1.0 / 298.257_223_563;
/// Semi-minor (polar) axis `b = a·(1 − f)` [m].
pub const SEMI_MINOR_AXIS_M: f64 = SEMI_MAJOR_AXIS_M * (1.0 - FLATTENING);
/// First eccentricity squared `e² = f·(2 − f)`.
pub const ECCENTRICITY_SQ: f64 = FLATTENING * (2.0 - FLATTENING);
/// Second eccentricity squared `e'² = e² / (1 − e²)`.
pub const SECOND_ECCENTRICITY_SQ: f64 = ECCENTRICITY_SQ / (1.0 - ECCENTRICITY_SQ);

/// Prime-vertical radius of curvature `N(φ) = a / √(1 − e²·sin²φ)` at geodetic latitude `lat_rad` [m]:
/// the radius of the east-west curvature, and the distance along the normal from the surface to the
/// polar axis.
pub fn prime_vertical_radius_m(lat_rad: f64) -> f64 {
    let s = libm::sin(lat_rad);
    SEMI_MAJOR_AXIS_M / libm::sqrt(1.0 - ECCENTRICITY_SQ * s * s)
}

/// Meridian radius of curvature `M(φ) = a·(1 − e²) / (1 − e²·sin²φ)^(3/2)` at geodetic latitude
/// `lat_rad` [m]: metres of northing per radian of latitude, on the surface.
pub fn meridian_radius_m(lat_rad: f64) -> f64 {
    let s = libm::sin(lat_rad);
    let w2 = 1.0 - ECCENTRICITY_SQ * s * s;
    SEMI_MAJOR_AXIS_M * (1.0 - ECCENTRICITY_SQ) / (w2 * libm::sqrt(w2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_constants_match_the_published_values() {
        assert!((SEMI_MINOR_AXIS_M - 6_356_752.314_245).abs() < 1e-6);
        assert!((ECCENTRICITY_SQ - 6.694_379_990_14e-3).abs() < 1e-14);
        assert!((SECOND_ECCENTRICITY_SQ - 6.739_496_742_28e-3).abs() < 1e-14);
    }

    #[test]
    fn radii_of_curvature_at_equator_and_pole() {
        // Equator: N = a, M = a·(1 − e²) = b²/a. Pole: N = M = a²/b.
        assert!((prime_vertical_radius_m(0.0) - SEMI_MAJOR_AXIS_M).abs() < 1e-6);
        let b2_over_a = SEMI_MINOR_AXIS_M * SEMI_MINOR_AXIS_M / SEMI_MAJOR_AXIS_M;
        assert!((meridian_radius_m(0.0) - b2_over_a).abs() < 1e-6);
        let pole = core::f64::consts::FRAC_PI_2;
        let a2_over_b = SEMI_MAJOR_AXIS_M * SEMI_MAJOR_AXIS_M / SEMI_MINOR_AXIS_M;
        assert!((prime_vertical_radius_m(pole) - a2_over_b).abs() < 1e-6);
        assert!((meridian_radius_m(pole) - a2_over_b).abs() < 1e-6);
    }
}
