//! What a set does ([`SetOutcome`]) and why one is refused ([`SetRefused`]); the per-value check
//! (finite, in range, whole where the type is an integer) lives here too, shared by `set` and `load`.

use crate::ParamName;
use crate::consistency::Conflict;
use crate::meta::{ParamMeta, ParamType};
use crate::table::{COUNT, ParamId};
use core::fmt;

/// What an accepted set did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SetOutcome {
    /// The value changed; the next snapshot carries it and the new version.
    Changed {
        /// The value before.
        previous: f32,
        /// The table's version after the change.
        version: u32,
    },
    /// The value changed, but the flight stack reads it only when it is built: it takes effect at
    /// the next boot (once saved).
    ChangedAtReboot {
        /// The value before.
        previous: f32,
        /// The table's version after the change.
        version: u32,
    },
    /// The value equals the current one; nothing changed and the version stays.
    Unchanged,
}

/// Why a set was refused. Nothing changes on refusal. `Display` names the parameter, the value and
/// what is allowed, e.g. `INDI_RATE_K_X = 900: allowed 1 … 200 1/s`.
#[derive(Clone, Debug, PartialEq)]
pub enum SetRefused {
    /// No parameter has this name (cut to 16 bytes).
    UnknownName(ParamName),
    /// No parameter has this index.
    UnknownIndex(usize),
    /// NaN or infinite.
    NotFinite {
        /// The parameter.
        id: ParamId,
        /// The value offered.
        value: f32,
    },
    /// Outside `[min, max]`.
    OutOfRange {
        /// The parameter.
        id: ParamId,
        /// The value offered.
        value: f32,
    },
    /// Not a whole number, for an integer, bool or enum parameter.
    NotInteger {
        /// The parameter.
        id: ParamId,
        /// The value offered.
        value: f32,
    },
    /// In range, but with the other values it makes a configuration the core refuses.
    Conflict {
        /// The parameter.
        id: ParamId,
        /// The value offered.
        value: f32,
        /// What the core said.
        conflict: Conflict,
    },
}

impl SetRefused {
    /// The unknown-name refusal for `name`, cut to the longest valid name.
    pub fn unknown_name(name: &str) -> Self {
        SetRefused::UnknownName(cut_name(name))
    }

    /// The parameter refused, when it is known.
    pub fn id(&self) -> Option<ParamId> {
        match *self {
            SetRefused::UnknownName(_) | SetRefused::UnknownIndex(_) => None,
            SetRefused::NotFinite { id, .. }
            | SetRefused::OutOfRange { id, .. }
            | SetRefused::NotInteger { id, .. }
            | SetRefused::Conflict { id, .. } => Some(id),
        }
    }
}

/// `name`, cut after the last whole character that fits [`NAME_MAX_BYTES`](crate::NAME_MAX_BYTES).
pub(crate) fn cut_name(name: &str) -> ParamName {
    let mut cut = ParamName::new();
    for c in name.chars() {
        if cut.push(c).is_err() {
            break;
        }
    }
    cut
}

/// Checks `value` for `id` on its own: finite, within `[min, max]`, whole for an integer type.
/// Returns the value to store (`-0` becomes `0`).
pub(crate) fn check_value(id: ParamId, value: f32) -> Result<f32, SetRefused> {
    let m = id.meta();
    if !value.is_finite() {
        return Err(SetRefused::NotFinite { id, value });
    }
    if !(m.min..=m.max).contains(&value) {
        return Err(SetRefused::OutOfRange { id, value });
    }
    // Exact: the range lies within ±2²⁴ for integer types (checked by a test).
    if m.ty.is_integer() && (value as i32) as f32 != value {
        return Err(SetRefused::NotInteger { id, value });
    }
    Ok(value + 0.0)
}

/// Writes what `m` allows: `1 … 200 1/s`, `0 (off) or 1 (on)`, `0 … 3 (0 geometric, 1 mpctc, …)`.
pub(crate) fn write_allowed(f: &mut impl fmt::Write, m: &ParamMeta) -> fmt::Result {
    match m.ty {
        ParamType::Bool => f.write_str("0 (off) or 1 (on)"),
        ParamType::Enum(labels) => {
            write!(f, "{} … {} (", m.min, m.max)?;
            for (i, label) in labels.iter().enumerate() {
                let sep = if i == 0 { "" } else { ", " };
                write!(f, "{sep}{i} {label}")?;
            }
            f.write_str(")")
        }
        ParamType::Float | ParamType::Int => {
            write!(f, "{} … {}", m.min, m.max)?;
            if m.unit.is_empty() { Ok(()) } else { write!(f, " {}", m.unit) }
        }
    }
}

impl fmt::Display for SetRefused {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SetRefused::UnknownName(name) => write!(f, "no parameter is named '{name}'"),
            SetRefused::UnknownIndex(i) => write!(f, "no parameter has index {i} (the table has {COUNT})"),
            SetRefused::NotFinite { id, value } => {
                write!(f, "{} = {value}: not a finite number; allowed ", id.name())?;
                write_allowed(f, id.meta())
            }
            SetRefused::OutOfRange { id, value } => {
                write!(f, "{} = {value}: allowed ", id.name())?;
                write_allowed(f, id.meta())
            }
            SetRefused::NotInteger { id, value } => {
                write!(f, "{} = {value}: must be a whole number; allowed ", id.name())?;
                write_allowed(f, id.meta())
            }
            SetRefused::Conflict { id, value, conflict } => write!(f, "{} = {value}: {conflict}", id.name()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ParamId as P;
    extern crate std;
    use std::string::ToString;

    #[test]
    fn messages_name_the_parameter_the_value_and_the_range() {
        let r = check_value(P::IndiRateKx, 900.0).unwrap_err();
        assert_eq!(r.to_string(), "INDI_RATE_K_X = 900: allowed 1 … 200 1/s");
        let r = check_value(P::IndiRateKx, f32::NAN).unwrap_err();
        assert_eq!(r.to_string(), "INDI_RATE_K_X = NaN: not a finite number; allowed 1 … 200 1/s");
        let r = check_value(P::MpcHorizon, 2.5).unwrap_err();
        assert_eq!(r.to_string(), "MPC_HORIZON = 2.5: must be a whole number; allowed 1 … 20 stages");
        let r = check_value(P::CtlOuter, 7.0).unwrap_err();
        assert_eq!(r.to_string(), "CTL_OUTER = 7: allowed 0 … 3 (0 geometric, 1 mpctc, 2 nmpc, 3 nn)");
        let r = check_value(P::IndiSpinUp, 2.0).unwrap_err();
        assert_eq!(r.to_string(), "INDI_SPIN_UP = 2: allowed 0 (off) or 1 (on)");
        let long = SetRefused::unknown_name("A_NAME_FAR_LONGER_THAN_SIXTEEN");
        assert_eq!(long.to_string(), "no parameter is named 'A_NAME_FAR_LONGE'");
    }

    #[test]
    fn negative_zero_is_stored_as_zero() {
        let v = check_value(P::IndiActLead, -0.0).unwrap();
        assert!(v == 0.0 && v.is_sign_positive());
    }
}
