//! Flights in the Rerun viewer: one converter from MAVLink telemetry to Rerun's archetypes, used by
//! `cyb log rerun` (a flight log to a viewer or an `.rrd` file, [`export`]) and by
//! `cyb tui --rerun` (the live telemetry to a viewer, [`live`]), so both log the same entities
//! ([`layout`]) the same way ([`convert`]).
//!
//! The Rerun SDK is behind the crate's non-default `rerun` feature (docs/dependencies.md). Without
//! it the commands still exist and answer [`missing_feature`]; [`layout`] is always built.

pub mod layout;
pub mod live;

#[cfg(feature = "rerun")]
pub mod convert;
#[cfg(feature = "rerun")]
pub mod export;
#[cfg(feature = "rerun")]
pub mod path_strip;

/// The command that builds `cyb` with Rerun.
pub const BUILD_WITH_RERUN: &str = "cargo build --release -p cyb-gcs --features rerun";

/// The answer of a Rerun command in a binary built without the `rerun` feature.
pub fn missing_feature(what: &str) -> String {
    format!(
        "{what} needs Rerun, and this cyb was built without the `rerun` feature: build it with `{BUILD_WITH_RERUN}`"
    )
}
