//! Mission files.
//!
//! | extension       | format                                                    |
//! |-----------------|-----------------------------------------------------------|
//! | `.yaml`, `.yml` | the upstream cybflight schedule, read as is ([`parse_yaml_str`]) |
//! | `.toml`         | the Cybflight mission format ([`parse_toml_str`], see `README.md`) |
//!
//! Every reader takes a *display name* used in its errors, so a message reads
//! `missions/x.yaml: field 'timestamps[4]': times must strictly increase (got 3.1 s after 3.2 s)`.

pub(crate) mod checks;
mod mission_toml;
pub(crate) mod toml_text;
mod upstream_yaml;

pub use mission_toml::{TOML_FORMAT_VERSION, parse_toml_str, to_toml_string};
pub use upstream_yaml::parse_yaml_str;

use crate::error::MissionError;
use crate::mission::Mission;
use std::path::Path;

/// Reads the mission at `path`, choosing the format by extension. Errors name `path` as given.
pub fn load(path: impl AsRef<Path>) -> Result<Mission, MissionError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let extension = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let parse: fn(&str, &str) -> Result<Mission, MissionError> = match extension.as_deref() {
        Some("yaml" | "yml") => parse_yaml_str,
        Some("toml") => parse_toml_str,
        _ => return Err(MissionError::UnknownFormat { file }),
    };
    let text =
        std::fs::read_to_string(path).map_err(|source| MissionError::Io { file: file.clone(), source })?;
    parse(&text, &file)
}
