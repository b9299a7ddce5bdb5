//! [`FlightTrack`]: what the paper's flight figures draw, taken from a log: the executed path
//! with its speed, the tracking error over time, and the planned path.
//!
//! The flown part is where `CYB_TRAJECTORY_PROGRESS` says the trajectory is active, decided per
//! message exactly as [`FlightSummary`](crate::FlightSummary) decides it, so the tracking error
//! samples here are the summary's and their mean and RMS are the summary's figures.
//!
//! - Executed path: `LOCAL_POSITION_NED` (the estimate) while active, in world ENU
//!   (`[e, n, −d]`, [`decode::enu_of_ned`](crate::decode::enu_of_ned)); its speed is the norm of
//!   the estimate's velocity, `|v| = √(vx² + vy² + vz²)` [m/s].
//! - Tracking error: `CYB_CONTROLLER_STATUS.tracking_error` [m] while active.
//! - Planned path: the `/plan` channel's last plan logged at or before the trajectory started
//!   (else its first one); without any, the reference the vehicle reported while active
//!   (`POSITION_TARGET_LOCAL_NED`), which samples the same plan at the vehicle's rate.
//!
//! Times are seconds since the trajectory first became active.

use crate::read::{LogContents, LoggedFrame, LoggedPlan};
use crate::summary::Stats;
use cyb_protocol::MavMessage;
use cyb_protocol::dialect::CybTrajectoryState;
use cyb_protocol::framing::Receiver;
use serde::Serialize;
use thiserror::Error;

/// One estimate of the executed path.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PathSample {
    /// Since the trajectory started [s].
    pub t_s: f64,
    /// Position, world ENU [m].
    pub enu_m: [f64; 3],
    /// Speed of the estimate [m/s].
    pub speed_mps: f64,
}

/// One tracking-error sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ErrorSample {
    /// Since the trajectory started [s].
    pub t_s: f64,
    /// Distance from the estimate to the reference [m].
    pub error_m: f64,
}

/// Where the planned path came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanSource {
    /// The `/plan` channel (an upload the recording ground station saw accepted).
    Uploaded,
    /// The reference positions the vehicle reported while the trajectory was active.
    Reference,
}

/// Why a log has no track to draw.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum TrackError {
    /// No MAVLink frames at all.
    #[error("no MAVLink frames in the log")]
    NoFrames,
    /// No `CYB_TRAJECTORY_PROGRESS` in the active state.
    #[error("no trajectory was flown (CYB_TRAJECTORY_PROGRESS never says active)")]
    NoTrajectory,
    /// Active, but no finite `LOCAL_POSITION_NED` while it was.
    #[error("no position estimates (LOCAL_POSITION_NED) while the trajectory was active")]
    NoPositions,
    /// Active, but no planned path and no reference positions.
    #[error("no planned path: no /plan message and no POSITION_TARGET_LOCAL_NED while active")]
    NoPlan,
}

/// The figures' data for one log (module docs).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FlightTrack {
    /// The executed path while active, in arrival order.
    pub executed: Vec<PathSample>,
    /// The tracking error while active, in arrival order.
    pub errors: Vec<ErrorSample>,
    /// The planned path, world ENU [m].
    pub planned_enu_m: Vec<[f64; 3]>,
    /// Where [`Self::planned_enu_m`] came from.
    pub plan_source: PlanSource,
    /// How long the trajectory was active [s] (as the summary counts it).
    pub trajectory_s: f64,
}

/// The flown part's state machine, message by message (as in the summary).
#[derive(Default)]
struct Activity {
    first_ns: Option<u64>,
    since_ns: Option<u64>,
    total_s: f64,
}

impl Activity {
    fn progress(&mut self, now_active: bool, at_ns: u64) {
        match (self.since_ns, now_active) {
            (None, true) => {
                self.since_ns = Some(at_ns);
                self.first_ns.get_or_insert(at_ns);
            }
            (Some(t0), false) => {
                self.total_s += at_ns.saturating_sub(t0) as f64 * 1e-9;
                self.since_ns = None;
            }
            _ => {}
        }
    }
}

fn finite(v: [f32; 3]) -> Option<[f64; 3]> {
    let v = v.map(f64::from);
    v.iter().all(|x| x.is_finite()).then_some(v)
}

fn enu([n, e, d]: [f64; 3]) -> [f64; 3] {
    [e, n, -d]
}

/// The plan flown: the last logged at or before `start_ns`, else the first.
fn plan_at(plans: &[LoggedPlan], start_ns: u64) -> Option<&LoggedPlan> {
    let usable = || plans.iter().filter(|p| !p.points_enu_m.is_empty());
    usable().rfind(|p| p.log_time_ns <= start_ns).or_else(|| usable().next())
}

impl FlightTrack {
    /// The track of `log` (module docs).
    pub fn of(log: &LogContents) -> Result<Self, TrackError> {
        Self::from_parts(&log.frames, &log.plans)
    }

    /// The track of `frames` with the `/plan` messages `plans`.
    pub fn from_parts(frames: &[LoggedFrame], plans: &[LoggedPlan]) -> Result<Self, TrackError> {
        if frames.is_empty() {
            return Err(TrackError::NoFrames);
        }
        let mut rx = Receiver::new();
        let mut activity = Activity::default();
        // Positions and errors with their raw times; made relative once the start is known.
        let (mut executed, mut errors, mut reference) = (Vec::new(), Vec::new(), Vec::new());
        for f in frames {
            let mut messages = Vec::new();
            rx.feed_frames(&f.raw, |fr| messages.push(fr.message));
            for m in messages {
                let active = activity.since_ns.is_some();
                match m {
                    MavMessage::CYB_TRAJECTORY_PROGRESS(p) => activity
                        .progress(p.state == CybTrajectoryState::CYB_TRAJECTORY_STATE_ACTIVE, f.log_time_ns),
                    MavMessage::LOCAL_POSITION_NED(p) if active => {
                        let (Some(pos), Some(vel)) = (finite([p.x, p.y, p.z]), finite([p.vx, p.vy, p.vz]))
                        else {
                            continue;
                        };
                        let speed_mps = vel[0].hypot(vel[1]).hypot(vel[2]);
                        executed.push((f.log_time_ns, enu(pos), speed_mps));
                    }
                    // A non-finite error (none to report) is left out, as the summary's statistics
                    // leave it out.
                    MavMessage::CYB_CONTROLLER_STATUS(c) if active && c.tracking_error.is_finite() => {
                        errors.push((f.log_time_ns, f64::from(c.tracking_error)));
                    }
                    MavMessage::POSITION_TARGET_LOCAL_NED(r) if active => {
                        if let Some(p) = finite([r.x, r.y, r.z]) {
                            reference.push(enu(p));
                        }
                    }
                    _ => {}
                }
            }
        }
        let Some(start_ns) = activity.first_ns else { return Err(TrackError::NoTrajectory) };
        if let (Some(t0), Some(last)) = (activity.since_ns, frames.last()) {
            activity.total_s += last.log_time_ns.saturating_sub(t0) as f64 * 1e-9;
        }
        if executed.is_empty() {
            return Err(TrackError::NoPositions);
        }
        let since = |t_ns: u64| t_ns.saturating_sub(start_ns) as f64 * 1e-9;
        let (planned_enu_m, plan_source) = match plan_at(plans, start_ns) {
            Some(p) => (p.points_enu_m.clone(), PlanSource::Uploaded),
            None if !reference.is_empty() => (reference, PlanSource::Reference),
            None => return Err(TrackError::NoPlan),
        };
        Ok(Self {
            executed: executed
                .into_iter()
                .map(|(t, enu_m, speed_mps)| PathSample { t_s: since(t), enu_m, speed_mps })
                .collect(),
            errors: errors.into_iter().map(|(t, error_m)| ErrorSample { t_s: since(t), error_m }).collect(),
            planned_enu_m,
            plan_source,
            trajectory_s: activity.total_s,
        })
    }

    /// The tracking error's statistics (the summary's `tracking_m`); `None` without samples.
    pub fn error_stats(&self) -> Option<Stats> {
        Stats::of(&self.errors.iter().map(|e| e.error_m).collect::<Vec<_>>())
    }

    /// The mean speed of the estimate while active [m/s] (the paper's "average executed
    /// speed"): the mean over the position samples.
    pub fn mean_speed_mps(&self) -> f64 {
        self.executed.iter().map(|s| s.speed_mps).sum::<f64>() / self.executed.len().max(1) as f64
    }

    /// The highest speed while active [m/s].
    pub fn max_speed_mps(&self) -> f64 {
        self.executed.iter().map(|s| s.speed_mps).fold(0.0, f64::max)
    }

    /// The planned path's length, the sum of its segments' lengths [m].
    pub fn planned_length_m(&self) -> f64 {
        self.planned_enu_m
            .windows(2)
            .map(|w| {
                let d = [w[1][0] - w[0][0], w[1][1] - w[0][1], w[1][2] - w[0][2]];
                d[0].hypot(d[1]).hypot(d[2])
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_flown_plan_is_the_last_before_the_start() {
        let plan = |t, x| LoggedPlan { log_time_ns: t, points_enu_m: vec![[x, 0.0, 0.0]] };
        let plans = [plan(10, 1.0), plan(20, 2.0), plan(30, 3.0)];
        assert_eq!(plan_at(&plans, 25).map(|p| p.log_time_ns), Some(20));
        assert_eq!(plan_at(&plans, 5).map(|p| p.log_time_ns), Some(10), "none before: the first");
        let empty = [LoggedPlan { log_time_ns: 1, points_enu_m: vec![] }];
        assert_eq!(plan_at(&empty, 5), None, "an empty plan is no plan");
    }

    #[test]
    fn activity_counts_each_active_stretch() {
        let mut a = Activity::default();
        a.progress(true, 1_000_000_000);
        a.progress(true, 1_500_000_000);
        a.progress(false, 3_000_000_000);
        a.progress(true, 4_000_000_000);
        a.progress(false, 4_500_000_000);
        assert_eq!(a.first_ns, Some(1_000_000_000));
        assert!((a.total_s - 2.5).abs() < 1e-12, "{}", a.total_s);
    }
}
