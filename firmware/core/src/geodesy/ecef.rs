//! Earth-centred, Earth-fixed coordinates and their conversion to and from geodetic ones.
//!
//! ECEF: origin at the Earth's centre of mass, x through (0°, 0°), z through the north pole, y
//! completing a right-handed triad (through (0°, 90° E)).
//!
//! Geodetic → ECEF is closed form:
//!
//! ```text
//! x = (N + h)·cos φ·cos λ
//! y = (N + h)·cos φ·sin λ
//! z = (N·(1 − e²) + h)·sin φ              N = N(φ), see wgs84
//! ```
//!
//! ECEF → geodetic uses Bowring's formula on the reduced latitude `β`, repeated a fixed number of
//! times ([`BOWRING_ITERATIONS`]) so the cost is constant:
//!
//! ```text
//! p  = √(x² + y²),   λ = atan2(y, x)
//! β₀ = atan2(z, (1 − f)·p)
//! φₖ = atan2(z + e'²·b·sin³βₖ, p − e²·a·cos³βₖ),   βₖ₊₁ = atan2((1 − f)·sin φₖ, cos φₖ)
//! h  = p·cos φ + z·sin φ − a·√(1 − e²·sin²φ)
//! ```
//!
//! One step is enough near the surface but leaves about 7 mm of error at 1000 km of height; two
//! leave the `f64` rounding level (< 1 µm, tested from −5 km to 1000 km). The height formula has no
//! `1/cos φ`, so it holds at the poles too.

use super::llh::Llh;
use super::wgs84::{
    ECCENTRICITY_SQ, FLATTENING, SECOND_ECCENTRICITY_SQ, SEMI_MAJOR_AXIS_M, SEMI_MINOR_AXIS_M,
    prime_vertical_radius_m,
};
use nalgebra::Vector3;

/// Bowring steps in [`Ecef::to_llh`].
pub const BOWRING_ITERATIONS: usize = 2;

/// A position in Earth-centred, Earth-fixed coordinates [m].
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Ecef {
    /// Towards (0°, 0°) [m].
    pub x_m: f64,
    /// Towards (0°, 90° E) [m].
    pub y_m: f64,
    /// Towards the north pole [m].
    pub z_m: f64,
}

impl Ecef {
    /// From components [m].
    pub const fn new(x_m: f64, y_m: f64, z_m: f64) -> Self {
        Self { x_m, y_m, z_m }
    }

    /// The ECEF position of a geodetic one (closed form, see the module docs).
    pub fn from_llh(p: &Llh) -> Self {
        let (sin_lat, cos_lat) = libm::sincos(p.lat_rad);
        let (sin_lon, cos_lon) = libm::sincos(p.lon_rad);
        let n = prime_vertical_radius_m(p.lat_rad);
        let r_xy = (n + p.alt_m) * cos_lat;
        Self::new(r_xy * cos_lon, r_xy * sin_lon, (n * (1.0 - ECCENTRICITY_SQ) + p.alt_m) * sin_lat)
    }

    /// The geodetic position of this point (iterated Bowring, see the module docs). The centre of the
    /// Earth maps to latitude 0, height `−a`; non-finite input gives non-finite output.
    pub fn to_llh(&self) -> Llh {
        let (x, y, z) = (self.x_m, self.y_m, self.z_m);
        let p = libm::hypot(x, y);
        let lon_rad = libm::atan2(y, x);
        let mut beta = libm::atan2(z, (1.0 - FLATTENING) * p);
        let mut lat_rad = bowring_step(p, z, beta);
        for _ in 1..BOWRING_ITERATIONS {
            let (s, c) = libm::sincos(lat_rad);
            beta = libm::atan2((1.0 - FLATTENING) * s, c);
            lat_rad = bowring_step(p, z, beta);
        }
        let (s, c) = libm::sincos(lat_rad);
        let alt_m = p * c + z * s - SEMI_MAJOR_AXIS_M * libm::sqrt(1.0 - ECCENTRICITY_SQ * s * s);
        Llh { lat_rad, lon_rad, alt_m }
    }

    /// The components as a vector [m].
    pub fn to_vector(&self) -> Vector3<f64> {
        Vector3::new(self.x_m, self.y_m, self.z_m)
    }

    /// From a vector of components [m].
    pub fn from_vector(v: &Vector3<f64>) -> Self {
        Self::new(v.x, v.y, v.z)
    }
}

/// Bowring's latitude from the reduced latitude `beta`.
fn bowring_step(p: f64, z: f64, beta: f64) -> f64 {
    let (sb, cb) = libm::sincos(beta);
    libm::atan2(
        z + SECOND_ECCENTRICITY_SQ * SEMI_MINOR_AXIS_M * sb * sb * sb,
        p - ECCENTRICITY_SQ * SEMI_MAJOR_AXIS_M * cb * cb * cb,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn distance_m(a: &Ecef, b: &Ecef) -> f64 {
        (a.to_vector() - b.to_vector()).norm()
    }

    #[test]
    fn known_points() {
        let origin = Ecef::from_llh(&Llh::new(0.0, 0.0, 0.0));
        assert!(distance_m(&origin, &Ecef::new(6_378_137.0, 0.0, 0.0)) < 1e-9);
        let east = Ecef::from_llh(&Llh::from_degrees(0.0, 90.0, 10.0));
        assert!(distance_m(&east, &Ecef::new(0.0, 6_378_147.0, 0.0)) < 1e-6);
        let north_pole = Ecef::from_llh(&Llh::from_degrees(90.0, 0.0, 0.0));
        assert!(distance_m(&north_pole, &Ecef::new(0.0, 0.0, 6_356_752.314_245)) < 1e-6);
        let south_pole_high = Ecef::from_llh(&Llh::from_degrees(-90.0, 0.0, 1000.0));
        assert!(distance_m(&south_pole_high, &Ecef::new(0.0, 0.0, -6_357_752.314_245)) < 1e-6);
    }

    #[test]
    fn poles_and_equator_invert_exactly() {
        let pole = Ecef::new(0.0, 0.0, 6_356_752.314_245 + 500.0).to_llh();
        assert!((pole.lat_rad - core::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((pole.alt_m - 500.0).abs() < 1e-6);
        let eq = Ecef::new(0.0, -6_378_137.0 - 20.0, 0.0).to_llh();
        assert!(eq.lat_rad.abs() < 1e-15 && (eq.lon_deg() + 90.0).abs() < 1e-12);
        assert!((eq.alt_m - 20.0).abs() < 1e-6);
    }

    #[test]
    fn geodetic_round_trip_over_the_globe_and_in_altitude() {
        let mut worst_m = 0.0f64;
        for lat_deg in (-90..=90).step_by(5) {
            for lon_deg in (-180..=180).step_by(30) {
                for alt_m in [-5_000.0, 0.0, 2_000.0, 100_000.0, 1_000_000.0] {
                    let p = Llh::from_degrees(lat_deg as f64, lon_deg as f64, alt_m);
                    let e = Ecef::from_llh(&p);
                    let back = e.to_llh();
                    worst_m = worst_m.max(distance_m(&e, &Ecef::from_llh(&back)));
                    assert!((back.alt_m - alt_m).abs() < 1e-6, "{p:?} -> {back:?}");
                }
            }
        }
        assert!(worst_m < 1e-6, "worst round-trip error {worst_m} m");
    }
}
