//! [`check_combination`]: whether the vehicle would accept a whole file, and in which order to write
//! it, before anything is written.

use super::error::{ParamFileError, ParamFileErrors, Problem};
use super::{ParamEntry, ParamFile};
use crate::param_table::ParamTable;
use crate::refusal::SetOutcome;

/// A file applied to a copy of the vehicle's table.
#[derive(Clone, Debug, PartialEq)]
pub struct Applied {
    /// The vehicle's values with every value of the file set.
    pub table: ParamTable,
    /// The entries that change a value, in an order in which the vehicle, holding the values it
    /// held when checked, accepts them one `PARAM_SET` at a time.
    pub write_order: Vec<ParamEntry>,
}

/// Applies every value of `file` to a copy of `base` (the vehicle's current values) and returns
/// the result, or every value the table still refuses in combination with the others
/// ([`Problem::Refused`], in the vehicle's words: `INDI_SYNC_HZ = 200: the INDI configuration would
/// be invalid (…)`, `CTL_OUTER = 1: 'mpctc' is not compiled into this firmware`).
///
/// The table checks each set against the values it holds at that moment, so a value may be
/// refused before another value of the file is set and accepted after (`LOOP_INNER_HZ` down only
/// once `INDI_SYNC_HZ` is down). The values are therefore set in file order and the refused ones
/// retried, pass after pass, until every one is accepted or a pass accepts none; the refusals
/// reported are those of that last pass. Nothing touches `base`: a ground station refuses a file
/// before writing anything, or writes [`Applied::write_order`].
pub fn check_combination(file: &ParamFile, base: &ParamTable) -> Result<Applied, ParamFileErrors> {
    let mut table = base.clone();
    let mut pending = file.entries().to_vec();
    let mut accepted = Vec::new();
    let mut write_order = Vec::new();
    loop {
        let offered = pending.len();
        let mut refused = Vec::new();
        for entry in pending {
            match table.set(entry.id, entry.value) {
                Ok(SetOutcome::Unchanged) => accepted.push(entry),
                Ok(SetOutcome::Changed { .. } | SetOutcome::ChangedAtReboot { .. }) => {
                    accepted.push(entry);
                    write_order.push(entry);
                }
                Err(refusal) => refused.push((entry, refusal)),
            }
        }
        if refused.is_empty() {
            return Ok(Applied { table, write_order });
        }
        if refused.len() == offered {
            let mut errors: Vec<ParamFileError> = refused
                .into_iter()
                .map(|(entry, refusal)| ParamFileError {
                    file: file.name().to_string(),
                    line: entry.line,
                    problem: Problem::Refused(refusal),
                })
                .collect();
            errors.sort_by_key(|e| e.line);
            let accepted = ParamFile { file: file.name().to_string(), entries: accepted };
            return Err(ParamFileErrors { errors, accepted });
        }
        pending = refused.into_iter().map(|(entry, _)| entry).collect();
    }
}
