//! A local East-North-Up frame anchored at a geodetic origin: the flight core's world frame outdoors.
//!
//! The frame is the tangent plane of the ellipsoid at the origin: x east, y north, z along the
//! ellipsoid normal (up), origin at the origin point itself. A geodetic position maps to it through
//! ECEF:
//!
//! ```text
//! p_enu = R₀·(r_ecef − r₀)        and back:  r_ecef = r₀ + R₀ᵀ·p_enu
//!
//!        ⎡ −sin λ₀          cos λ₀          0     ⎤   east
//! R₀  =  ⎢ −sin φ₀·cos λ₀   −sin φ₀·sin λ₀   cos φ₀ ⎥   north
//!        ⎣  cos φ₀·cos λ₀    cos φ₀·sin λ₀   sin φ₀ ⎦   up
//! ```
//!
//! The frame is Cartesian: away from the origin "up" no longer points along the local vertical
//! (about 0.9° of tilt per 100 km), and a point on the ellipsoid 10 km away sits about 7.8 m below the
//! plane. Both are exact here, not approximations: [`LocalEnu::to_llh`] inverts [`LocalEnu::to_enu`]
//! to the `f64` rounding level. A velocity measured in the local NED triad at some other point is
//! carried into this frame by [`LocalEnu::ned_at_to_enu`].

use super::ecef::Ecef;
use super::llh::Llh;
use super::ned::{enu_to_ned, ned_to_enu};
use nalgebra::{Matrix3, Vector3};

/// The ENU frame at a geodetic origin, with its ECEF position and rotation cached.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalEnu {
    origin: Llh,
    origin_ecef: Vector3<f64>,
    /// `R₀`: ECEF → ENU at the origin (rows are the east, north, up axes in ECEF).
    ecef_to_enu: Matrix3<f64>,
}

impl LocalEnu {
    /// The ENU frame whose origin is `origin`.
    pub fn new(origin: Llh) -> Self {
        Self {
            origin,
            origin_ecef: Ecef::from_llh(&origin).to_vector(),
            ecef_to_enu: ecef_to_enu_rotation(&origin),
        }
    }

    /// The geodetic origin.
    pub fn origin(&self) -> Llh {
        self.origin
    }

    /// `[east, north, up]` of a geodetic position in this frame [m].
    pub fn to_enu(&self, p: &Llh) -> [f64; 3] {
        let d = Ecef::from_llh(p).to_vector() - self.origin_ecef;
        (self.ecef_to_enu * d).into()
    }

    /// The geodetic position of `[east, north, up]` in this frame [m].
    pub fn to_llh(&self, enu_m: [f64; 3]) -> Llh {
        let r = self.origin_ecef + self.ecef_to_enu.transpose() * Vector3::from(enu_m);
        Ecef::from_vector(&r).to_llh()
    }

    /// A vector given in the local NED triad at `at` (e.g. a receiver's velocity), expressed in this
    /// frame: `v = R₀·R_atᵀ·[e, n, −d]`. At the origin this is the plain axis swap.
    pub fn ned_at_to_enu(&self, at: &Llh, v_ned: [f64; 3]) -> [f64; 3] {
        let v_ecef = ecef_to_enu_rotation(at).transpose() * Vector3::from(ned_to_enu(v_ned));
        (self.ecef_to_enu * v_ecef).into()
    }

    /// The inverse of [`LocalEnu::ned_at_to_enu`]: a vector in this frame, expressed in the local NED
    /// triad at `at`.
    pub fn enu_to_ned_at(&self, at: &Llh, v_enu: [f64; 3]) -> [f64; 3] {
        let v_ecef = self.ecef_to_enu.transpose() * Vector3::from(v_enu);
        enu_to_ned((ecef_to_enu_rotation(at) * v_ecef).into())
    }
}

/// `R`: ECEF → local ENU at `p` (rows: east, north, up).
fn ecef_to_enu_rotation(p: &Llh) -> Matrix3<f64> {
    let (sp, cp) = libm::sincos(p.lat_rad);
    let (sl, cl) = libm::sincos(p.lon_rad);
    #[rustfmt::skip]
    let r = Matrix3::new(
        -sl,       cl,       0.0,
        -sp * cl, -sp * sl,  cp,
         cp * cl,  cp * sl,  sp,
    );
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geodesy::wgs84::{meridian_radius_m, prime_vertical_radius_m};

    fn origins() -> [Llh; 5] {
        [
            Llh::from_degrees(0.0, 0.0, 0.0),
            Llh::from_degrees(43.6629, -79.3957, 100.0),
            Llh::from_degrees(-33.86, 151.21, 40.0),
            Llh::from_degrees(78.22, 15.65, -20.0),
            Llh::from_degrees(-89.9, 179.9, 2800.0),
        ]
    }

    fn ecef_distance_m(a: &Llh, b: &Llh) -> f64 {
        (Ecef::from_llh(a).to_vector() - Ecef::from_llh(b).to_vector()).norm()
    }

    #[test]
    fn enu_to_llh_to_enu_round_trips_over_50_km_and_2_km_of_height() {
        let mut worst_m = 0.0f64;
        for origin in origins() {
            let frame = LocalEnu::new(origin);
            for e in [-50_000.0, -12_345.6, 0.0, 25_000.0, 50_000.0] {
                for n in [-50_000.0, -3.0, 0.0, 31_000.0, 50_000.0] {
                    for u in [-2_000.0, 0.0, 1.5, 2_000.0] {
                        let back = frame.to_enu(&frame.to_llh([e, n, u]));
                        let err = (Vector3::from(back) - Vector3::new(e, n, u)).norm();
                        worst_m = worst_m.max(err);
                    }
                }
            }
        }
        assert!(worst_m < 1e-6, "worst ENU round trip {worst_m} m");
    }

    #[test]
    fn llh_to_enu_to_llh_round_trips_over_50_km_and_2_km_of_height() {
        let mut worst_m = 0.0f64;
        for origin in origins() {
            let frame = LocalEnu::new(origin);
            // ±0.45° of latitude is about ±50 km; longitude steps are kept near ±50 km too.
            let lon_span = (0.45 / libm::cos(origin.lat_rad).max(0.01)).min(179.0);
            for dlat in [-0.45, -0.1, 0.0, 0.2, 0.45] {
                for dlon in [-1.0, -0.3, 0.0, 0.7, 1.0] {
                    for dalt in [-2_000.0, 0.0, 2_000.0] {
                        let lat = (origin.lat_deg() + dlat).clamp(-90.0, 90.0);
                        let p =
                            Llh::from_degrees(lat, origin.lon_deg() + dlon * lon_span, origin.alt_m + dalt);
                        let back = frame.to_llh(frame.to_enu(&p));
                        worst_m = worst_m.max(ecef_distance_m(&p, &back));
                        assert!((back.alt_m - p.alt_m).abs() < 1e-6);
                    }
                }
            }
        }
        assert!(worst_m < 1e-6, "worst LLH round trip {worst_m} m");
    }

    #[test]
    fn one_degree_north_of_the_equator() {
        // The meridian arc from 0° to 1° is 110 574.3 m. The ENU coordinate is the chord seen from the
        // tangent plane: about 1.4 m shorter than the arc (d³/24M²), and below the plane by the sagitta
        // d²/(2M) ≈ 965 m, with M = a·(1 − e²) at the equator.
        let frame = LocalEnu::new(Llh::new(0.0, 0.0, 0.0));
        let [e, n, u] = frame.to_enu(&Llh::from_degrees(1.0, 0.0, 0.0));
        let chord_m = libm::sqrt(n * n + u * u);
        assert!(e.abs() < 1e-9);
        assert!(chord_m < 110_574.3 && chord_m > 110_572.0, "chord {chord_m} m");
        assert!((u + 965.0).abs() < 2.0, "up {u} m");
        assert!((n - 110_569.0).abs() < 1.0, "north {n} m");
    }

    #[test]
    fn small_steps_scale_with_the_radii_of_curvature() {
        for origin in origins().iter().take(4) {
            let frame = LocalEnu::new(*origin);
            let d_rad = 1e-6;
            let north = frame.to_enu(&Llh { lat_rad: origin.lat_rad + d_rad, ..*origin });
            let east = frame.to_enu(&Llh { lon_rad: origin.lon_rad + d_rad, ..*origin });
            let m = meridian_radius_m(origin.lat_rad) + origin.alt_m;
            let n_cos = (prime_vertical_radius_m(origin.lat_rad) + origin.alt_m) * libm::cos(origin.lat_rad);
            // First order: M·dφ north and (N + h)·cos φ·dλ east; the cross terms are second order
            // (a few µm for these ~6 m steps: the parallel curves towards the pole).
            assert!((north[1] - m * d_rad).abs() < 1e-5 && north[0].abs() < 1e-5, "{north:?}");
            assert!((east[0] - n_cos * d_rad).abs() < 1e-5 && east[1].abs() < 1e-5, "{east:?}");
        }
    }

    #[test]
    fn a_point_straight_above_the_origin_is_straight_up() {
        for origin in origins() {
            let frame = LocalEnu::new(origin);
            let [e, n, u] = frame.to_enu(&Llh { alt_m: origin.alt_m + 123.0, ..origin });
            assert!(e.abs() < 1e-8 && n.abs() < 1e-8 && (u - 123.0).abs() < 1e-8, "{e} {n} {u}");
            let at_origin = frame.to_enu(&origin);
            assert!(Vector3::from(at_origin).norm() < 1e-8);
        }
    }

    #[test]
    fn ned_vectors_at_the_origin_swap_axes_and_elsewhere_rotate_with_the_vertical() {
        let origin = Llh::from_degrees(43.6629, -79.3957, 100.0);
        let frame = LocalEnu::new(origin);
        let v = frame.ned_at_to_enu(&origin, [1.0, 0.0, 0.0]);
        assert!((Vector3::from(v) - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-12);
        let v = frame.ned_at_to_enu(&origin, [0.0, 2.0, 3.0]);
        assert!((Vector3::from(v) - Vector3::new(2.0, 0.0, -3.0)).norm() < 1e-12);
        // 100 km north on the same meridian, "down" there is tilted back towards the origin by the
        // difference of the normals, Δφ ≈ 0.9°: (0, −sin Δφ, −cos Δφ) in the origin's ENU.
        let far = frame.to_llh([0.0, 100_000.0, 0.0]);
        let down = frame.ned_at_to_enu(&far, [0.0, 0.0, 1.0]);
        let tilt = far.lat_rad - origin.lat_rad;
        assert!(tilt > 0.015 && tilt < 0.017);
        let expected = Vector3::new(0.0, -libm::sin(tilt), -libm::cos(tilt));
        assert!((Vector3::from(down) - expected).norm() < 1e-9, "{down:?}");
        let back = frame.enu_to_ned_at(&far, down);
        assert!((Vector3::from(back) - Vector3::new(0.0, 0.0, 1.0)).norm() < 1e-12);
    }
}
