//! A GNSS receiver's navigation solution, as the receiver reports it: geodetic position, NED
//! velocity and the receiver's own accuracy estimates. The
//! [`GnssAdapter`](crate::sensors::GnssAdapter) turns it into a world-frame [`Odometry`](super::Odometry).

use crate::geodesy::Llh;
use crate::time::TimeUs;

/// Quality of a receiver's position solution, worst to best (the order is meaningful: `a < b` means
/// `a` is the worse fix).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub enum GnssFixType {
    /// No position solution; every other field of the fix is meaningless.
    #[default]
    NoFix,
    /// Stand-alone 3-D fix (metre level).
    Fix3d,
    /// RTK with float ambiguities (decimetre level).
    RtkFloat,
    /// RTK with fixed integer ambiguities (centimetre level).
    RtkFixed,
}

/// One receiver solution.
///
/// Receivers report velocity in the local **NED** triad at the antenna (north, east, down), not in
/// the flight core's ENU world; the [`GnssAdapter`](crate::sensors::GnssAdapter) is the one place
/// that converts it.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct GnssFix {
    /// Time the solution is valid at (the measurement epoch, not its arrival).
    pub time: TimeUs,
    /// Antenna position on WGS-84 (ellipsoidal height).
    pub position: Llh,
    /// Velocity in the local NED triad at `position`: `[north, east, down]` [m/s].
    pub velocity_ned_mps: [f32; 3],
    /// Horizontal 1-σ accuracy as a 2-D RMS radius, `√(σ_e² + σ_n²)` [m].
    pub horizontal_accuracy_m: f32,
    /// Vertical 1-σ accuracy [m].
    pub vertical_accuracy_m: f32,
    /// Velocity 1-σ accuracy per axis [m/s].
    pub speed_accuracy_mps: f32,
    /// Solution quality.
    pub fix: GnssFixType,
    /// Satellites used in the solution.
    pub satellites: u8,
}
