//! Parameter files for the ground station (`std` only): the vehicle's values as a TOML document
//! with the table's metadata in comments, read back with every problem reported at its line.
//!
//! # The format
//!
//! One top-level key per parameter, `NAME = value`, named as on MAVLink. [`render`] groups the
//! entries by [`Group`](crate::Group) in table order, under a `# --- group ---` line, and puts the
//! table's metadata above each: type with range and unit (or the labels and their values), the
//! reboot flag, the description.
//!
//! ```toml
//! # vehicle 3, tuned on the bench
//!
//! # --- Controller selection ---
//! # Which implementation fills each slot of the flight graph (the integer is the index into the core's
//! # kind list).
//!
//! # enum: 0 = geometric, 1 = mpctc, 2 = nmpc, 3 = nn
//! # Outer-loop implementation (index into `OuterKind::ALL`); the stack switches bumplessly, in flight
//! # too, and refuses one not compiled into the build.
//! CTL_OUTER = 0
//!
//! # --- INDI inner loop ---
//! # Incremental nonlinear dynamic inversion of body rates and thrust (`IndiConfig`).
//!
//! # float, 1 … 200 1/s
//! # Rate-error gain about body x: α_cmd = K·(ω_des − ω) + ω̇_ff.
//! INDI_RATE_K_X = 100.0
//!
//! # float, 0 … 0.1 s
//! # Lead τ_L in the rate loop (0 = none): α_cmd gets K ⊙ τ_L (ω̇_ff − α_f) added, damping the
//! # oscillation the rotors' lag causes.
//! INDI_ACT_LEAD = 0.0025
//! ```
//!
//! # The rules
//!
//! - A `float` value is written as the shortest decimal that reads back as exactly the same `f32`,
//!   always as a TOML float (`100.0`, `0.0025`, `1e-6`); an `int`, `bool` or `enum` value as a TOML
//!   integer ([`value_to_string`]). So `parse(render(values))` gives back `values` bit for bit.
//! - When read, a `float` parameter takes an integer or a float; an `int`, `bool` or `enum`
//!   parameter takes an integer or a whole float (`2.0`); a `bool` parameter also `true`/`false`;
//!   an `enum` or `bool` parameter also one of its labels in quotes (`CTL_OUTER = "geometric"`,
//!   `INDI_SPIN_UP = "on"`).
//! - Each value must pass the check the vehicle applies to a `PARAM_SET`: finite, within
//!   `[min, max]`, whole for an integer type, refused in the vehicle's words
//!   (`INDI_RATE_K_X = 900: allowed 1 … 200 1/s`).
//! - Parameters are top-level keys: a `[section]` or a dotted key is refused, naming it. A name the
//!   table lacks is refused with the closest known name when one is close (`did you mean
//!   INDI_RATE_K_X?`). A key given twice is malformed TOML.
//! - A file need not hold every parameter; those it lacks keep the vehicle's value.
//! - [`parse`] reports every problem at once, one line each: `FILE:LINE: MESSAGE`.
//!
//! # All or nothing, at the caller's choice
//!
//! [`parse`] gives a [`ParamFile`] only when every entry is valid, and [`check_combination`] says,
//! against a copy of the vehicle's current table, whether the values are accepted together and in
//! which order to write them, so a ground station can refuse a file before writing anything. A
//! caller that prefers to apply what is valid finds it in [`ParamFileErrors::accepted`]. [`diff`]
//! lists what a file would change.
//!
//! ```
//! use cyb_core::vehicle::VehicleParams;
//! use cyb_params::file::{check_combination, diff, parse, render};
//! use cyb_params::{ParamId as P, ParamTable};
//!
//! let vehicle = ParamTable::new(&VehicleParams::reference());
//! let text = render([(P::IndiRateKx, 100.0), (P::CtlOuter, 0.0)], "bench tune");
//! let file = parse(&text, "bench.toml").unwrap();
//! assert_eq!(file.get(P::IndiRateKx), Some(100.0));
//!
//! let changes = diff(&file, |id| Some(vehicle.get(id)));
//! assert_eq!(changes.len(), 1);
//! assert_eq!(changes[0].to_string(), "INDI_RATE_K_X: 120.0 → 100.0");
//! let applied = check_combination(&file, &vehicle).unwrap();
//! assert_eq!(applied.table.get(P::IndiRateKx), 100.0);
//!
//! let errors = parse("INDI_RATE_KX = 100.0\nINDI_RATE_K_Y = 900\n", "bad.toml").unwrap_err();
//! assert_eq!(
//!     errors.to_string(),
//!     "bad.toml:1: no parameter is named 'INDI_RATE_KX'; did you mean INDI_RATE_K_X?\n\
//!      bad.toml:2: INDI_RATE_K_Y = 900: allowed 1 … 200 1/s"
//! );
//! ```

mod combination;
mod convert;
mod diff;
mod error;
mod parse;
mod render;
mod suggest;
mod value_text;

pub use combination::{Applied, check_combination};
pub use diff::{DiffEntry, diff};
pub use error::{ParamFileError, ParamFileErrors, Problem};
pub use parse::parse;
pub use render::render;
pub use value_text::value_to_string;

use crate::table::ParamId;

/// One `NAME = value` of a parameter file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamEntry {
    /// The parameter.
    pub id: ParamId,
    /// Its value: finite, within range, whole for an integer type (`-0.0` stored as `0.0`).
    pub value: f32,
    /// The 1-based line of its key.
    pub line: usize,
}

/// A parameter file whose every entry is valid on its own: the result of [`parse`].
///
/// Holds each parameter at most once (a key given twice is malformed TOML), in file order.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamFile {
    file: String,
    entries: Vec<ParamEntry>,
}

impl ParamFile {
    /// The file's name, as given to [`parse`].
    pub fn name(&self) -> &str {
        &self.file
    }

    /// Every entry, in file order.
    pub fn entries(&self) -> &[ParamEntry] {
        &self.entries
    }

    /// The file's value of `id`, or `None` when the file does not set it.
    pub fn get(&self, id: ParamId) -> Option<f32> {
        self.entries.iter().find(|e| e.id == id).map(|e| e.value)
    }

    /// Every `(parameter, value)`, in file order: what [`render`] takes.
    pub fn values(&self) -> impl Iterator<Item = (ParamId, f32)> + '_ {
        self.entries.iter().map(|e| (e.id, e.value))
    }

    /// The number of entries.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// True when the file sets no parameter.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}
