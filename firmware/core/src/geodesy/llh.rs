//! Geodetic coordinates on the WGS-84 ellipsoid.

/// A geodetic position: latitude, longitude and height on the WGS-84 ellipsoid.
///
/// `alt_m` is the *ellipsoidal* height (what a receiver calls "height above ellipsoid"), not the
/// height above mean sea level; the two differ by the geoid undulation, up to ±100 m.
///
/// `f64` throughout: in `f32` one ulp of latitude is about 0.5 m on the ground.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Llh {
    /// Geodetic latitude, positive north, in [−π/2, π/2] [rad].
    pub lat_rad: f64,
    /// Longitude, positive east of Greenwich [rad].
    pub lon_rad: f64,
    /// Height above the WGS-84 ellipsoid, along its normal [m].
    pub alt_m: f64,
}

impl Llh {
    /// From latitude and longitude in radians and the ellipsoidal height in metres.
    pub const fn new(lat_rad: f64, lon_rad: f64, alt_m: f64) -> Self {
        Self { lat_rad, lon_rad, alt_m }
    }

    /// From latitude and longitude in degrees and the ellipsoidal height in metres.
    pub fn from_degrees(lat_deg: f64, lon_deg: f64, alt_m: f64) -> Self {
        Self::new(lat_deg.to_radians(), lon_deg.to_radians(), alt_m)
    }

    /// Latitude [deg].
    pub fn lat_deg(&self) -> f64 {
        self.lat_rad.to_degrees()
    }

    /// Longitude [deg].
    pub fn lon_deg(&self) -> f64 {
        self.lon_rad.to_degrees()
    }

    /// True when every component is finite and the latitude lies in [−π/2, π/2].
    pub fn is_valid(&self) -> bool {
        self.lat_rad.is_finite()
            && self.lon_rad.is_finite()
            && self.alt_m.is_finite()
            && self.lat_rad.abs() <= core::f64::consts::FRAC_PI_2
    }
}
