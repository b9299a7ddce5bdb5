//! [`ParamTable::load`]: the newest valid slot over the defaults, each stored value checked like a
//! set, and a [`LoadReport`] of what was applied, skipped and rejected.

use super::slot_image::{Record, verify};
use super::slot_state::{SlotState, inspect_both, newest_valid};
use super::storage::{SLOT_BYTES, Slot, Storage};
use crate::ParamName;
use crate::consistency::{self, Conflict};
use crate::param_table::ParamTable;
use crate::refusal::{SetRefused, check_value, cut_name};
use crate::table::{COUNT, ParamId};
use core::fmt;

/// How many skipped names and rejected values a report lists (it counts all of them).
pub const MAX_REPORTED: usize = 16;

/// Where the loaded values came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoadSource {
    /// This slot, the newest valid one.
    Slot {
        /// Which slot.
        slot: Slot,
        /// Its generation.
        generation: u32,
    },
    /// No slot held a valid table: every value is its default.
    Defaults,
}

/// What a load did.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadReport {
    /// Where the values came from.
    pub source: LoadSource,
    /// What each slot held, `[A, B]`.
    pub slots: [SlotState; 2],
    /// Parameters whose stored value was applied.
    pub applied: u16,
    /// Parameters of this table the record does not hold (a newer firmware): they keep their default.
    pub missing: u16,
    /// Stored names this table does not know, skipped: the first [`MAX_REPORTED`].
    pub unknown: heapless::Vec<ParamName, MAX_REPORTED>,
    /// How many stored names were unknown.
    pub unknown_count: u16,
    /// Stored values refused (out of range, not whole, or in conflict), which keep their default:
    /// the first [`MAX_REPORTED`].
    pub rejected: heapless::Vec<SetRefused, MAX_REPORTED>,
    /// How many stored values were refused.
    pub rejected_count: u16,
    /// Set when the stored values together broke a core validator in a way no single stored value
    /// explains: all of them were dropped for the defaults.
    pub conflict_reset: Option<Conflict>,
}

impl LoadReport {
    fn new(slots: [SlotState; 2]) -> Self {
        Self {
            source: LoadSource::Defaults,
            slots,
            applied: 0,
            missing: COUNT as u16,
            unknown: heapless::Vec::new(),
            unknown_count: 0,
            rejected: heapless::Vec::new(),
            rejected_count: 0,
            conflict_reset: None,
        }
    }

    fn note_unknown(&mut self, name: &str) {
        self.unknown_count = self.unknown_count.saturating_add(1);
        // A full list drops the name; the count keeps it.
        let _ = self.unknown.push(cut_name(name));
    }

    fn note_rejected(&mut self, refusal: SetRefused) {
        self.rejected_count = self.rejected_count.saturating_add(1);
        // A full list drops the refusal; the count keeps it.
        let _ = self.rejected.push(refusal);
    }

    /// True when every stored value was applied and the record held every parameter.
    pub fn is_clean(&self) -> bool {
        matches!(self.source, LoadSource::Slot { .. })
            && self.missing == 0
            && self.unknown_count == 0
            && self.rejected_count == 0
            && self.conflict_reset.is_none()
    }
}

impl fmt::Display for LoadReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [a, b] = &self.slots;
        match self.source {
            LoadSource::Defaults => return write!(f, "no valid table (slot A: {a}, slot B: {b}): defaults"),
            LoadSource::Slot { slot, generation } => {
                write!(f, "slot {slot:?}, generation {generation}: {} applied", self.applied)?
            }
        }
        if self.missing > 0 {
            write!(f, ", {} not stored (defaults)", self.missing)?;
        }
        if self.unknown_count > 0 {
            write!(f, "; {} unknown skipped:", self.unknown_count)?;
            for name in &self.unknown {
                write!(f, " {name}")?;
            }
        }
        if self.rejected_count > 0 {
            write!(f, "; {} rejected:", self.rejected_count)?;
            for (i, r) in self.rejected.iter().enumerate() {
                write!(f, "{} {r}", if i == 0 { "" } else { ";" })?;
            }
        }
        if let Some(c) = &self.conflict_reset {
            write!(f, "; stored values dropped for the defaults: {c}")?;
        }
        Ok(())
    }
}

impl ParamTable {
    /// Replaces every value with the defaults overlaid by the newest valid slot of `storage`.
    ///
    /// Each stored value is checked like a [`set`](ParamTable::set): an unknown name is skipped, a
    /// value out of range (or not whole) is rejected and keeps the default, and a value that
    /// breaks a core validator together with the others is rejected too. With no valid slot,
    /// every value is its default. The version steps once if any value changed.
    pub fn load<S: Storage>(&mut self, storage: &mut S) -> LoadReport {
        let mut buf = [0u8; SLOT_BYTES];
        let mut report = LoadReport::new(inspect_both(storage, &mut buf));
        let mut values = *self.defaults();
        if let Some((slot, generation)) = newest_valid(&report.slots) {
            let record = match storage.read_slot(slot, &mut buf) {
                Ok(()) => verify(&buf).ok(),
                Err(_) => None,
            };
            if let Some(record) = record {
                report.source = LoadSource::Slot { slot, generation };
                self.overlay(&record, &mut values, &mut report);
            } else {
                // The slot changed between the two reads: take nothing from it.
                report.slots[slot.index()] = SlotState::ReadFailed;
            }
        }
        self.replace_values(values);
        report
    }

    /// Overlays the stored values of `record` onto `values` (the defaults).
    fn overlay(&self, record: &Record<'_>, values: &mut [f32; COUNT], report: &mut LoadReport) {
        let mut stored = [false; COUNT];
        let mut applied = [false; COUNT];
        for entry in record.entries() {
            let Some(id) = ParamId::from_name(entry.name) else {
                report.note_unknown(entry.name);
                continue;
            };
            stored[id.index()] = true;
            match check_value(id, entry.value) {
                Ok(v) => {
                    values[id.index()] = v;
                    applied[id.index()] = true;
                }
                Err(refusal) => report.note_rejected(refusal),
            }
        }
        // Each round reverts the value a validator blames; a table has only COUNT values to revert.
        for _ in 0..COUNT {
            let Err(conflict) = consistency::check(values) else { break };
            match conflict.blamed().filter(|id| applied[id.index()]) {
                Some(id) => {
                    let value = values[id.index()];
                    report.note_rejected(SetRefused::Conflict { id, value, conflict });
                    values[id.index()] = self.default_value(id);
                    applied[id.index()] = false;
                }
                None => {
                    *values = *self.defaults();
                    applied = [false; COUNT];
                    report.conflict_reset = Some(conflict);
                    break;
                }
            }
        }
        report.applied = applied.iter().filter(|&&a| a).count() as u16;
        report.missing = stored.iter().filter(|&&s| !s).count() as u16;
    }
}
