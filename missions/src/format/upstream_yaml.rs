//! The upstream YAML schedule (cybird-robotics/cybflight `missions/*.yaml`), read as it is.
//!
//! Fields: `env` (`indoor`|`outdoor`), `variant` (shape), `speed`, `start: [x, y, z]` [m],
//! `waypoints: [[x, y, z], …]` [m], and one of `timestamps` (absolute arrival times [s], one per
//! waypoint) or `durations` (per-segment [s], one per waypoint, the first from the start). Optional
//! `headings` gives one yaw per waypoint [rad]. `lookahead`, `yaw_lookahead_dt_s`,
//! `yaw_lookahead_max_rate_rad_s` and `flatness_map` are type-checked and otherwise ignored. Unknown
//! fields are refused so that a misspelt key is not silently dropped.

use super::checks;
use crate::error::MissionError;
use crate::mission::{Environment, Mission, TimedWaypoint};
use serde::Deserialize;
use std::path::Path;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)] // the yaw look-ahead fields and `flatness_map` are only type-checked
struct UpstreamSchedule {
    env: String,
    variant: String,
    speed: String,
    start: Vec<f64>,
    waypoints: Vec<Vec<f64>>,
    timestamps: Option<Vec<f64>>,
    durations: Option<Vec<f64>>,
    headings: Option<Vec<f64>>,
    lookahead: Option<bool>,
    yaw_lookahead_dt_s: Option<f64>,
    yaw_lookahead_max_rate_rad_s: Option<f64>,
    flatness_map: Option<String>,
}

/// Parses an upstream YAML schedule. `file` is the display name for errors; its stem becomes the
/// mission name.
pub fn parse_yaml_str(text: &str, file: &str) -> Result<Mission, MissionError> {
    let raw: UpstreamSchedule = serde_yaml_ng::from_str(text)
        .map_err(|e| MissionError::MalformedYaml { file: file.to_string(), message: e.to_string() })?;
    let env = Environment::parse(&raw.env, file, "env")?;
    let start_m = checks::position_m(file, "start", &raw.start)?;
    checks::waypoint_count(file, "waypoints", raw.waypoints.len())?;
    let n = raw.waypoints.len();
    let times_s = match (&raw.timestamps, &raw.durations) {
        (Some(_), Some(_)) => {
            return Err(MissionError::Conflict {
                file: file.to_string(),
                field: "timestamps".to_string(),
                other: "durations".to_string(),
            });
        }
        (None, None) => {
            return Err(MissionError::Missing {
                file: file.to_string(),
                field: "timestamps".to_string(),
                allowed: "give 'timestamps' (absolute arrival times [s]) or 'durations' (per-segment [s]), one per waypoint".to_string(),
            });
        }
        (Some(t), None) => {
            checks::count(file, "timestamps", n, t.len(), "one arrival time per waypoint")?;
            checks::arrival_times(file, |i| format!("timestamps[{i}]"), t)?;
            t.clone()
        }
        (None, Some(d)) => {
            checks::count(file, "durations", n, d.len(), "one segment duration per waypoint")?;
            checks::durations_to_times(file, |i| format!("durations[{i}]"), d)?
        }
    };
    if let Some(h) = &raw.headings {
        checks::count(file, "headings", n, h.len(), "one yaw [rad] per waypoint")?;
    }
    let mut waypoints = Vec::with_capacity(n);
    for (i, (p, &time_s)) in raw.waypoints.iter().zip(&times_s).enumerate() {
        let position_m = checks::position_m(file, &format!("waypoints[{i}]"), p)?;
        let yaw_rad = match raw.headings.as_ref().and_then(|h| h.get(i)) {
            Some(&yaw) => Some(checks::finite(file, &format!("headings[{i}]"), yaw)?),
            None => None,
        };
        waypoints.push(TimedWaypoint { time_s, position_m, yaw_rad });
    }
    for (field, value) in [
        ("yaw_lookahead_dt_s", raw.yaw_lookahead_dt_s),
        ("yaw_lookahead_max_rate_rad_s", raw.yaw_lookahead_max_rate_rad_s),
    ] {
        if let Some(v) = value {
            checks::finite(file, field, v)?;
        }
    }
    let name = Path::new(file).file_stem().and_then(|s| s.to_str()).unwrap_or(file).to_string();
    Ok(Mission { name, env, shape: raw.variant, speed: raw.speed, start_m, waypoints, source: None })
}
