//! The flight plan: a mission wrapped in takeoff, hovers and landing, as one core trajectory.
//!
//! Phases on the plan's own clock (`t = 0` is the takeoff start, the vehicle on the ground):
//!
//! ```text
//! takeoff     ground below start → start         one rest-to-rest segment, T = max(T_min, 35/16 · Δz / v_max)
//! hover       at start                           constant segment (skipped when 0 s)
//! mission     start → waypoints                  minimum-snap spline, T = last arrival time
//! hover       at the last waypoint               constant segment (skipped when 0 s)
//! landing     last waypoint → ground below it    one rest-to-rest segment, T = max(T_min, Δz / v_mean)
//! ```
//!
//! `35/16` is the peak of the derivative of the degree-7 rest-to-rest step `35s⁴ − 84s⁵ + 70s⁶ − 20s⁷`,
//! so `v_max` bounds the takeoff speed. Every phase ends at rest, so joints between phases are
//! continuous through jerk; snap and above may step there (inside the mission the plan is C6).
//!
//! Yaw starts at 0, follows the mission's resolved yaw (see [`Mission`]) unwrapped so that consecutive
//! targets differ by at most π, and is held through the end hover and landing.

use crate::mission::Mission;
use crate::plan::{PlanError, TimedPoint, rest_to_rest_segments};
use cyb_core::frames::Vec3;
use cyb_core::trajectory::{PiecewisePolynomial, PolySegment};
use std::f64::consts::{PI, TAU};
use std::ops::Range;

/// Peak-to-mean speed ratio of the degree-7 rest-to-rest step.
const SEPTIC_PEAK_SPEED_RATIO: f64 = 35.0 / 16.0;

/// How the phases around the mission are timed. Every field is a finite number; see [`plan_flight`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlightPlanOptions {
    /// Height of the ground, world ENU [m]. Default 0.
    pub ground_z_m: f64,
    /// Peak vertical speed of the takeoff [m/s], > 0. Default 1.
    pub takeoff_max_speed_mps: f64,
    /// Shortest takeoff [s], > 0. Default 2.
    pub takeoff_min_duration_s: f64,
    /// Hover at the start before the mission [s], ≥ 0. Default 2.
    pub start_hover_s: f64,
    /// Hover at the end after the mission [s], ≥ 0. Default 1.5.
    pub end_hover_s: f64,
    /// Mean vertical speed of the landing [m/s], > 0. Default 0.5.
    pub landing_mean_speed_mps: f64,
    /// Shortest landing [s], > 0. Default 2.
    pub landing_min_duration_s: f64,
}

impl Default for FlightPlanOptions {
    fn default() -> Self {
        Self {
            ground_z_m: 0.0,
            takeoff_max_speed_mps: 1.0,
            takeoff_min_duration_s: 2.0,
            start_hover_s: 2.0,
            end_hover_s: 1.5,
            landing_mean_speed_mps: 0.5,
            landing_min_duration_s: 2.0,
        }
    }
}

impl FlightPlanOptions {
    fn validate(&self) -> Result<(), PlanError> {
        let positive = "must be finite and > 0";
        let non_negative = "must be finite and ≥ 0";
        let checks: [(&'static str, f64, bool, &'static str); 7] = [
            ("ground_z_m", self.ground_z_m, true, "must be finite"),
            ("takeoff_max_speed_mps", self.takeoff_max_speed_mps, self.takeoff_max_speed_mps > 0.0, positive),
            (
                "takeoff_min_duration_s",
                self.takeoff_min_duration_s,
                self.takeoff_min_duration_s > 0.0,
                positive,
            ),
            ("start_hover_s", self.start_hover_s, self.start_hover_s >= 0.0, non_negative),
            ("end_hover_s", self.end_hover_s, self.end_hover_s >= 0.0, non_negative),
            (
                "landing_mean_speed_mps",
                self.landing_mean_speed_mps,
                self.landing_mean_speed_mps > 0.0,
                positive,
            ),
            (
                "landing_min_duration_s",
                self.landing_min_duration_s,
                self.landing_min_duration_s > 0.0,
                positive,
            ),
        ];
        for (field, value, in_range, allowed) in checks {
            if !(value.is_finite() && in_range) {
                return Err(PlanError::InvalidOption { field, value, allowed });
            }
        }
        Ok(())
    }
}

/// A planned flight. Times are on the plan's clock [s]: `0 ≤ mission_start_s < mission_end_s ≤
/// landing_start_s < landing_end_s = trajectory duration` (up to `f32` rounding of the trajectory).
#[derive(Clone, Debug, PartialEq)]
pub struct FlightPlan {
    /// The whole flight, ground to ground.
    pub trajectory: PiecewisePolynomial,
    /// When the mission starts (the vehicle at rest at the mission start).
    pub mission_start_s: f64,
    /// When the mission ends (at rest at the last waypoint).
    pub mission_end_s: f64,
    /// When the landing starts.
    pub landing_start_s: f64,
    /// When the vehicle is on the ground again.
    pub landing_end_s: f64,
    /// Indices of the mission's segments in `trajectory`.
    pub mission_segments: Range<usize>,
}

/// Plans `mission` with takeoff, hovers and landing (see the module docs).
///
/// Fails when an option is out of range, the mission breaks a rule of the model, the start or a
/// waypoint is below the ground, or the solve fails.
pub fn plan_flight(mission: &Mission, options: &FlightPlanOptions) -> Result<FlightPlan, PlanError> {
    options.validate()?;
    mission.validate(&mission.name)?;
    check_above_ground(mission, options.ground_z_m)?;

    let start = mission.start_m;
    let end = mission.waypoints.last().map_or(start, |w| w.position_m);
    let mission_points = mission_points(mission);
    // The last point is the last waypoint's (yaw 0 without waypoints, which `validate` refuses).
    let end_yaw = mission_points.last().map_or(0.0, |p| p.yaw_rad);
    let ground_below = |p: [f64; 3]| [p[0], p[1], options.ground_z_m];

    let takeoff_s = options
        .takeoff_min_duration_s
        .max(SEPTIC_PEAK_SPEED_RATIO * (start[2] - options.ground_z_m) / options.takeoff_max_speed_mps);
    let landing_s =
        options.landing_min_duration_s.max((end[2] - options.ground_z_m) / options.landing_mean_speed_mps);

    let mut segments = rest_to_rest_segments(&[
        TimedPoint { t_s: 0.0, position_m: ground_below(start), yaw_rad: 0.0 },
        TimedPoint { t_s: takeoff_s, position_m: start, yaw_rad: 0.0 },
    ])?;
    push_hold(&mut segments, start, 0.0, options.start_hover_s);
    let first_mission_segment = segments.len();
    segments.extend(rest_to_rest_segments(&mission_points)?);
    let mission_segments = first_mission_segment..segments.len();
    push_hold(&mut segments, end, end_yaw, options.end_hover_s);
    segments.extend(rest_to_rest_segments(&[
        TimedPoint { t_s: 0.0, position_m: end, yaw_rad: end_yaw },
        TimedPoint { t_s: landing_s, position_m: ground_below(end), yaw_rad: end_yaw },
    ])?);

    let trajectory = PiecewisePolynomial::from_segments(&segments)?;
    let mission_start_s = takeoff_s + options.start_hover_s;
    let mission_end_s = mission_start_s + mission.duration_s();
    let landing_start_s = mission_end_s + options.end_hover_s;
    let landing_end_s = landing_start_s + landing_s;
    Ok(FlightPlan {
        trajectory,
        mission_start_s,
        mission_end_s,
        landing_start_s,
        landing_end_s,
        mission_segments,
    })
}

/// The mission's own timed points on the mission clock: the start at `t = 0` with yaw 0, then each
/// waypoint at its arrival time with its resolved yaw ([`Mission::resolved_yaw_rad`]) unwrapped so that
/// consecutive targets differ by at most π. The mission phase of [`plan_flight`] and the upload's
/// [`mission_segments`](crate::upload::mission_segments) are both planned through these points.
pub(crate) fn mission_points(mission: &Mission) -> Vec<TimedPoint> {
    let yaw = unwrapped(&mission.resolved_yaw_rad());
    std::iter::once(TimedPoint { t_s: 0.0, position_m: mission.start_m, yaw_rad: 0.0 })
        .chain(mission.waypoints.iter().zip(&yaw).map(|(w, &yaw_rad)| TimedPoint {
            t_s: w.time_s,
            position_m: w.position_m,
            yaw_rad,
        }))
        .collect()
}

/// Appends a constant segment unless `duration_s` is zero.
fn push_hold(segments: &mut Vec<PolySegment>, position_m: [f64; 3], yaw_rad: f64, duration_s: f64) {
    if duration_s > 0.0 {
        let p = Vec3::new(position_m[0] as f32, position_m[1] as f32, position_m[2] as f32);
        segments.push(PolySegment::hold(p, yaw_rad as f32, duration_s as f32));
    }
}

fn check_above_ground(mission: &Mission, ground_z_m: f64) -> Result<(), PlanError> {
    let points = std::iter::once(("start".to_string(), mission.start_m))
        .chain(mission.waypoints.iter().enumerate().map(|(i, w)| (format!("waypoint {i}"), w.position_m)));
    for (what, p) in points {
        if p[2] < ground_z_m {
            return Err(PlanError::BelowGround {
                mission: mission.name.clone(),
                what,
                z_m: p[2],
                ground_z_m,
            });
        }
    }
    Ok(())
}

/// Each yaw moved by a multiple of 2π to lie within π of the previous one (the first relative to 0).
fn unwrapped(yaw_rad: &[f64]) -> Vec<f64> {
    let mut previous = 0.0;
    yaw_rad
        .iter()
        .map(|&y| {
            let step = (y - previous + PI).rem_euclid(TAU) - PI;
            previous += step;
            previous
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unwrapping_keeps_steps_within_pi() {
        let y = unwrapped(&[3.0, -3.0, 0.0]);
        assert!((y[0] - 3.0).abs() < 1e-12);
        assert!((y[1] - (TAU - 3.0)).abs() < 1e-12);
        assert!((y[2] - TAU).abs() < 1e-12);
    }

    #[test]
    fn bad_options_are_refused() {
        let options = FlightPlanOptions { landing_mean_speed_mps: 0.0, ..FlightPlanOptions::default() };
        let err = options.validate().unwrap_err().to_string();
        assert!(err.contains("landing_mean_speed_mps"), "{err}");
    }
}
