//! [`StagedValues`]: parameter values changed one by one aside from the live table, then applied
//! to it as one ([`ParamTable::commit`]): all of them in one version step, or none.
//!
//! Each staged value is checked alone when staged (finite, in range, whole for an integer type);
//! the combination is checked once, at the commit, against the live table as it is then: the
//! result is the live values with every staged one laid over them, and it must pass
//! the consistency check ([`Conflict`]) as a whole. Intermediate combinations are never checked,
//! so values that only agree together (`LOOP_INNER_HZ` with `INDI_SYNC_HZ`) can be staged in any
//! order.

use crate::consistency::{self, Conflict};
use crate::param_table::ParamTable;
use crate::refusal::{SetRefused, check_value};
use crate::table::{COUNT, ParamId};

/// Values staged for one commit (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct StagedValues {
    values: [f32; COUNT],
    staged: [bool; COUNT],
}

/// What a commit did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Committed {
    /// Staged values that differed from the live ones.
    pub changed: usize,
    /// Of those, the ones that take effect after a reboot.
    pub at_reboot: usize,
    /// The table's version after the commit (one step when anything changed).
    pub version: u32,
}

impl Default for StagedValues {
    fn default() -> Self {
        Self { values: [0.0; COUNT], staged: [false; COUNT] }
    }
}

impl StagedValues {
    /// Stages `value` for `id` when it is valid alone; a refusal leaves what was staged.
    pub fn stage(&mut self, id: ParamId, value: f32) -> Result<f32, SetRefused> {
        let value = check_value(id, value)?;
        self.values[id.index()] = value;
        self.staged[id.index()] = true;
        Ok(value)
    }

    /// The staged value of `id`, if one is.
    pub fn get(&self, id: ParamId) -> Option<f32> {
        self.staged[id.index()].then_some(self.values[id.index()])
    }

    /// How many parameters are staged.
    pub fn len(&self) -> usize {
        self.staged.iter().filter(|s| **s).count()
    }

    /// True when nothing is staged.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The live `values` with every staged value laid over them.
    fn over(&self, values: &[f32; COUNT]) -> [f32; COUNT] {
        let mut out = *values;
        for ((o, v), s) in out.iter_mut().zip(&self.values).zip(&self.staged) {
            if *s {
                *o = *v;
            }
        }
        out
    }
}

impl ParamTable {
    /// Applies every staged value at once (module docs); on a conflict the table is unchanged and
    /// the conflict names the parameter to blame ([`Conflict::blamed`]).
    pub fn commit(&mut self, staged: &StagedValues) -> Result<Committed, Conflict> {
        let candidate = staged.over(self.values());
        consistency::check(&candidate)?;
        let mut changed = 0;
        let mut at_reboot = 0;
        for (id, (new, old)) in ParamId::ALL.iter().zip(candidate.iter().zip(self.values())) {
            if new.to_bits() != old.to_bits() {
                changed += 1;
                at_reboot += usize::from(id.meta().reboot_required);
            }
        }
        self.replace_values(candidate);
        Ok(Committed { changed, at_reboot, version: self.version() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ParamId as P;
    use cyb_core::vehicle::VehicleParams;

    fn table() -> ParamTable {
        ParamTable::new(&VehicleParams::reference())
    }

    #[test]
    fn a_commit_applies_every_staged_value_in_one_version_step() {
        let mut t = table();
        let mut s = StagedValues::default();
        s.stage(P::IndiRateKx, 100.0).unwrap();
        s.stage(P::PidRatePx, 12.0).unwrap();
        s.stage(P::LoopOuterHz, 200.0).unwrap();
        assert_eq!(t.get(P::IndiRateKx), 120.0, "staging leaves the live table");
        let c = t.commit(&s).unwrap();
        assert_eq!(c, Committed { changed: 3, at_reboot: 1, version: 1 });
        assert_eq!((t.get(P::IndiRateKx), t.get(P::PidRatePx), t.get(P::LoopOuterHz)), (100.0, 12.0, 200.0));
        assert_eq!(t.commit(&s).unwrap().version, 1, "nothing new: no version step");
    }

    #[test]
    fn values_that_only_agree_together_commit_in_any_order() {
        // Alone, LOOP_INNER_HZ = 250 breaks INDI_SYNC_HZ = 200 (not below 0.45 × 250 Hz); with
        // INDI_SYNC_HZ lowered in the same commit it does not.
        let mut t = table();
        t.set(P::IndiSyncHz, 200.0).unwrap();
        let mut s = StagedValues::default();
        s.stage(P::LoopInnerHz, 250.0).unwrap();
        s.stage(P::IndiSyncHz, 100.0).unwrap();
        t.commit(&s).unwrap();
        assert_eq!((t.get(P::LoopInnerHz), t.get(P::IndiSyncHz)), (250.0, 100.0));
    }

    #[test]
    fn a_conflict_refuses_the_whole_commit_and_names_the_parameter() {
        let mut t = table();
        t.set(P::IndiSyncHz, 200.0).unwrap();
        let before = t.clone();
        let mut s = StagedValues::default();
        s.stage(P::PidRatePx, 12.0).unwrap();
        s.stage(P::LoopInnerHz, 250.0).unwrap();
        let e = t.commit(&s).unwrap_err();
        assert_eq!(e.blamed(), Some(P::IndiSyncHz));
        assert_eq!(t, before, "nothing applied, the valid value neither");
    }

    #[test]
    fn a_value_invalid_alone_is_not_staged() {
        let mut s = StagedValues::default();
        s.stage(P::IndiRateKx, 100.0).unwrap();
        assert!(matches!(s.stage(P::IndiRateKx, 900.0), Err(SetRefused::OutOfRange { .. })));
        assert!(matches!(s.stage(P::MpcIter, 1.5), Err(SetRefused::NotInteger { .. })));
        assert_eq!((s.get(P::IndiRateKx), s.get(P::MpcIter), s.len()), (Some(100.0), None, 1));
    }
}
