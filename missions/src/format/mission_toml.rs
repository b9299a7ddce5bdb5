//! The Cybflight mission format (TOML). See `missions/README.md` for a description with an example.
//!
//! ```toml
//! format_version = 1
//! name = "hop"
//! env = "indoor"            # "indoor" | "outdoor"
//! shape = "line"
//! speed = "slow"
//! start_m = [0.0, 0.0, 1.0] # world ENU [m], at rest at t = 0
//!
//! [source]                  # optional; license and copyright required when present
//! license = "Apache-2.0"
//! copyright = "Copyright 2026 The Cybflight contributors"
//!
//! [[waypoint]]
//! t_s = 2.0                 # absolute arrival time [s], > 0, strictly increasing
//! position_m = [1.0, 0.0, 1.0]
//! yaw_rad = 0.5             # optional; absent keeps the previous yaw
//! ```

use super::checks;
use super::toml_text::{one_line, quoted};
use crate::error::MissionError;
use crate::mission::{Attribution, Environment, Mission, TimedWaypoint};
use serde::Deserialize;
use std::fmt::Write;

/// The only `format_version` this crate reads and writes.
pub const TOML_FORMAT_VERSION: i64 = 1;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MissionFile {
    format_version: i64,
    name: String,
    env: String,
    shape: String,
    speed: String,
    start_m: Vec<f64>,
    source: Option<Attribution>,
    #[serde(default)]
    waypoint: Vec<WaypointEntry>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WaypointEntry {
    t_s: f64,
    position_m: Vec<f64>,
    yaw_rad: Option<f64>,
}

/// Parses a mission in the Cybflight TOML format. `file` is the display name for errors.
pub fn parse_toml_str(text: &str, file: &str) -> Result<Mission, MissionError> {
    let raw: MissionFile = toml::from_str(text)
        .map_err(|e| MissionError::MalformedToml { file: file.to_string(), message: one_line(text, &e) })?;
    if raw.format_version != TOML_FORMAT_VERSION {
        return Err(MissionError::InvalidValue {
            file: file.to_string(),
            field: "format_version".to_string(),
            value: raw.format_version.to_string(),
            allowed: format!("{TOML_FORMAT_VERSION}"),
        });
    }
    let env = Environment::parse(&raw.env, file, "env")?;
    let start_m = checks::position_m(file, "start_m", &raw.start_m)?;
    checks::waypoint_count(file, "waypoint", raw.waypoint.len())?;
    let mut waypoints = Vec::with_capacity(raw.waypoint.len());
    for (i, w) in raw.waypoint.iter().enumerate() {
        let position_m = checks::position_m(file, &format!("waypoint[{i}].position_m"), &w.position_m)?;
        waypoints.push(TimedWaypoint { time_s: w.t_s, position_m, yaw_rad: w.yaw_rad });
    }
    let mission = Mission {
        name: raw.name,
        env,
        shape: raw.shape,
        speed: raw.speed,
        start_m,
        waypoints,
        source: raw.source,
    };
    mission.validate(file)?;
    Ok(mission)
}

/// Writes `mission` in the Cybflight TOML format, with `header` as a leading comment (one `#` line per
/// line of `header`). Numbers are written so that they read back to the same `f64`.
pub fn to_toml_string(mission: &Mission, header: &str) -> String {
    let mut out = String::new();
    for line in header.lines() {
        out.push_str(if line.is_empty() { "#" } else { "# " });
        out.push_str(line);
        out.push('\n');
    }
    if !header.is_empty() {
        out.push('\n');
    }
    // `write!` into a String cannot fail.
    let _ = writeln!(out, "format_version = {TOML_FORMAT_VERSION}");
    let _ = writeln!(out, "name = {}", quoted(&mission.name));
    let _ = writeln!(out, "env = {}", quoted(mission.env.as_str()));
    let _ = writeln!(out, "shape = {}", quoted(&mission.shape));
    let _ = writeln!(out, "speed = {}", quoted(&mission.speed));
    let _ = writeln!(out, "start_m = {}", vec3(&mission.start_m));
    if let Some(source) = &mission.source {
        out.push_str("\n[source]\n");
        for (key, value) in
            [("repository", &source.repository), ("path", &source.path), ("commit", &source.commit)]
        {
            if let Some(v) = value {
                let _ = writeln!(out, "{key} = {}", quoted(v));
            }
        }
        let _ = writeln!(out, "license = {}", quoted(&source.license));
        let _ = writeln!(out, "copyright = {}", quoted(&source.copyright));
    }
    for w in &mission.waypoints {
        out.push_str("\n[[waypoint]]\n");
        let _ = writeln!(out, "t_s = {}", number(w.time_s));
        let _ = writeln!(out, "position_m = {}", vec3(&w.position_m));
        if let Some(yaw) = w.yaw_rad {
            let _ = writeln!(out, "yaw_rad = {}", number(yaw));
        }
    }
    out
}

/// A TOML float that reads back to `x` exactly (`Debug` is the shortest round-trip form: `1.0`, `4.1e-5`).
fn number(x: f64) -> String {
    format!("{x:?}")
}

fn vec3(v: &[f64; 3]) -> String {
    format!("[{}, {}, {}]", number(v[0]), number(v[1]), number(v[2]))
}
