//! A trajectory file for upload: a mission to plan, or polynomial segments to send as they are.
//!
//! | file | read as | segments |
//! |---|---|---|
//! | `.yaml`, `.yml` | upstream mission ([`parse_yaml_str`]) | [`mission_segments`] |
//! | `.toml` with a `segment` or `frame` key | polynomial file ([`parse_poly_file`]) | as written |
//! | other `.toml` | Cybflight mission ([`parse_toml_str`]) | [`mission_segments`] |
//!
//! Mission files have neither key (they refuse unknown keys), so the choice is unambiguous; a
//! polynomial file without segments (and its `frame`) is still one. TOML that does not parse is
//! reported by the mission reader.

use super::mission_segments::mission_segments;
use super::poly_file::{PolyFileError, parse_poly_file};
use crate::error::MissionError;
use crate::format::{parse_toml_str, parse_yaml_str};
use crate::mission::Mission;
use crate::plan::PlanError;
use cyb_core::trajectory::PolySegment;
use std::fmt;
use std::path::Path;
use thiserror::Error;

/// What a trajectory file turned out to be, for display.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TrajectoryKind {
    /// A mission, planned into segments.
    Mission {
        /// The mission's name.
        name: String,
        /// Its waypoints (one segment each).
        waypoint_count: usize,
    },
    /// A polynomial trajectory file.
    Polynomial {
        /// Its optional name.
        name: Option<String>,
    },
}

impl fmt::Display for TrajectoryKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Mission { name, waypoint_count } => {
                write!(f, "mission '{name}' ({waypoint_count} waypoints)")
            }
            Self::Polynomial { name: Some(name) } => write!(f, "polynomial trajectory '{name}'"),
            Self::Polynomial { name: None } => f.write_str("polynomial trajectory"),
        }
    }
}

/// A trajectory file, read and (for a mission) planned. The segments are not checked yet: see
/// [`check_for_upload`](super::check_for_upload).
#[derive(Clone, Debug, PartialEq)]
pub struct TrajectoryFile {
    /// What the file was.
    pub kind: TrajectoryKind,
    /// The segments to upload, world ENU, as in the file (see [`Placement`](super::Placement)).
    pub segments: Vec<PolySegment>,
}

/// A trajectory file that could not be read or planned. Every message names the file.
#[derive(Debug, Error)]
pub enum TrajectoryFileError {
    /// The file could not be read.
    #[error("{file}: cannot read the trajectory file: {source}")]
    Io {
        /// The path as given.
        file: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The extension names no known format.
    #[error(
        "{file}: unknown trajectory file extension: allowed are .yaml or .yml (upstream mission) and .toml (Cybflight mission or polynomial trajectory)"
    )]
    UnknownFormat {
        /// The path as given.
        file: String,
    },
    /// A mission file that breaks a rule (the message names the file).
    #[error(transparent)]
    Mission(#[from] MissionError),
    /// A polynomial file that breaks a rule (the message names the file).
    #[error(transparent)]
    Poly(#[from] PolyFileError),
    /// A mission that could not be planned.
    #[error("{file}: cannot plan the mission: {source}")]
    Plan {
        /// The path as given.
        file: String,
        /// Why.
        #[source]
        source: PlanError,
    },
}

/// Reads the trajectory file at `path` (module docs). Errors name `path` as given.
pub fn load_trajectory(path: impl AsRef<Path>) -> Result<TrajectoryFile, TrajectoryFileError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let extension = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let yaml = match extension.as_deref() {
        Some("yaml" | "yml") => true,
        Some("toml") => false,
        _ => return Err(TrajectoryFileError::UnknownFormat { file }),
    };
    let text = std::fs::read_to_string(path)
        .map_err(|source| TrajectoryFileError::Io { file: file.clone(), source })?;
    if yaml {
        return planned(parse_yaml_str(&text, &file)?, file);
    }
    if is_poly_file(&text) {
        let poly = parse_poly_file(&text, &file)?;
        return Ok(TrajectoryFile {
            kind: TrajectoryKind::Polynomial { name: poly.name },
            segments: poly.segments,
        });
    }
    planned(parse_toml_str(&text, &file)?, file)
}

/// True when the TOML `text` has a top-level `segment` or `frame` key.
fn is_poly_file(text: &str) -> bool {
    toml::from_str::<toml::Table>(text).is_ok_and(|t| t.contains_key("segment") || t.contains_key("frame"))
}

fn planned(mission: Mission, file: String) -> Result<TrajectoryFile, TrajectoryFileError> {
    let segments = mission_segments(&mission).map_err(|source| TrajectoryFileError::Plan { file, source })?;
    Ok(TrajectoryFile {
        kind: TrajectoryKind::Mission { name: mission.name, waypoint_count: mission.waypoints.len() },
        segments,
    })
}
