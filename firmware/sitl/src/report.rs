//! The flight report: one JSON object, or a readable summary.

use serde::Serialize;
use std::fmt;

/// Result of one SITL flight. Errors are the paper's: distance to the nearest point of the planned
/// path, over the mission segment only.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FlightReport {
    /// Mission name.
    pub mission: String,
    /// Outer-loop implementation.
    pub outer: String,
    /// Inner-loop implementation.
    pub inner: String,
    /// Estimator implementation.
    pub estimator: String,
    /// Master seed.
    pub seed: u64,
    /// Took off, flew the whole mission, landed and disarmed, without a crash.
    pub completed: bool,
    /// The simulator reported a crash.
    pub crashed: bool,
    /// What the crash was, if any.
    pub crash_reason: Option<String>,
    /// Planned length of the mission segment [s, sim time].
    pub duration_s: f64,
    /// Time from arming to the end of the run [s, sim time].
    pub flight_time_s: f64,
    /// Length of the planned mission path [m].
    pub path_length_m: f64,
    /// Largest estimated speed during the mission [m/s].
    pub max_speed_mps: f64,
    /// Largest planned speed of the mission [m/s].
    pub ref_max_speed_mps: f64,
    /// RMS contour error of the estimated position [m].
    pub rms_error_m: f64,
    /// 95th-percentile contour error of the estimated position [m].
    pub p95_error_m: f64,
    /// Largest contour error of the estimated position [m].
    pub max_error_m: f64,
    /// RMS contour error of the true position [m].
    pub rms_error_true_m: f64,
    /// 95th-percentile contour error of the true position [m].
    pub p95_error_true_m: f64,
    /// Largest contour error of the true position [m].
    pub max_error_true_m: f64,
    /// Error samples (one per physics step in the mission segment).
    pub samples: usize,
    /// Simulated seconds per wall-clock second of the flight loop.
    pub realtime_factor: f64,
    /// Simulated time of the whole run [s].
    pub sim_time_s: f64,
    /// Wall-clock time of the flight loop [s].
    pub wall_time_s: f64,
    /// Arming attempts the supervisor refused (before the estimator was ready).
    pub arm_refusals: u32,
    /// GNSS fixes the adapter refused (no fix, too poor, malformed or too far from the origin).
    pub gnss_rejected: u32,
    /// Outer steps served by the fallback controller.
    pub outer_fallbacks: u32,
    /// Inner steps that fell back to a level hover wrench.
    pub inner_fallbacks: u32,
    /// Allocations that hit a rotor limit.
    pub saturated_allocations: u32,
}

impl fmt::Display for FlightReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let verdict = if self.completed {
            "completed".to_string()
        } else if let Some(c) = &self.crash_reason {
            format!("CRASHED: {c}")
        } else {
            "NOT completed".to_string()
        };
        writeln!(f, "mission   {}  ({verdict})", self.mission)?;
        writeln!(
            f,
            "stack     outer={} inner={} estimator={} seed={}",
            self.outer, self.inner, self.estimator, self.seed
        )?;
        writeln!(
            f,
            "mission   {:.2} s, {:.1} m path, max speed {:.2} m/s (planned {:.2})",
            self.duration_s, self.path_length_m, self.max_speed_mps, self.ref_max_speed_mps
        )?;
        writeln!(
            f,
            "error     rms {:.3} m  p95 {:.3} m  max {:.3} m   (true position: rms {:.3} m)",
            self.rms_error_m, self.p95_error_m, self.max_error_m, self.rms_error_true_m
        )?;
        write!(
            f,
            "speed     {:.0}x real time ({:.1} s simulated in {:.2} s)",
            self.realtime_factor, self.sim_time_s, self.wall_time_s
        )
    }
}
