//! Is a trajectory flyable by this vehicle? Checked before an uploaded trajectory replaces the
//! loaded one, so the vehicle refuses, with a reason, what it could not follow.
//!
//! The check samples the trajectory every `sample_dt_s` and applies the flat map
//! ([`crate::control::flatness`]) at each sample: the collective thrust `m‖a + g e_z‖` must stay
//! below `thrust_fraction` of the rotors' maximum, the tilt `acos(z_b · e_z)` below `max_tilt_rad`
//! (off by default, π: the planned time-optimal slalom passes 100°, pulling down harder than gravity),
//! and the roll and pitch rates below `rate_fraction` (2 by default) times the vehicle's limits:
//! the controllers clamp their commands to the limits, and brief demands past them are flown (the
//! planned time-optimal slalom touches the 10 rad/s pitch limit, the outdoor time-optimal Split-S
//! asks 9.2 rad/s of yaw's 6). The yaw rate is checked only where the
//! tilt is below `yaw_check_tilt_rad`: the heading parametrisation of the flat map is singular when
//! the thrust axis turns horizontal, so at high tilt its yaw rate says more about the map than about
//! the motion (the paper's time-optimal slalom asks 12.6 rad/s there, and the controllers fly it on
//! the clamped 6 rad/s). Drag is not modelled here, which `thrust_fraction` leaves room for. Segment ends are sampled too, so a short segment cannot hide between samples.

use crate::control::flatness::flat_to_attitude;
use crate::trajectory::PiecewisePolynomial;
use crate::vehicle::{GRAVITY_MPS2, VehicleParams};

/// The limits a trajectory is checked against.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FeasibilityLimits {
    /// Largest collective thrust as a fraction of the rotors' maximum.
    pub thrust_fraction: f32,
    /// Largest tilt [rad].
    pub max_tilt_rad: f32,
    /// Largest body rates as a fraction of the vehicle's limits.
    pub rate_fraction: f32,
    /// Below this tilt the yaw rate is checked too [rad].
    pub yaw_check_tilt_rad: f32,
    /// Sampling interval [s].
    pub sample_dt_s: f32,
}

impl Default for FeasibilityLimits {
    fn default() -> Self {
        Self {
            thrust_fraction: 0.9,
            max_tilt_rad: core::f32::consts::PI,
            rate_fraction: 2.0,
            yaw_check_tilt_rad: 45f32.to_radians(),
            sample_dt_s: 0.01,
        }
    }
}

/// Which limit a trajectory breaks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Violation {
    /// It needs more thrust than allowed [N].
    Thrust {
        /// Thrust needed.
        need_n: f32,
        /// Thrust allowed.
        allowed_n: f32,
    },
    /// It tilts further than allowed [rad].
    Tilt {
        /// Tilt needed.
        need_rad: f32,
        /// Tilt allowed.
        allowed_rad: f32,
    },
    /// A body rate exceeds its limit [rad/s].
    Rate {
        /// Body axis, 0 = x (roll), 1 = y (pitch), 2 = z (yaw), FLU.
        axis: usize,
        /// Rate needed (magnitude).
        need_radps: f32,
        /// Rate allowed.
        allowed_radps: f32,
    },
    /// Free fall or a horizontal thrust axis along the heading: no attitude follows it.
    Singular,
}

/// The first place a trajectory breaks a limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Infeasible {
    /// Segment index.
    pub segment: usize,
    /// Trajectory time [s].
    pub time_s: f32,
    /// What is broken.
    pub violation: Violation,
}

impl core::fmt::Display for Infeasible {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "seg {} t={:.2}s: ", self.segment, self.time_s)?;
        match self.violation {
            Violation::Thrust { need_n, allowed_n } => write!(f, "thrust {need_n:.1} N > {allowed_n:.1} N"),
            Violation::Tilt { need_rad, allowed_rad } => {
                write!(f, "tilt {:.0} deg > {:.0} deg", need_rad.to_degrees(), allowed_rad.to_degrees())
            }
            Violation::Rate { axis, need_radps, allowed_radps } => {
                write!(
                    f,
                    "{} rate {need_radps:.1} > {allowed_radps:.1} rad/s",
                    ["roll", "pitch", "yaw"][axis]
                )
            }
            Violation::Singular => f.write_str("free fall (no attitude follows)"),
        }
    }
}

/// Checks `trajectory` against `vehicle` and `limits` (module docs), in one go.
pub fn check(
    trajectory: &PiecewisePolynomial,
    vehicle: &VehicleParams,
    limits: &FeasibilityLimits,
) -> Result<(), Infeasible> {
    let mut checker = Checker::new();
    loop {
        if let Some(verdict) = checker.step(trajectory, vehicle, limits, usize::MAX) {
            return verdict;
        }
    }
}

/// The same check a slice at a time, so a long trajectory does not hold up a control tick:
/// each [`Checker::step`] looks at no more than `budget` samples.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Checker {
    segment: usize,
    sample: usize,
}

impl Checker {
    /// A check from the start.
    pub const fn new() -> Self {
        Self { segment: 0, sample: 0 }
    }

    /// Checks up to `budget` more samples; `Some` once the verdict is known.
    pub fn step(
        &mut self,
        trajectory: &PiecewisePolynomial,
        vehicle: &VehicleParams,
        limits: &FeasibilityLimits,
        budget: usize,
    ) -> Option<Result<(), Infeasible>> {
        let allowed_n = limits.thrust_fraction * vehicle.max_collective_thrust_n();
        let rate_limit = vehicle.max_body_rate_radps * limits.rate_fraction;
        let dt = limits.sample_dt_s.max(1e-4);
        for _ in 0..budget {
            let Some(seg) = trajectory.segment(self.segment) else { return Some(Ok(())) };
            let steps = libm::ceilf(seg.duration_s / dt).max(1.0) as usize;
            let tau = (self.sample as f32 * dt).min(seg.duration_s);
            let segment = self.segment;
            let time_s = trajectory.segment_start_s(segment).unwrap_or(0.0) + tau;
            if self.sample >= steps {
                self.segment += 1;
                self.sample = 0;
            } else {
                self.sample += 1;
            }
            let fail = |violation| Some(Err(Infeasible { segment, time_s, violation }));
            let r = seg.evaluate_local(tau);
            let f = r.acceleration_mps2 + crate::frames::Vec3::new(0.0, 0.0, GRAVITY_MPS2);
            let need_n = vehicle.mass_kg * f.norm();
            if need_n > allowed_n {
                return fail(Violation::Thrust { need_n, allowed_n });
            }
            let Some(flat) = flat_to_attitude(&r) else { return fail(Violation::Singular) };
            let tilt = flat.attitude.tilt_rad();
            if tilt > limits.max_tilt_rad {
                return fail(Violation::Tilt { need_rad: tilt, allowed_rad: limits.max_tilt_rad });
            }
            let axes = if tilt < limits.yaw_check_tilt_rad { 3 } else { 2 };
            for axis in 0..axes {
                let need = flat.body_rate_radps.raw()[axis].abs();
                if need > rate_limit[axis] {
                    return fail(Violation::Rate { axis, need_radps: need, allowed_radps: rate_limit[axis] });
                }
            }
        }
        None
    }
}

/// Longest trajectory an upload may carry [s]: a segment that takes the total past it is invalid.
/// It bounds the feasibility check: 600 s at 10 ms is 60 000 samples.
pub const MAX_UPLOAD_DURATION_S: f32 = 600.0;

/// Largest jumps between consecutive segments that still count as joined: position [m], velocity
/// [m/s], acceleration [m/s²], yaw [rad] (f32 rounding of long segments stays well inside).
pub const JOINT_TOLERANCE: [f32; 4] = [0.01, 0.05, 0.5, 0.01];

/// The first segment that does not join the one before it in position, velocity, acceleration or
/// yaw (within [`JOINT_TOLERANCE`]; yaw modulo 2π, so a wrap at a joint is no jump): a step in the
/// reference the controllers would have to jump.
pub fn first_discontinuity(trajectory: &PiecewisePolynomial) -> Option<usize> {
    let segs = trajectory.segments();
    (1..segs.len()).find(|&i| {
        let a = segs[i - 1].evaluate_local(segs[i - 1].duration_s);
        let b = segs[i].evaluate_local(0.0);
        (a.position_m - b.position_m).norm() > JOINT_TOLERANCE[0]
            || (a.velocity_mps - b.velocity_mps).norm() > JOINT_TOLERANCE[1]
            || (a.acceleration_mps2 - b.acceleration_mps2).norm() > JOINT_TOLERANCE[2]
            || crate::math::wrap_angle_rad(a.yaw_rad - b.yaw_rad).abs() > JOINT_TOLERANCE[3]
    })
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use crate::frames::Vec3;
    use crate::trajectory::{AxisState, MAX_COEFFS, PolySegment, quintic};
    use std::string::ToString;

    fn move_x(distance_m: f32, duration_s: f32) -> PiecewisePolynomial {
        let mut coeffs = [[0.0; MAX_COEFFS]; 4];
        coeffs[0] = quintic(AxisState::rest(0.0), AxisState::rest(distance_m), duration_s);
        coeffs[2][0] = 1.0;
        PiecewisePolynomial::from_segments(&[
            PolySegment::hold(Vec3::new(0.0, 0.0, 1.0), 0.0, 1.0),
            PolySegment { duration_s, coeffs },
        ])
        .unwrap()
    }

    #[test]
    fn a_gentle_move_passes_and_a_violent_one_names_its_limit() {
        let v = VehicleParams::reference();
        let l = FeasibilityLimits::default();
        assert_eq!(check(&move_x(2.0, 3.0), &v, &l), Ok(()));
        // 10 m in 0.6 s: peak acceleration ≈ 5.77·d/T² ≈ 160 m/s², far past 8 g.
        let e = check(&move_x(10.0, 0.6), &v, &l).unwrap_err();
        assert_eq!(e.segment, 1);
        assert!(!matches!(e.violation, Violation::Singular), "{e:?}");
        assert!(e.to_string().starts_with("seg 1 "), "{e}");
    }

    #[test]
    fn tilt_is_checked_before_rates() {
        let v = VehicleParams::reference();
        let strict = FeasibilityLimits { max_tilt_rad: 5f32.to_radians(), ..FeasibilityLimits::default() };
        let e = check(&move_x(2.0, 3.0), &v, &strict).unwrap_err();
        assert!(matches!(e.violation, Violation::Tilt { .. }), "{e:?}");
    }

    #[test]
    fn a_slice_at_a_time_reaches_the_same_verdict() {
        let v = VehicleParams::reference();
        let l = FeasibilityLimits::default();
        for t in [move_x(2.0, 3.0), move_x(10.0, 0.6)] {
            let mut c = Checker::new();
            let mut slices = 0;
            let verdict = loop {
                slices += 1;
                if let Some(v) = c.step(&t, &v, &l, 7) {
                    break v;
                }
            };
            assert_eq!(verdict, check(&t, &v, &l));
            assert!(slices > 3);
        }
    }

    #[test]
    fn a_jump_between_segments_is_found() {
        let t = move_x(2.0, 3.0);
        assert_eq!(first_discontinuity(&t), None);
        let mut segs = [t.segments()[0], t.segments()[1]];
        segs[1].coeffs[1][0] += 0.5;
        let jumped = PiecewisePolynomial::from_segments(&segs).unwrap();
        assert_eq!(first_discontinuity(&jumped), Some(1));
    }

    #[test]
    fn free_fall_is_singular() {
        let mut coeffs = [[0.0; MAX_COEFFS]; 4];
        coeffs[2] = [10.0, 0.0, -0.5 * GRAVITY_MPS2, 0.0, 0.0, 0.0, 0.0, 0.0];
        let t = PiecewisePolynomial::from_segments(&[PolySegment { duration_s: 1.0, coeffs }]).unwrap();
        let e = check(&t, &VehicleParams::reference(), &FeasibilityLimits::default()).unwrap_err();
        assert_eq!(e.violation, Violation::Singular);
    }
}
