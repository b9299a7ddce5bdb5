//! The mission model: a start point and timed waypoints.
//!
//! Semantics (those of the upstream format): the vehicle is at rest at `start_m` at `t = 0`; it passes
//! waypoint `i` at its absolute arrival time `time_s`; times are finite and strictly increase, the first
//! is > 0; the vehicle ends at rest at the last waypoint. Positions are in the world frame (ENU: x east,
//! y north, z up) in metres.
//!
//! Yaw: the vehicle starts at yaw 0 (nose east). A waypoint with `yaw_rad` asks for that yaw at its
//! time; one without keeps the previous waypoint's yaw (0 if none had one).

use crate::error::MissionError;
use cyb_core::trajectory::MAX_SEGMENTS;

/// Core trajectory segments the flight plan keeps for itself (takeoff, hovers, landing, spare).
pub const RESERVED_SEGMENTS: usize = 8;
/// Waypoints a mission may have: one polynomial segment per waypoint, next to the reserved ones.
pub const MAX_MISSION_WAYPOINTS: usize = MAX_SEGMENTS - RESERVED_SEGMENTS;

/// Where the mission is flown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Environment {
    /// Indoors, in a motion-capture arena.
    Indoor,
    /// Outdoors.
    Outdoor,
}

impl Environment {
    /// The name used in mission files: `indoor` or `outdoor`.
    pub fn as_str(self) -> &'static str {
        match self {
            Environment::Indoor => "indoor",
            Environment::Outdoor => "outdoor",
        }
    }

    /// Parses a file's `env` value, naming `file` and `field` in the error.
    pub fn parse(value: &str, file: &str, field: &str) -> Result<Self, MissionError> {
        match value {
            "indoor" => Ok(Environment::Indoor),
            "outdoor" => Ok(Environment::Outdoor),
            other => Err(MissionError::InvalidValue {
                file: file.to_string(),
                field: field.to_string(),
                value: format!("'{other}'"),
                allowed: "'indoor' or 'outdoor'".to_string(),
            }),
        }
    }
}

/// A waypoint with its arrival time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimedWaypoint {
    /// Arrival time, absolute, from the mission start [s].
    pub time_s: f64,
    /// Position, world ENU [m].
    pub position_m: [f64; 3],
    /// Yaw at arrival [rad], from east, counter-clockwise; `None` keeps the previous yaw.
    pub yaw_rad: Option<f64>,
}

/// Where a mission comes from and under which terms.
#[derive(Clone, Debug, PartialEq, Eq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Attribution {
    /// Source repository, e.g. `github.com/owner/name`.
    pub repository: Option<String>,
    /// Path of the original file in that repository.
    pub path: Option<String>,
    /// Commit the original was read at.
    pub commit: Option<String>,
    /// SPDX licence identifier, e.g. `Apache-2.0`.
    pub license: String,
    /// Copyright line of the original.
    pub copyright: String,
}

/// A mission: see the module docs for its semantics.
#[derive(Clone, Debug, PartialEq)]
pub struct Mission {
    /// Name (the file stem for upstream files).
    pub name: String,
    /// Indoor or outdoor.
    pub env: Environment,
    /// Path shape, e.g. `circle`, `figure8`, `splits-large` (upstream `variant`).
    pub shape: String,
    /// Speed profile, e.g. `slow`, `mid`, `fast`, `timeopt`.
    pub speed: String,
    /// Start position at t = 0, world ENU [m].
    pub start_m: [f64; 3],
    /// Waypoints in order of arrival.
    pub waypoints: Vec<TimedWaypoint>,
    /// Attribution, when the mission comes from elsewhere.
    pub source: Option<Attribution>,
}

impl Mission {
    /// Duration of the mission: the last arrival time [s] (0 without waypoints).
    pub fn duration_s(&self) -> f64 {
        self.waypoints.last().map_or(0.0, |w| w.time_s)
    }

    /// The yaw the vehicle should have at each waypoint [rad], with held values filled in (see the module
    /// docs), before any unwrapping.
    pub fn resolved_yaw_rad(&self) -> Vec<f64> {
        let mut yaw = 0.0;
        self.waypoints
            .iter()
            .map(|w| {
                yaw = w.yaw_rad.unwrap_or(yaw);
                yaw
            })
            .collect()
    }

    /// Checks every rule of the model, naming fields as the TOML format does (`waypoint[i].t_s`) and
    /// `file` as the display name.
    pub fn validate(&self, file: &str) -> Result<(), MissionError> {
        for (axis, &v) in self.start_m.iter().enumerate() {
            crate::format::checks::finite(file, &format!("start_m[{axis}]"), v)?;
        }
        crate::format::checks::waypoint_count(file, "waypoint", self.waypoints.len())?;
        for (i, w) in self.waypoints.iter().enumerate() {
            for (axis, &v) in w.position_m.iter().enumerate() {
                crate::format::checks::finite(file, &format!("waypoint[{i}].position_m[{axis}]"), v)?;
            }
            if let Some(yaw) = w.yaw_rad {
                crate::format::checks::finite(file, &format!("waypoint[{i}].yaw_rad"), yaw)?;
            }
        }
        let times: Vec<f64> = self.waypoints.iter().map(|w| w.time_s).collect();
        crate::format::checks::arrival_times(file, |i| format!("waypoint[{i}].t_s"), &times)
    }
}
