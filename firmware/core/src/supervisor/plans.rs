//! The plans the vehicle makes itself: takeoff, hold, land and the transfer to an uploaded
//! trajectory's start. Each is a short [`PiecewisePolynomial`] of quintic segments
//! ([`crate::trajectory::quintic`]) that starts from the reference the vehicle is flying, so every
//! mode change is bumpless: position, velocity and acceleration are continuous across it.
//!
//! - **Brake**: from the current reference state to rest, over `T = max(T_min, 1.5‖v‖/a_brake)`,
//!   stopping `‖v‖T/2` further on.
//! - **Rest to rest**: a minimum-jerk move over distance `d` with peak speed `v_max`,
//!   `T = max(T_min, 15d/(8 v_max))`; yaw turns the short way round in the same time.
//! - **Hold** is a brake and then a resting segment; the sampler holds the end point for ever.

use crate::frames::Vec3;
use crate::graph::Trajectory;
use crate::trajectory::{
    AxisState, MAX_COEFFS, PEAK_SPEED_FACTOR, PiecewisePolynomial, PolySegment, TrajectoryError, quintic,
};
use crate::types::FlatOutput;

/// Shortest duration of any onboard segment [s].
pub const MIN_SEGMENT_S: f32 = 0.5;
/// Deceleration a brake is planned for [m/s²].
pub const BRAKE_DECEL_MPS2: f32 = 3.0;
/// Below this speed and acceleration a reference counts as at rest, and no brake is planned.
const AT_REST_MPS: f32 = 0.02;
const AT_REST_MPS2: f32 = 0.05;
/// Length of the resting segment that ends a hold or a landing [s].
const REST_S: f32 = 1.0;

/// The limits onboard plans respect.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanLimits {
    /// Peak vertical speed of a takeoff [m/s].
    pub takeoff_speed_mps: f32,
    /// Peak vertical speed of a landing [m/s].
    pub land_speed_mps: f32,
    /// Peak speed of the transfer to a trajectory's start [m/s].
    pub transfer_speed_mps: f32,
}

fn is_at_rest(r: &FlatOutput) -> bool {
    r.velocity_mps.norm() < AT_REST_MPS
        && r.acceleration_mps2.norm() < AT_REST_MPS2
        && r.yaw_rate_radps.abs() < 0.01
}

/// The segment that brings `from` to rest (module docs).
fn brake(from: &FlatOutput) -> PolySegment {
    let speed = from.velocity_mps.norm();
    let t = MIN_SEGMENT_S.max(1.5 * speed / BRAKE_DECEL_MPS2);
    let stop = from.position_m + from.velocity_mps * (0.5 * t);
    let mut coeffs = [[0.0; MAX_COEFFS]; 4];
    for (axis, c) in coeffs.iter_mut().take(3).enumerate() {
        let s0 = AxisState {
            p: from.position_m.raw()[axis],
            v: from.velocity_mps.raw()[axis],
            a: from.acceleration_mps2.raw()[axis],
        };
        *c = quintic(s0, AxisState::rest(stop.raw()[axis]), t);
    }
    let yaw0 = AxisState { p: from.yaw_rad, v: from.yaw_rate_radps, a: from.yaw_accel_radps2 };
    let yaw_stop = from.yaw_rad + 0.5 * t * from.yaw_rate_radps;
    coeffs[3] = quintic(yaw0, AxisState::rest(yaw_stop), t);
    PolySegment { duration_s: t, coeffs }
}

/// `angle` moved by a multiple of 2π to within π of `near`.
fn unwrap_near(angle: f32, near: f32) -> f32 {
    near + crate::math::wrap_angle_rad(angle - near)
}

/// The plan being built, with its end state.
struct Builder {
    plan: PiecewisePolynomial,
}

impl Builder {
    fn new() -> Self {
        Self { plan: PiecewisePolynomial::new() }
    }
    fn push(&mut self, s: PolySegment) -> Result<(), TrajectoryError> {
        self.plan.try_push(s)
    }
    fn end(&self) -> FlatOutput {
        self.plan.evaluate(self.plan.duration_s())
    }
    /// Brakes from `from` unless it is already at rest; returns the resting state.
    fn brake_from(&mut self, from: &FlatOutput) -> Result<FlatOutput, TrajectoryError> {
        if is_at_rest(from) {
            return Ok(FlatOutput::hover(from.position_m, from.yaw_rad));
        }
        self.push(brake(from))?;
        Ok(self.end())
    }
    fn rest(&mut self, at: &FlatOutput) -> Result<(), TrajectoryError> {
        self.push(PolySegment::hold(at.position_m, at.yaw_rad, REST_S))
    }
}

/// Climb `height_m` straight up from `from` (at rest on the ground), then rest.
pub fn takeoff(
    from: &FlatOutput,
    height_m: f32,
    limits: &PlanLimits,
) -> Result<PiecewisePolynomial, TrajectoryError> {
    let mut b = Builder::new();
    let top = from.position_m + Vec3::new(0.0, 0.0, height_m);
    b.push(rest_to(from, &FlatOutput::hover(top, from.yaw_rad), limits.takeoff_speed_mps))?;
    let end = b.end();
    b.rest(&end)?;
    Ok(b.plan)
}

/// Stop where the reference `from` can stop, and stay there.
pub fn hold(from: &FlatOutput) -> Result<PiecewisePolynomial, TrajectoryError> {
    let mut b = Builder::new();
    let stopped = b.brake_from(from)?;
    b.rest(&stopped)?;
    Ok(b.plan)
}

/// Stop, descend vertically to the floor (`ground_z_m`), and rest on it.
pub fn land(
    from: &FlatOutput,
    ground_z_m: f32,
    limits: &PlanLimits,
) -> Result<PiecewisePolynomial, TrajectoryError> {
    let mut b = Builder::new();
    let stopped = b.brake_from(from)?;
    let floor = Vec3::new(stopped.position_m.x(), stopped.position_m.y(), ground_z_m);
    b.push(rest_to(&stopped, &FlatOutput::hover(floor, stopped.yaw_rad), limits.land_speed_mps))?;
    let end = b.end();
    b.rest(&end)?;
    Ok(b.plan)
}

/// Stop, then fly to `target` (a trajectory's start) and arrive in its state ([`rest_to`]).
pub fn transfer(
    from: &FlatOutput,
    target: &FlatOutput,
    limits: &PlanLimits,
) -> Result<PiecewisePolynomial, TrajectoryError> {
    let mut b = Builder::new();
    let stopped = b.brake_from(from)?;
    b.push(rest_to(&stopped, target, limits.transfer_speed_mps))?;
    Ok(b.plan)
}

/// From rest at `from` to `target`'s whole state (position, velocity, acceleration, yaw and its
/// rate), so a trajectory that starts moving is joined without a step; with `target` at rest it is
/// the minimum-jerk move of the module docs. The duration is the longer of the rest-to-rest move at
/// `v_max_mps` and the time to reach the target's speed `V` at the
/// braking deceleration, `2V/a_brake`. A start that moves fast close to the hold point makes the
/// quintic swing back before it runs up; the caller checks the plan's feasibility.
fn rest_to(from: &FlatOutput, target: &FlatOutput, v_max_mps: f32) -> PolySegment {
    let d = (target.position_m - from.position_m).norm();
    let v = v_max_mps.max(1e-3);
    let t =
        MIN_SEGMENT_S.max(PEAK_SPEED_FACTOR * d / v).max(2.0 * target.velocity_mps.norm() / BRAKE_DECEL_MPS2);
    let mut coeffs = [[0.0; MAX_COEFFS]; 4];
    for (axis, c) in coeffs.iter_mut().take(3).enumerate() {
        let end = AxisState {
            p: target.position_m.raw()[axis],
            v: target.velocity_mps.raw()[axis],
            a: target.acceleration_mps2.raw()[axis],
        };
        *c = quintic(AxisState::rest(from.position_m.raw()[axis]), end, t);
    }
    let yaw_end = AxisState {
        p: unwrap_near(target.yaw_rad, from.yaw_rad),
        v: target.yaw_rate_radps,
        a: target.yaw_accel_radps2,
    };
    coeffs[3] = quintic(AxisState::rest(from.yaw_rad), yaw_end, t);
    PolySegment { duration_s: t, coeffs }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LIMITS: PlanLimits =
        PlanLimits { takeoff_speed_mps: 0.7, land_speed_mps: 0.5, transfer_speed_mps: 1.0 };

    fn moving() -> FlatOutput {
        FlatOutput {
            position_m: Vec3::new(1.0, 2.0, 1.5),
            velocity_mps: Vec3::new(4.0, -1.0, 0.5),
            acceleration_mps2: Vec3::new(-2.0, 0.0, 1.0),
            yaw_rad: 0.3,
            yaw_rate_radps: 0.5,
            ..FlatOutput::default()
        }
    }

    fn assert_continuous(plan: &PiecewisePolynomial, from: &FlatOutput) {
        let s = plan.evaluate(0.0);
        assert!((s.position_m - from.position_m).norm() < 1e-4);
        assert!((s.velocity_mps - from.velocity_mps).norm() < 1e-4);
        assert!((s.acceleration_mps2 - from.acceleration_mps2).norm() < 1e-3);
        assert!((s.yaw_rad - from.yaw_rad).abs() < 1e-5);
    }

    fn max_speed(plan: &PiecewisePolynomial) -> f32 {
        (0..=1000)
            .map(|k| plan.evaluate(plan.duration_s() * k as f32 / 1000.0).velocity_mps.norm())
            .fold(0.0, f32::max)
    }

    #[test]
    fn hold_starts_bumpless_and_ends_at_rest() {
        let from = moving();
        let plan = hold(&from).unwrap();
        assert_continuous(&plan, &from);
        let end = plan.evaluate(plan.duration_s());
        assert!(end.velocity_mps.norm() < 1e-4 && end.acceleration_mps2.norm() < 1e-3);
        // Stops ahead, along the velocity, not behind.
        assert!((end.position_m - from.position_m).dot(&from.velocity_mps) > 0.0);
    }

    #[test]
    fn takeoff_climbs_to_height_within_the_speed_limit() {
        let ground = FlatOutput::hover(Vec3::new(0.5, -0.5, 0.0), 1.0);
        let plan = takeoff(&ground, 1.2, &LIMITS).unwrap();
        assert_continuous(&plan, &ground);
        let end = plan.evaluate(plan.duration_s());
        assert!((end.position_m - Vec3::new(0.5, -0.5, 1.2)).norm() < 1e-4);
        assert!(max_speed(&plan) <= 0.7 + 1e-3, "{}", max_speed(&plan));
    }

    #[test]
    fn land_brakes_then_descends_to_the_floor() {
        let from = moving();
        let plan = land(&from, 0.0, &LIMITS).unwrap();
        assert_continuous(&plan, &from);
        let end = plan.evaluate(plan.duration_s());
        assert!(end.position_m.z().abs() < 1e-4 && end.velocity_mps.norm() < 1e-4);
        assert_eq!(plan.len(), 3, "brake, descent, rest");
    }

    #[test]
    fn transfer_joins_a_moving_start_without_a_step() {
        let from = FlatOutput::hover(Vec3::new(0.0, 0.0, 1.0), 0.0);
        let target = FlatOutput {
            position_m: Vec3::new(2.0, 0.0, 1.0),
            velocity_mps: Vec3::new(1.5, 0.5, 0.0),
            acceleration_mps2: Vec3::new(0.0, 2.0, 0.0),
            yaw_rad: 0.2,
            yaw_rate_radps: 0.3,
            ..FlatOutput::default()
        };
        let plan = transfer(&from, &target, &LIMITS).unwrap();
        let end = plan.evaluate(plan.duration_s());
        assert!((end.position_m - target.position_m).norm() < 1e-4);
        assert!((end.velocity_mps - target.velocity_mps).norm() < 1e-4);
        assert!((end.acceleration_mps2 - target.acceleration_mps2).norm() < 1e-3);
        assert!((end.yaw_rate_radps - 0.3).abs() < 1e-4);
    }

    #[test]
    fn transfer_arrives_at_the_target_at_rest_turning_the_short_way() {
        let from = FlatOutput::hover(Vec3::new(0.0, 0.0, 1.0), 3.0);
        let target = FlatOutput::hover(Vec3::new(3.0, 4.0, 2.0), -3.0);
        let plan = transfer(&from, &target, &LIMITS).unwrap();
        let end = plan.evaluate(plan.duration_s());
        assert!((end.position_m - target.position_m).norm() < 1e-4);
        assert!(crate::math::wrap_angle_rad(end.yaw_rad - target.yaw_rad).abs() < 1e-4);
        // From 3 rad to −3 rad the short way is through π: 0.28 rad, not 6 rad.
        let mid = plan.evaluate(plan.duration_s() * 0.5);
        assert!((mid.yaw_rad - 3.0).abs() < 0.3, "{}", mid.yaw_rad);
        assert!(max_speed(&plan) <= 1.0 + 1e-3);
    }
}
