//! RTK GNSS as a receiver reports it: a WGS-84 position and a NED velocity of the body origin, with
//! white noise and a fixed latency.
//!
//! The simulator's world is the [`LocalEnu`] frame at [`GnssConfig::origin`]. Noise is added in the
//! world, in metres, and the noisy point is then converted to geodetic coordinates; the velocity is
//! rotated into the NED triad at that point:
//!
//! ```text
//! p̂ = p + n_p,   n_p ~ N(0, σ_p²) per world axis      fix.position     = LocalEnu(origin).to_llh(p̂)
//! v̂ = v + n_v,   n_v ~ N(0, σ_v²) per world axis      fix.velocity_ned = R_p̂·R₀ᵀ·v̂ as [n, e, d]
//! ```
//!
//! The fix is RTK fixed, stamped with the sample time, and reports the configured noise as its
//! accuracies: horizontal `√2·σ_p` (2-D RMS), vertical `σ_p`, speed `σ_v`. A
//! [`GnssAdapter`](cyb_core::sensors::GnssAdapter) at the same origin turns it back into the world.

use super::channel::SensorModel;
use super::timing::SensorTiming;
use crate::noise::{NoiseSource, NoiseStream};
use crate::truth::Truth;
use cyb_core::geodesy::{Llh, LocalEnu};
use cyb_core::types::{GnssFix, GnssFixType};

/// GNSS settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GnssConfig {
    /// Rate and latency (default 10 Hz, 50 ms; disabled in [`SensorsConfig::default`](super::SensorsConfig)).
    pub timing: SensorTiming,
    /// Position 1-σ per axis [m] (default 2 cm).
    pub position_std_m: f64,
    /// Velocity 1-σ per axis [m/s] (default 5 cm/s).
    pub velocity_std_mps: f64,
    /// Geodetic point of the world origin (default 43.6629° N, 79.3957° W, 100 m above the ellipsoid).
    pub origin: Llh,
    /// Satellites the fix reports (default 20).
    pub satellites: u8,
}

impl Default for GnssConfig {
    fn default() -> Self {
        Self {
            timing: SensorTiming::new(10.0, 0.05),
            position_std_m: 0.02,
            velocity_std_mps: 0.05,
            origin: Llh::from_degrees(43.6629, -79.3957, 100.0),
            satellites: 20,
        }
    }
}

/// The GNSS model.
#[derive(Clone, Debug)]
pub struct Gnss {
    config: GnssConfig,
    frame: LocalEnu,
    noise: NoiseStream,
}

impl Gnss {
    /// GNSS with the GNSS stream of `seed`.
    pub fn new(config: &GnssConfig, seed: u64) -> Self {
        Self {
            config: *config,
            frame: LocalEnu::new(config.origin),
            noise: NoiseStream::new(seed, NoiseSource::Gnss),
        }
    }

    /// The world frame the fixes are generated from.
    pub fn frame(&self) -> &LocalEnu {
        &self.frame
    }
}

impl SensorModel for Gnss {
    type Sample = GnssFix;

    fn measure(&mut self, truth: &Truth) -> GnssFix {
        let c = &self.config;
        let p = truth.position_m + self.noise.gaussian3_iso(c.position_std_m);
        let v = truth.velocity_mps + self.noise.gaussian3_iso(c.velocity_std_mps);
        let position = self.frame.to_llh(p.into());
        let v_ned = self.frame.enu_to_ned_at(&position, v.into());
        GnssFix {
            time: truth.time,
            position,
            velocity_ned_mps: v_ned.map(|x| x as f32),
            horizontal_accuracy_m: (c.position_std_m * core::f64::consts::SQRT_2) as f32,
            vertical_accuracy_m: c.position_std_m as f32,
            speed_accuracy_mps: c.velocity_std_mps as f32,
            fix: GnssFixType::RtkFixed,
            satellites: c.satellites,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cyb_core::sensors::GnssAdapter;
    use cyb_core::time::TimeUs;
    use cyb_core::types::MAX_ROTORS;
    use nalgebra::{UnitQuaternion, Vector3};

    fn truth(position_m: Vector3<f64>, velocity_mps: Vector3<f64>) -> Truth {
        Truth {
            time: TimeUs(100_000),
            position_m,
            velocity_mps,
            attitude: UnitQuaternion::identity(),
            body_rate_radps: Vector3::zeros(),
            acceleration_mps2: Vector3::zeros(),
            specific_force_body_mps2: Vector3::zeros(),
            rotor_speed_radps: [0.0; MAX_ROTORS],
            rotor_count: 4,
            thrust_n: 0.0,
            wind_mps: Vector3::zeros(),
            battery: Default::default(),
        }
    }

    #[test]
    fn a_noiseless_fix_is_the_truth_in_geodetic_coordinates_and_ned() {
        let config = GnssConfig { position_std_m: 0.0, velocity_std_mps: 0.0, ..GnssConfig::default() };
        let mut gnss = Gnss::new(&config, 3);
        let at_origin = gnss.measure(&truth(Vector3::zeros(), Vector3::new(1.0, 2.0, 3.0)));
        let frame = LocalEnu::new(config.origin);
        assert!(Vector3::from(frame.to_enu(&at_origin.position)).norm() < 1e-8);
        assert!((at_origin.position.alt_m - 100.0).abs() < 1e-8);
        assert!((Vector3::from(at_origin.velocity_ned_mps) - Vector3::new(2.0, 1.0, -3.0)).norm() < 1e-6);
        assert_eq!(at_origin.fix, GnssFixType::RtkFixed);
        assert_eq!(at_origin.time, TimeUs(100_000));

        let p = Vector3::new(30.0, -20.0, 5.0);
        let fix = gnss.measure(&truth(p, Vector3::new(0.5, 0.0, 0.0)));
        // 30 m east and 20 m south of the origin: the longitude grows, the latitude shrinks.
        assert!(fix.position.lat_rad < config.origin.lat_rad && fix.position.lon_rad > config.origin.lon_rad);
        let odom = GnssAdapter::new(Some(config.origin)).convert(&fix).unwrap();
        assert!((odom.position_m.into_raw().cast::<f64>() - p).norm() < 1e-5);
    }

    #[test]
    fn far_from_the_origin_the_adapter_recovers_the_world_position_and_velocity() {
        // 40 km out the local vertical is tilted by about 0.36° from the world's: a receiver's NED
        // velocity differs from the world ENU one, and only the full rotation gives it back.
        let config = GnssConfig { position_std_m: 0.0, velocity_std_mps: 0.0, ..GnssConfig::default() };
        let mut gnss = Gnss::new(&config, 3);
        let (p, v) = (Vector3::new(-25_000.0, 31_000.0, 800.0), Vector3::new(10.0, -4.0, 2.0));
        let fix = gnss.measure(&truth(p, v));
        let swapped =
            Vector3::new(fix.velocity_ned_mps[1], fix.velocity_ned_mps[0], -fix.velocity_ned_mps[2]);
        assert!((swapped.cast::<f64>() - v).norm() > 0.05, "the naive axis swap is visibly wrong");
        let odom = GnssAdapter::new(Some(config.origin)).convert(&fix).unwrap();
        // f32 world position: a few mm of rounding at 40 km.
        assert!((odom.position_m.into_raw().cast::<f64>() - p).norm() < 0.01);
        assert!((odom.velocity_mps.unwrap().into_raw().cast::<f64>() - v).norm() < 1e-5);
    }
}
