//! Lookups on [`ParamId`]: by index, by name, and to its metadata.

use crate::meta::ParamMeta;
use crate::table::{COUNT, META, ParamId};

impl ParamId {
    /// The index in the table (MAVLink `param_index`), `0 .. COUNT`.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The parameter at `index`, or `None` when `index ≥ COUNT`.
    pub fn from_index(index: usize) -> Option<ParamId> {
        ParamId::ALL.get(index).copied()
    }

    /// The parameter called `name` (exact, case-sensitive, as MAVLink sends it), or `None`.
    pub fn from_name(name: &str) -> Option<ParamId> {
        META.iter().find(|m| m.name == name).map(|m| m.id)
    }

    /// Everything the table declares about it.
    pub fn meta(self) -> &'static ParamMeta {
        // In bounds: `META` has one entry per variant, in variant order (checked by a test).
        &META[self.index()]
    }

    /// The MAVLink name, e.g. `"INDI_RATE_K_X"`.
    pub fn name(self) -> &'static str {
        self.meta().name
    }
}

const _: () = assert!(COUNT <= u16::MAX as usize, "indices go out as u16 (MAVLink param_index)");

#[cfg(test)]
mod tests {
    use super::*;
    use crate::NAME_MAX_BYTES;

    #[test]
    fn names_are_short_upper_case_and_unique() {
        for (i, m) in META.iter().enumerate() {
            assert!(m.name.len() <= NAME_MAX_BYTES, "{} is longer than {NAME_MAX_BYTES}", m.name);
            assert!(
                m.name.bytes().all(|b| b.is_ascii_uppercase() || b.is_ascii_digit() || b == b'_'),
                "{} is not upper case",
                m.name
            );
            assert!(META[..i].iter().all(|o| o.name != m.name), "{} is declared twice", m.name);
        }
    }

    #[test]
    fn index_and_name_round_trip() {
        for (i, id) in ParamId::ALL.iter().enumerate() {
            assert_eq!(id.index(), i);
            assert_eq!(id.meta().id, *id);
            assert_eq!(ParamId::from_index(i), Some(*id));
            assert_eq!(ParamId::from_name(id.name()), Some(*id));
        }
        assert_eq!(ParamId::from_index(COUNT), None);
        assert_eq!(ParamId::from_name("INDI_RATE_K_X"), Some(ParamId::IndiRateKx));
        assert_eq!(ParamId::from_name("indi_rate_k_x"), None);
        assert_eq!(ParamId::from_name("NO_SUCH_PARAM"), None);
    }
}
