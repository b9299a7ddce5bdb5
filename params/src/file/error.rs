//! What can be wrong with a parameter file ([`Problem`]), where ([`ParamFileError`]), and every
//! problem of one file together ([`ParamFileErrors`]).

use super::ParamFile;
use crate::meta::{ParamMeta, ParamType};
use crate::refusal::{SetRefused, write_allowed};
use crate::table::ParamId;
use std::fmt;

/// One problem of a parameter file. `Display` names the parameter (or the key) and says what is
/// allowed, in the vehicle's wording where the vehicle has one (`NAME = value: allowed lo … hi unit`).
#[derive(Clone, Debug, PartialEq)]
pub enum Problem {
    /// The text is not valid TOML (duplicate keys included); `message` is the `toml` crate's.
    Toml {
        /// 1-based column (in characters) where the parser stopped.
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// A top-level key that names no parameter.
    UnknownName {
        /// The key as written.
        name: String,
        /// The closest known name, when it is close enough to be a likely typo.
        suggestion: Option<ParamId>,
    },
    /// A table (`[section]`, a dotted key `a.b = 1`) whose name is not a parameter: parameters are
    /// top-level keys.
    Table {
        /// The table's name.
        name: String,
        /// The keys inside it, in file order: likely parameters put in the wrong place.
        keys: Vec<String>,
    },
    /// A value of a kind the parameter cannot take: a string, table, array, date-time, or a boolean
    /// for a parameter that is not a `bool`.
    WrongType {
        /// The parameter.
        id: ParamId,
        /// What the file gives, with its article: `"a string"`, `"an array"`, …
        found: &'static str,
    },
    /// A string for an `enum` or `bool` parameter that is none of its labels.
    UnknownLabel {
        /// The parameter.
        id: ParamId,
        /// The string as written, without quotes.
        label: String,
    },
    /// `nan`, `inf` or `-inf`.
    NotFinite {
        /// The parameter.
        id: ParamId,
        /// The value as written.
        written: String,
    },
    /// A number with a fraction for an `int`, `bool` or `enum` parameter.
    NotWhole {
        /// The parameter.
        id: ParamId,
        /// The value as written.
        written: String,
    },
    /// A number outside the parameter's `[min, max]`.
    OutOfRange {
        /// The parameter.
        id: ParamId,
        /// The value as written.
        written: String,
    },
    /// A value the vehicle's table refuses with the others: a combination the core's validators
    /// refuse, or a controller the firmware lacks ([`check_combination`](super::check_combination)).
    Refused(SetRefused),
}

impl Problem {
    /// The parameter concerned, when the problem is about a known one.
    pub fn id(&self) -> Option<ParamId> {
        match self {
            Problem::Toml { .. } | Problem::UnknownName { .. } | Problem::Table { .. } => None,
            Problem::WrongType { id, .. }
            | Problem::UnknownLabel { id, .. }
            | Problem::NotFinite { id, .. }
            | Problem::NotWhole { id, .. }
            | Problem::OutOfRange { id, .. } => Some(*id),
            Problem::Refused(refused) => refused.id(),
        }
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Problem::Toml { column, message } => write!(f, "invalid TOML at column {column}: {message}"),
            Problem::UnknownName { name, suggestion } => {
                write!(f, "no parameter is named '{name}'")?;
                match suggestion {
                    Some(id) => write!(f, "; did you mean {}?", id.name()),
                    None => Ok(()),
                }
            }
            Problem::Table { name, keys } => {
                write!(f, "table '{name}'")?;
                if let Some((first, rest)) = keys.split_first() {
                    write!(f, " (holding {first}")?;
                    for key in rest.iter().take(TABLE_KEYS_SHOWN - 1) {
                        write!(f, ", {key}")?;
                    }
                    match rest.len().checked_sub(TABLE_KEYS_SHOWN - 1) {
                        Some(more) if more > 0 => write!(f, " and {more} more)")?,
                        _ => f.write_str(")")?,
                    }
                }
                f.write_str(": parameters must be top-level keys, `NAME = value`, before any [section]")
            }
            Problem::WrongType { id, found } => {
                write!(f, "{}: {found} is not a value of this parameter; expected ", id.name())?;
                write_expected(f, id.meta())
            }
            Problem::UnknownLabel { id, label } => {
                write!(f, "{} = \"{label}\": no such choice; allowed ", id.name())?;
                write_allowed(f, id.meta())
            }
            Problem::NotFinite { id, written } => {
                write!(f, "{} = {written}: not a finite number; allowed ", id.name())?;
                write_allowed(f, id.meta())
            }
            Problem::NotWhole { id, written } => {
                write!(f, "{} = {written}: must be a whole number; allowed ", id.name())?;
                write_allowed(f, id.meta())
            }
            Problem::OutOfRange { id, written } => {
                write!(f, "{} = {written}: allowed ", id.name())?;
                write_allowed(f, id.meta())
            }
            Problem::Refused(refused) => write!(f, "{refused}"),
        }
    }
}

/// How many of a table's keys [`Problem::Table`]'s message lists before `and N more`.
const TABLE_KEYS_SHOWN: usize = 4;

/// What a parameter of `m`'s type takes, e.g. `a number, 1 … 200 1/s`.
fn write_expected(f: &mut fmt::Formatter<'_>, m: &ParamMeta) -> fmt::Result {
    f.write_str(match m.ty {
        ParamType::Float => "a number, ",
        ParamType::Int => "a whole number, ",
        ParamType::Bool => "true, false, ",
        ParamType::Enum(_) => "a label in quotes or its index, ",
    })?;
    write_allowed(f, m)
}

/// A [`Problem`] at a line of a file. `Display`: `FILE:LINE: MESSAGE`.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamFileError {
    /// The file's name as the caller gave it.
    pub file: String,
    /// 1-based line of the key (or, for malformed TOML, of where the parser stopped).
    pub line: usize,
    /// What is wrong.
    pub problem: Problem,
}

impl fmt::Display for ParamFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.file, self.line, self.problem)
    }
}

impl std::error::Error for ParamFileError {}

/// Every problem found in one file, in line order, and the part of the file that had none.
///
/// `Display` writes one line per problem, `FILE:LINE: MESSAGE`, without a final newline.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamFileErrors {
    pub(super) errors: Vec<ParamFileError>,
    pub(super) accepted: ParamFile,
}

impl ParamFileErrors {
    /// Every problem, in line order; never empty.
    pub fn errors(&self) -> &[ParamFileError] {
        &self.errors
    }

    /// The entries that have no problem, for a caller that chooses to apply part of a file rather
    /// than refuse it whole. From [`parse`](super::parse): the entries with a valid value, in file
    /// order, and none at all when the text is not valid TOML (its structure cannot be trusted).
    /// From [`check_combination`](super::check_combination): the entries the table accepted, in an
    /// order the vehicle accepts one at a time.
    pub fn accepted(&self) -> &ParamFile {
        &self.accepted
    }
}

impl fmt::Display for ParamFileErrors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, error) in self.errors.iter().enumerate() {
            if i > 0 {
                f.write_str("\n")?;
            }
            write!(f, "{error}")?;
        }
        Ok(())
    }
}

impl std::error::Error for ParamFileErrors {}
