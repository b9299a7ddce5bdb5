//! Why a mission file was refused.
//!
//! Every message starts with the file's display name and, where it is about one value, names the field
//! (`timestamps[4]`, `waypoint[2].position_m`) and says what is allowed.

use thiserror::Error;

/// A mission file that could not be read or that breaks a rule of the mission model.
#[derive(Debug, Error)]
pub enum MissionError {
    /// The file could not be read.
    #[error("{file}: cannot read the mission file: {source}")]
    Io {
        /// Display name of the file.
        file: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The extension names no known format.
    #[error(
        "{file}: unknown mission file extension: allowed are .yaml or .yml (upstream format) and .toml (Cybflight format)"
    )]
    UnknownFormat {
        /// Display name of the file.
        file: String,
    },
    /// Not valid YAML, or a field of the wrong type, missing or unknown.
    #[error("{file}: malformed YAML: {message}")]
    MalformedYaml {
        /// Display name of the file.
        file: String,
        /// The parser's message.
        message: String,
    },
    /// Not valid TOML, or a field of the wrong type, missing or unknown.
    #[error("{file}: malformed TOML: {message}")]
    MalformedToml {
        /// Display name of the file.
        file: String,
        /// The parser's message.
        message: String,
    },
    /// A required field is absent.
    #[error("{file}: field '{field}': missing; {allowed}")]
    Missing {
        /// Display name of the file.
        file: String,
        /// The missing field.
        field: String,
        /// What would be accepted.
        allowed: String,
    },
    /// Two fields that exclude each other are both present.
    #[error("{file}: fields '{field}' and '{other}' are alternatives: give one of them, not both")]
    Conflict {
        /// Display name of the file.
        file: String,
        /// The first field.
        field: String,
        /// The field it conflicts with.
        other: String,
    },
    /// A value outside its allowed set.
    #[error("{file}: field '{field}': got {value}, allowed: {allowed}")]
    InvalidValue {
        /// Display name of the file.
        file: String,
        /// The field.
        field: String,
        /// The offending value, as written.
        value: String,
        /// What would be accepted.
        allowed: String,
    },
    /// A list with the wrong number of entries.
    #[error("{file}: field '{field}': expected {expected} entries ({meaning}), got {got}")]
    CountMismatch {
        /// Display name of the file.
        file: String,
        /// The field.
        field: String,
        /// Entries required.
        expected: usize,
        /// Entries found.
        got: usize,
        /// What the entries are.
        meaning: String,
    },
    /// NaN or infinity where a number is needed.
    #[error("{file}: field '{field}': must be a finite number, got {value}")]
    NonFinite {
        /// Display name of the file.
        file: String,
        /// The field.
        field: String,
        /// The offending value.
        value: f64,
    },
    /// No waypoint at all.
    #[error("{file}: field '{field}': at least one waypoint is required, got none")]
    NoWaypoints {
        /// Display name of the file.
        file: String,
        /// The waypoint list field.
        field: String,
    },
    /// More waypoints than the core trajectory can hold next to the flight-plan segments.
    #[error(
        "{file}: field '{field}': got {count} waypoints, at most {max} are allowed (the core trajectory holds {capacity} segments and the flight plan keeps {reserved} for takeoff, hover and landing)"
    )]
    TooManyWaypoints {
        /// Display name of the file.
        file: String,
        /// The waypoint list field.
        field: String,
        /// Waypoints found.
        count: usize,
        /// Waypoints allowed.
        max: usize,
        /// Segments of the core trajectory.
        capacity: usize,
        /// Segments kept for the flight plan.
        reserved: usize,
    },
    /// The first arrival time is not after the start (t = 0).
    #[error(
        "{file}: field '{field}': the first arrival time must be > 0 s (the vehicle is at the start at t = 0), got {t_s} s"
    )]
    FirstTimeNotPositive {
        /// Display name of the file.
        file: String,
        /// The field.
        field: String,
        /// The offending time [s].
        t_s: f64,
    },
    /// An arrival time not after the previous one.
    #[error("{file}: field '{field}': times must strictly increase (got {t_s} s after {previous_s} s)")]
    TimeNotIncreasing {
        /// Display name of the file.
        file: String,
        /// The field.
        field: String,
        /// The offending time [s].
        t_s: f64,
        /// The previous time [s].
        previous_s: f64,
    },
    /// A per-segment duration that is not positive.
    #[error("{file}: field '{field}': durations must be > 0 s, got {duration_s} s")]
    NonPositiveDuration {
        /// Display name of the file.
        file: String,
        /// The field.
        field: String,
        /// The offending duration [s].
        duration_s: f64,
    },
}
