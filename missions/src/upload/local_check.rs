//! The vehicle's upload checks, run on the ground before the upload, with the reason in words.
//!
//! The vehicle refuses an uploaded trajectory (CYB_TRAJECTORY_ACK, `docs/protocol.md`) in this order,
//! and [`check_for_upload`] applies the same rules in the same order with the same core code, so a
//! trajectory that passes here is accepted there (given the same [`VehicleParams`] and limits):
//!
//! | rule | vehicle's answer | failed segment |
//! |---|---|---|
//! | no segment | `INVALID` | none |
//! | more than [`MAX_SEGMENTS`] | `TOO_MANY_SEGMENTS` | none |
//! | per segment, in order: a duration not finite and > 0, a non-finite coefficient, or the running total over [`MAX_UPLOAD_DURATION_S`] | `INVALID` | that segment |
//! | a segment that does not join its predecessor ([`first_discontinuity`], within [`JOINT_TOLERANCE`]) | `INVALID` | the later segment |
//! | over a limit of [`feasibility::check`]: thrust, tilt, roll/pitch rate, yaw rate below 45° tilt, or no attitude (free fall) | `INFEASIBLE` | that segment |
//!
//! The limits are the vehicle's parameters: `TRJ_THRUST_FRAC` is
//! [`FeasibilityLimits::thrust_fraction`], `TRJ_MAX_TILT` (degrees) is
//! [`FeasibilityLimits::max_tilt_rad`] and `TRJ_RATE_FRAC` is [`FeasibilityLimits::rate_fraction`];
//! their defaults are [`FeasibilityLimits::default`]. The rest of [`FeasibilityLimits`] is not a
//! parameter: the vehicle uses the default.
//!
//! On the wire the segments travel in NED with yaw from north (`cyb_protocol::trajectory_wire`);
//! the yaw constant `π/2 − c₀` is rounded there, which moves yaw by at most a few `f32` ulps.

use cyb_core::control::flatness::MIN_THRUST_ACCEL_MPS2;
use cyb_core::graph::Trajectory;
use cyb_core::trajectory::feasibility::{
    self, FeasibilityLimits, Infeasible, JOINT_TOLERANCE, Violation, first_discontinuity,
};
use cyb_core::trajectory::{MAX_SEGMENTS, PiecewisePolynomial, PolySegment, TrajectoryError};
use cyb_core::vehicle::VehicleParams;
use std::fmt;

/// Longest trajectory the vehicle accepts [s]: a segment that takes the running total past it is
/// `INVALID` (the core's constant, which the vehicle's upload uses).
pub use cyb_core::trajectory::feasibility::MAX_UPLOAD_DURATION_S;

/// Names of the core's axes, in order.
const AXIS_NAMES: [&str; 4] = ["x", "y", "z", "yaw"];
/// Names of the body rate axes (FLU), in order.
const RATE_NAMES: [&str; 3] = ["roll", "pitch", "yaw"];

/// The answer the vehicle gives an upload that fails a check (its `CYB_TRAJECTORY_RESULT`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VehicleVerdict {
    /// `INVALID`.
    Invalid,
    /// `TOO_MANY_SEGMENTS`.
    TooManySegments,
    /// `INFEASIBLE`.
    Infeasible,
}

/// How far the two sides of a joint are apart.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointJumps {
    /// Position [m].
    pub position_m: f32,
    /// Velocity [m/s].
    pub velocity_mps: f32,
    /// Acceleration [m/s²].
    pub acceleration_mps2: f32,
    /// Yaw, wrapped to `[−π, π]` [rad].
    pub yaw_rad: f32,
}

impl JointJumps {
    /// The jumps at the joint where `after` follows `before`.
    fn between(before: &PolySegment, after: &PolySegment) -> Self {
        let a = before.evaluate_local(before.duration_s);
        let b = after.evaluate_local(0.0);
        Self {
            position_m: (a.position_m - b.position_m).norm(),
            velocity_mps: (a.velocity_mps - b.velocity_mps).norm(),
            acceleration_mps2: (a.acceleration_mps2 - b.acceleration_mps2).norm(),
            yaw_rad: cyb_core::math::wrap_angle_rad(a.yaw_rad - b.yaw_rad).abs(),
        }
    }
}

/// The limits a feasibility violation is measured against, for the message.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AppliedLimits {
    /// `TRJ_THRUST_FRAC`.
    pub thrust_fraction: f32,
    /// The rotors' maximum collective thrust [N].
    pub max_collective_thrust_n: f32,
    /// `TRJ_RATE_FRAC`.
    pub rate_fraction: f32,
    /// The vehicle's body rate limits, roll, pitch, yaw (FLU) [rad/s].
    pub vehicle_rate_limit_radps: [f32; 3],
    /// Below this tilt the yaw rate is checked [rad].
    pub yaw_check_tilt_rad: f32,
}

/// Why the vehicle would refuse an upload. The message ([`fmt::Display`]) says where and why in words.
#[derive(Clone, Debug, PartialEq)]
pub enum UploadCheckError {
    /// No segment at all.
    NoSegments,
    /// More segments than the vehicle holds.
    TooManySegments {
        /// Segments given.
        count: usize,
    },
    /// A duration that is not finite and > 0.
    InvalidDuration {
        /// Segment index.
        segment: usize,
        /// The duration [s].
        duration_s: f32,
    },
    /// A NaN or infinite coefficient.
    NonFiniteCoefficient {
        /// Segment index.
        segment: usize,
        /// 0 = x, 1 = y, 2 = z, 3 = yaw.
        axis: usize,
        /// Power of τ.
        power: usize,
        /// The coefficient.
        value: f32,
    },
    /// The running total passes [`MAX_UPLOAD_DURATION_S`].
    TooLong {
        /// Segment index.
        segment: usize,
        /// Duration of segments `0..=segment` [s].
        total_s: f32,
    },
    /// A segment that does not start where its predecessor ends.
    Discontinuity {
        /// Index of the later segment.
        segment: usize,
        /// Time of the joint [s].
        at_s: f32,
        /// Where the later segment starts, world ENU [m].
        position_enu_m: [f32; 3],
        /// The jumps.
        jumps: JointJumps,
    },
    /// Over a feasibility limit.
    Infeasible {
        /// Where and what, as the vehicle reports it.
        at: Infeasible,
        /// Where the reference is at that time, world ENU [m].
        position_enu_m: [f32; 3],
        /// The limits it breaks.
        limits: AppliedLimits,
    },
}

impl UploadCheckError {
    /// The vehicle's answer to this upload.
    pub fn vehicle_verdict(&self) -> VehicleVerdict {
        match self {
            Self::TooManySegments { .. } => VehicleVerdict::TooManySegments,
            Self::Infeasible { .. } => VehicleVerdict::Infeasible,
            _ => VehicleVerdict::Invalid,
        }
    }

    /// The `failed_segment` of the vehicle's ACK (`None` where it sends 65535).
    pub fn failed_segment(&self) -> Option<usize> {
        match *self {
            Self::NoSegments | Self::TooManySegments { .. } => None,
            Self::InvalidDuration { segment, .. }
            | Self::NonFiniteCoefficient { segment, .. }
            | Self::TooLong { segment, .. }
            | Self::Discontinuity { segment, .. } => Some(segment),
            Self::Infeasible { at, .. } => Some(at.segment),
        }
    }
}

/// Checks `segments` as the vehicle will on upload (module docs), against `vehicle` and `limits`
/// (the vehicle's `TRJ_*` parameters; see the module docs).
pub fn check_for_upload(
    segments: &[PolySegment],
    vehicle: &VehicleParams,
    limits: &FeasibilityLimits,
) -> Result<(), UploadCheckError> {
    if segments.is_empty() {
        return Err(UploadCheckError::NoSegments);
    }
    if segments.len() > MAX_SEGMENTS {
        return Err(UploadCheckError::TooManySegments { count: segments.len() });
    }
    let trajectory = staged(segments)?;
    if let Some(segment) = first_discontinuity(&trajectory) {
        let (before, after) = (&segments[segment - 1], &segments[segment]);
        let p = after.evaluate_local(0.0).position_m;
        return Err(UploadCheckError::Discontinuity {
            segment,
            at_s: trajectory.segment_start_s(segment).unwrap_or(0.0),
            position_enu_m: [p.x(), p.y(), p.z()],
            jumps: JointJumps::between(before, after),
        });
    }
    feasibility::check(&trajectory, vehicle, limits).map_err(|at| {
        let segment = &segments[at.segment];
        let start_s = trajectory.segment_start_s(at.segment).unwrap_or(0.0);
        let p = segment.evaluate_local((at.time_s - start_s).clamp(0.0, segment.duration_s)).position_m;
        let rate = vehicle.max_body_rate_radps;
        UploadCheckError::Infeasible {
            at,
            position_enu_m: [p.x(), p.y(), p.z()],
            limits: AppliedLimits {
                thrust_fraction: limits.thrust_fraction,
                max_collective_thrust_n: vehicle.max_collective_thrust_n(),
                rate_fraction: limits.rate_fraction,
                vehicle_rate_limit_radps: [rate.x, rate.y, rate.z],
                yaw_check_tilt_rad: limits.yaw_check_tilt_rad,
            },
        }
    })
}

/// The segments pushed one by one as they arrive on the vehicle: each is checked by the core's
/// `try_push`, then the running total against [`MAX_UPLOAD_DURATION_S`] (the vehicle checks the
/// total first; both refusals are `INVALID` at the same segment, and a bad duration is the clearer
/// reason). `segments.len() ≤ MAX_SEGMENTS`.
fn staged(segments: &[PolySegment]) -> Result<PiecewisePolynomial, UploadCheckError> {
    let mut trajectory = PiecewisePolynomial::new();
    for (segment, s) in segments.iter().enumerate() {
        trajectory.try_push(*s).map_err(|e| match e {
            TrajectoryError::NonFiniteCoefficient { axis, power, .. } => {
                UploadCheckError::NonFiniteCoefficient { segment, axis, power, value: s.coeffs[axis][power] }
            }
            TrajectoryError::CapacityFull { .. } => {
                UploadCheckError::TooManySegments { count: segments.len() }
            }
            // `InvalidDuration`, and the sample errors a polynomial does not raise.
            _ => UploadCheckError::InvalidDuration { segment, duration_s: s.duration_s },
        })?;
        // The same f32 sum as the vehicle's `staging.duration_s() + duration_s`.
        let total_s = trajectory.duration_s();
        if total_s > MAX_UPLOAD_DURATION_S {
            return Err(UploadCheckError::TooLong { segment, total_s });
        }
    }
    Ok(trajectory)
}

impl std::error::Error for UploadCheckError {}

impl fmt::Display for UploadCheckError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoSegments => {
                f.write_str("the trajectory has no segments: the vehicle refuses an empty upload")
            }
            Self::TooManySegments { count } => {
                write!(f, "{count} segments: the vehicle holds at most {MAX_SEGMENTS}")
            }
            Self::InvalidDuration { segment, duration_s } => {
                write!(f, "segment {segment}: duration {duration_s} s: must be a finite number > 0 s")
            }
            Self::NonFiniteCoefficient { segment, axis, power, value } => {
                let axis = AXIS_NAMES.get(*axis).copied().unwrap_or("?");
                write!(
                    f,
                    "segment {segment}: the coefficient of τ^{power} on {axis} is {value}: every coefficient must be finite"
                )
            }
            Self::TooLong { segment, total_s } => write!(
                f,
                "segment {segment} brings the total duration to {total_s:.1} s, over the {MAX_UPLOAD_DURATION_S} s the vehicle accepts"
            ),
            Self::Discontinuity { segment, at_s, position_enu_m, jumps } => {
                write!(f, "segment {segment} ")?;
                write_where(f, *at_s, position_enu_m)?;
                write!(f, " does not join segment {}:", segment.saturating_sub(1))?;
                write_jumps(f, jumps)
            }
            Self::Infeasible { at, position_enu_m, limits } => {
                write!(f, "segment {} ", at.segment)?;
                write_where(f, at.time_s, position_enu_m)?;
                f.write_str(": ")?;
                write_violation(f, &at.violation, limits)
            }
        }
    }
}

/// `at t = 1.23 s (ENU [x, y, z] m)`.
fn write_where(f: &mut fmt::Formatter<'_>, t_s: f32, p: &[f32; 3]) -> fmt::Result {
    write!(f, "at t = {t_s:.2} s (ENU [{:.2}, {:.2}, {:.2}] m)", p[0], p[1], p[2])
}

/// The jumps over their tolerance, e.g. ` position jumps 0.500 m (at most 0.01 m), yaw jumps …`.
fn write_jumps(f: &mut fmt::Formatter<'_>, j: &JointJumps) -> fmt::Result {
    let jumps = [
        ("position", j.position_m, JOINT_TOLERANCE[0], "m"),
        ("velocity", j.velocity_mps, JOINT_TOLERANCE[1], "m/s"),
        ("acceleration", j.acceleration_mps2, JOINT_TOLERANCE[2], "m/s²"),
        ("yaw", j.yaw_rad, JOINT_TOLERANCE[3], "rad"),
    ];
    let mut separator = " ";
    for (what, jump, tolerance, unit) in jumps {
        if jump > tolerance {
            write!(f, "{separator}{what} jumps {jump:.3} {unit} (at most {tolerance} {unit})")?;
            separator = ", ";
        }
    }
    Ok(())
}

/// What is over which limit, naming the parameter that sets it.
fn write_violation(f: &mut fmt::Formatter<'_>, violation: &Violation, l: &AppliedLimits) -> fmt::Result {
    match *violation {
        Violation::Thrust { need_n, allowed_n } => write!(
            f,
            "thrust {need_n:.1} N > {allowed_n:.1} N allowed (TRJ_THRUST_FRAC {:.2} of the rotors' maximum {:.1} N)",
            l.thrust_fraction, l.max_collective_thrust_n
        ),
        Violation::Tilt { need_rad, allowed_rad } => write!(
            f,
            "tilt {:.1} deg > {:.1} deg allowed (TRJ_MAX_TILT)",
            need_rad.to_degrees(),
            allowed_rad.to_degrees()
        ),
        Violation::Rate { axis, need_radps, allowed_radps } => {
            let name = RATE_NAMES.get(axis).copied().unwrap_or("?");
            let limit = l.vehicle_rate_limit_radps.get(axis).copied().unwrap_or(f32::NAN);
            write!(
                f,
                "{name} rate {need_radps:.1} rad/s > {allowed_radps:.1} rad/s allowed (TRJ_RATE_FRAC {:.2} × the vehicle's {name} rate limit {limit:.1} rad/s",
                l.rate_fraction
            )?;
            if axis == 2 {
                write!(f, "; yaw is checked below {:.0} deg of tilt", l.yaw_check_tilt_rad.to_degrees())?;
            }
            f.write_str(")")
        }
        Violation::Singular => write!(
            f,
            "no attitude follows the reference: free fall (thrust acceleration ‖a + g·e_z‖ below {MIN_THRUST_ACCEL_MPS2} m/s²) or a horizontal thrust axis along the heading (no parameter allows this)"
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cyb_core::frames::Vec3;

    fn hold(x: f32, duration_s: f32) -> PolySegment {
        PolySegment::hold(Vec3::new(x, 0.0, 1.0), 0.0, duration_s)
    }

    fn check(segments: &[PolySegment]) -> Result<(), UploadCheckError> {
        check_for_upload(segments, &VehicleParams::reference(), &FeasibilityLimits::default())
    }

    #[test]
    fn counts_are_checked_first() {
        assert_eq!(check(&[]), Err(UploadCheckError::NoSegments));
        let many = vec![hold(0.0, 0.1); MAX_SEGMENTS + 1];
        let e = check(&many).unwrap_err();
        assert_eq!(e.vehicle_verdict(), VehicleVerdict::TooManySegments);
        assert_eq!(e.to_string(), "129 segments: the vehicle holds at most 128");
        assert_eq!(check(&vec![hold(0.0, 0.1); MAX_SEGMENTS]), Ok(()));
    }

    #[test]
    fn a_bad_duration_names_its_segment() {
        let e = check(&[hold(0.0, 1.0), hold(0.0, -1.0)]).unwrap_err();
        assert_eq!(e, UploadCheckError::InvalidDuration { segment: 1, duration_s: -1.0 });
        assert_eq!(e.failed_segment(), Some(1));
        assert_eq!(e.to_string(), "segment 1: duration -1 s: must be a finite number > 0 s");
        let e = check(&[hold(0.0, f32::INFINITY)]).unwrap_err();
        assert!(matches!(e, UploadCheckError::InvalidDuration { segment: 0, .. }), "{e}");
    }

    #[test]
    fn the_total_is_checked_as_it_grows() {
        let e = check(&[hold(0.0, 300.0), hold(0.0, 300.0)]);
        assert_eq!(e, Ok(()), "exactly 600 s is allowed");
        let e = check(&[hold(0.0, 300.0), hold(0.0, 300.0), hold(0.0, 0.5), hold(0.0, f32::NAN)]);
        assert_eq!(e, Err(UploadCheckError::TooLong { segment: 2, total_s: 600.5 }));
    }

    #[test]
    fn the_jumps_named_are_those_over_tolerance() {
        let mut b = hold(0.5, 1.0);
        b.coeffs[3][0] = 0.005; // within the yaw tolerance
        let e = check(&[hold(0.0, 2.0), b]).unwrap_err();
        assert_eq!(e.failed_segment(), Some(1));
        assert_eq!(
            e.to_string(),
            "segment 1 at t = 2.00 s (ENU [0.50, 0.00, 1.00] m) does not join segment 0: position jumps 0.500 m (at most 0.01 m)"
        );
    }

    #[test]
    fn free_fall_says_why() {
        let mut coeffs = [[0.0; 8]; 4];
        coeffs[2] = [10.0, 0.0, -0.5 * cyb_core::vehicle::GRAVITY_MPS2, 0.0, 0.0, 0.0, 0.0, 0.0];
        let e = check(&[PolySegment { duration_s: 1.0, coeffs }]).unwrap_err();
        assert_eq!(e.vehicle_verdict(), VehicleVerdict::Infeasible);
        assert!(e.to_string().contains("free fall"), "{e}");
    }
}
