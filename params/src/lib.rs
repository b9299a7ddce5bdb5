//! # cyb-params: the autopilot's parameter table
//!
//! One table ([`table`]) declares every tunable once: its MAVLink name (≤ 16 characters), type,
//! default, range, unit, group, whether it needs a reboot, and a description. Everything else is
//! derived from it:
//!
//! - [`ParamTable`] holds the values, refuses a value outside its range or one that would make a
//!   core configuration invalid ([`SetRefused`], nothing changes), and counts accepted changes in a
//!   version.
//! - [`ParamSnapshot`] is a `Copy` of the values and the version that the control loop takes once per
//!   tick; its typed getters build the core's configuration structs
//!   ([`ParamSnapshot::indi_config`], [`ParamSnapshot::geometric_gains`], …).
//! - [`persist`] stores the values keyed by name in two slots with a generation counter and a CRC-32,
//!   so a write cut at any byte leaves the previous table loadable.
//! - With the `std` feature, [`export`] writes the JSON metadata for the ground station and the
//!   Markdown page `docs/params.md` (`cargo run -p cyb-params --bin cyb-params-doc`).
//! - With the `std` feature, [`file`](mod@file) renders and parses the ground station's TOML
//!   parameter files, refuses a bad file with every problem's line, checks a file against the
//!   vehicle's values, and diffs it against them.
//!
//! Defaults come from the core's own constructors for a given vehicle ([`ParamTable::new`]), so they
//! cannot drift from what the core flies without the table.
//!
//! ```
//! use cyb_core::vehicle::VehicleParams;
//! use cyb_params::{ParamId as P, ParamTable};
//!
//! let mut table = ParamTable::new(&VehicleParams::reference());
//! table.set_by_name("INDI_RATE_K_X", 100.0).unwrap();
//! let refused = table.set(P::IndiRateKx, 900.0).unwrap_err();
//! assert_eq!(refused.to_string(), "INDI_RATE_K_X = 900: allowed 1 … 200 1/s");
//!
//! let snap = table.snapshot(); // once per tick
//! assert_eq!(snap.get(P::IndiRateKx), 100.0);
//! assert_eq!(snap.indi_config().unwrap().rate_gain_per_s.x, 100.0);
//! ```
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

#[macro_use]
mod labelled_enum;
#[macro_use]
mod table_macro;

pub mod choices;
mod config_builders;
mod consistency;
mod core_defaults;
#[cfg(feature = "std")]
pub mod export;
#[cfg(feature = "std")]
pub mod file;
pub mod meta;
mod param_id;
mod param_table;
pub mod persist;
mod refusal;
mod snapshot;
mod staged;
pub mod table;

pub use choices::{FenceAction, GateChoice, GeoGainSet, LinkLossAction};
pub use consistency::Conflict;
pub use meta::{Group, ParamMeta, ParamType};
pub use param_table::ParamTable;
pub use refusal::{SetOutcome, SetRefused};
pub use snapshot::ParamSnapshot;
pub use staged::{Committed, StagedValues};
pub use table::{COUNT, ParamId};

/// A parameter name as MAVLink carries it: at most 16 bytes.
pub type ParamName = heapless::String<NAME_MAX_BYTES>;

/// Longest parameter name: the size of MAVLink's `param_id` field.
pub const NAME_MAX_BYTES: usize = 16;
