//! [`ParamTable`]: the values, their defaults for one vehicle, and the version that counts accepted
//! changes.

use crate::consistency;
use crate::core_defaults::CoreDefaults;
use crate::meta::ParamMeta;
use crate::refusal::{SetOutcome, SetRefused, check_value};
use crate::snapshot::ParamSnapshot;
use crate::table::{COUNT, ParamId, raw_defaults};
use cyb_core::vehicle::VehicleParams;

/// The live parameter values of one vehicle.
///
/// Every value is always within its range and the set as a whole passes the core's validators: a
/// set that would break either is refused and changes nothing. `version` increments (wrapping) on
/// every accepted change.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamTable {
    values: [f32; COUNT],
    defaults: [f32; COUNT],
    version: u32,
}

impl ParamTable {
    /// The table for `vehicle`, every value at its default, version 0.
    ///
    /// The defaults come from the core's constructors (`IndiConfig::default()`, `PidGains::default()`,
    /// `GeometricGains::agile()`, `EskfConfig::default()`, `WlsConfig::default()`,
    /// `StackConfig::default()` with its `MpcTuning::default()`); none depends on `vehicle` at
    /// present. A default outside its parameter's range would be clamped into it (none is).
    pub fn new(vehicle: &VehicleParams) -> Self {
        let mut defaults = raw_defaults(&CoreDefaults::new(vehicle));
        for (value, id) in defaults.iter_mut().zip(ParamId::ALL) {
            let m = id.meta();
            *value = value.clamp(m.min, m.max);
        }
        Self { values: defaults, defaults, version: 0 }
    }

    /// The values and the version now, as one `Copy` value: what the control loop takes per tick.
    pub fn snapshot(&self) -> ParamSnapshot {
        ParamSnapshot::from_values(self.values, self.version)
    }

    /// The version: it increments on every accepted change.
    pub fn version(&self) -> u32 {
        self.version
    }

    /// The current value of `id`.
    pub fn get(&self, id: ParamId) -> f32 {
        self.values[id.index()]
    }

    /// The default of `id` for this table's vehicle.
    pub fn default_value(&self, id: ParamId) -> f32 {
        self.defaults[id.index()]
    }

    /// Every value, indexed by [`ParamId::index`].
    pub fn values(&self) -> &[f32; COUNT] {
        &self.values
    }

    /// Every parameter's metadata with its current value, in index order (a `PARAM_VALUE` list).
    pub fn iter(&self) -> impl Iterator<Item = (&'static ParamMeta, f32)> + '_ {
        ParamMeta::all().iter().zip(self.values.iter().copied())
    }

    /// Sets `id` to `value` if it is finite, within range, whole for an integer type, and leaves the
    /// core's configurations valid; otherwise changes nothing.
    pub fn set(&mut self, id: ParamId, value: f32) -> Result<SetOutcome, SetRefused> {
        let value = check_value(id, value)?;
        let previous = self.values[id.index()];
        if previous.to_bits() == value.to_bits() {
            return Ok(SetOutcome::Unchanged);
        }
        let mut candidate = self.values;
        candidate[id.index()] = value;
        consistency::check(&candidate).map_err(|conflict| SetRefused::Conflict { id, value, conflict })?;
        self.values = candidate;
        self.version = self.version.wrapping_add(1);
        let version = self.version;
        Ok(if id.meta().reboot_required {
            SetOutcome::ChangedAtReboot { previous, version }
        } else {
            SetOutcome::Changed { previous, version }
        })
    }

    /// [`ParamTable::set`] by index (MAVLink `param_index`).
    pub fn set_by_index(&mut self, index: usize, value: f32) -> Result<SetOutcome, SetRefused> {
        let id = ParamId::from_index(index).ok_or(SetRefused::UnknownIndex(index))?;
        self.set(id, value)
    }

    /// [`ParamTable::set`] by name (MAVLink `param_id`, exact).
    pub fn set_by_name(&mut self, name: &str, value: f32) -> Result<SetOutcome, SetRefused> {
        let id = ParamId::from_name(name).ok_or_else(|| SetRefused::unknown_name(name))?;
        self.set(id, value)
    }

    /// Puts every value back to its default (one version step if anything changed).
    pub fn reset_to_defaults(&mut self) {
        self.replace_values(self.defaults);
    }

    /// Every default, indexed by [`ParamId::index`].
    pub(crate) fn defaults(&self) -> &[f32; COUNT] {
        &self.defaults
    }

    /// Replaces all values with `values` (already checked); one version step if anything changed.
    pub(crate) fn replace_values(&mut self, values: [f32; COUNT]) {
        let same = self.values.iter().zip(&values).all(|(a, b)| a.to_bits() == b.to_bits());
        if !same {
            self.values = values;
            self.version = self.version.wrapping_add(1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ParamId as P;
    use crate::consistency::Conflict;
    use cyb_core::variants::{InnerKind, OuterKind};
    extern crate std;
    use std::string::ToString;

    fn table() -> ParamTable {
        ParamTable::new(&VehicleParams::reference())
    }

    #[test]
    fn defaults_lie_within_range_and_integers_are_exact() {
        let t = table();
        for id in ParamId::ALL {
            let m = id.meta();
            let d = t.default_value(id);
            assert!(m.min <= d && d <= m.max, "{} default {d} outside {} … {}", m.name, m.min, m.max);
            assert!(m.min < m.max, "{} has an empty range", m.name);
            if m.ty.is_integer() {
                for v in [m.min, m.max, d] {
                    assert_eq!(v, (v as i32) as f32, "{} has a fractional bound or default", m.name);
                    assert!(v.abs() <= 16_777_216.0, "{}: {v} is not exact in f32", m.name);
                }
            }
            if !m.ty.labels().is_empty() {
                assert_eq!((m.min, m.max), (0.0, (m.ty.labels().len() - 1) as f32), "{}", m.name);
            }
        }
        // The clamp in `new` changed nothing for the reference vehicle.
        let raw = raw_defaults(&CoreDefaults::new(&VehicleParams::reference()));
        assert_eq!(&raw, t.values());
    }

    #[test]
    fn every_bound_alone_is_accepted() {
        for id in ParamId::ALL {
            let m = id.meta();
            for v in [m.min, m.max] {
                let mut t = table();
                let r = t.set(id, v);
                // A selection bound may name an implementation this build lacks (CTL_OUTER's
                // last, `nn`): that one refusal is the point of the selection check.
                if let Err(SetRefused::Conflict { conflict: Conflict::NotCompiled { .. }, .. }) = r {
                    continue;
                }
                assert!(r.is_ok(), "{} = {v}: {r:?}", m.name);
                assert!(t.snapshot().indi_config().is_ok() && t.snapshot().wls_config().is_ok());
            }
        }
    }

    #[test]
    fn a_controller_this_build_lacks_is_refused_and_named() {
        let mut t = table();
        // This crate alone builds the core with geometric only; a workspace build unifies every
        // outer loop in, and then each one is accepted.
        for (i, kind) in OuterKind::ALL.iter().enumerate() {
            let r = t.set(P::CtlOuter, i as f32);
            if kind.is_compiled() {
                assert!(r.is_ok(), "{}: {r:?}", kind.name());
            } else {
                assert_eq!(
                    r.unwrap_err().to_string(),
                    format!("CTL_OUTER = {i}: '{}' is not compiled into this firmware", kind.name())
                );
            }
            let _ = t.set(P::CtlOuter, 0.0);
        }
        assert_eq!(t.get(P::CtlOuter), 0.0);
        let pid = InnerKind::ALL.iter().position(|k| *k == InnerKind::Pid).unwrap() as f32;
        assert!(t.set(P::CtlInner, pid).is_ok());
    }

    #[test]
    fn an_accepted_set_takes_effect_and_bumps_the_version() {
        let mut t = table();
        let before = t.snapshot();
        let r = t.set(P::IndiRateKx, 100.0).unwrap();
        assert_eq!(r, SetOutcome::Changed { previous: 120.0, version: 1 });
        assert_eq!(t.get(P::IndiRateKx), 100.0);
        let after = t.snapshot();
        assert_eq!((before.version(), after.version()), (0, 1));
        assert_eq!(after.get(P::IndiRateKx), 100.0);
        assert_eq!(before.get(P::IndiRateKx), 120.0, "a snapshot is a copy");
        assert_eq!(t.set(P::IndiRateKx, 100.0), Ok(SetOutcome::Unchanged));
        assert_eq!(t.version(), 1);
        let r = t.set_by_name("LOOP_OUTER_HZ", 200.0).unwrap();
        assert_eq!(r, SetOutcome::ChangedAtReboot { previous: 250.0, version: 2 });
        let (meta, value) = t.iter().nth(P::LoopOuterHz.index()).unwrap();
        assert_eq!((meta.name, value), ("LOOP_OUTER_HZ", 200.0));
        assert_eq!(t.iter().count(), COUNT);
        let index = P::MpcHorizon.index();
        assert!(t.set_by_index(index, 10.0).is_ok());
        assert_eq!(t.snapshot().get_i32(P::MpcHorizon), 10);
    }

    #[test]
    fn refused_sets_change_nothing_and_say_why() {
        let mut t = table();
        let before = t.clone();
        for v in [900.0, 0.5, f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            let r = t.set(P::IndiRateKx, v).unwrap_err();
            assert!(r.to_string().contains("allowed 1 … 200 1/s"), "{r}");
            assert_eq!(r.id(), Some(P::IndiRateKx));
        }
        assert!(matches!(t.set(P::MpcIter, 1.5), Err(SetRefused::NotInteger { .. })));
        assert!(matches!(t.set(P::CtlInner, 2.0), Err(SetRefused::OutOfRange { .. })));
        assert_eq!(t.set_by_name("NO_SUCH", 1.0), Err(SetRefused::unknown_name("NO_SUCH")));
        assert_eq!(t.set_by_index(COUNT, 1.0), Err(SetRefused::UnknownIndex(COUNT)));
        assert_eq!(t, before);
    }

    #[test]
    fn a_set_that_breaks_the_indi_configuration_is_refused() {
        let mut t = table();
        t.set(P::IndiSyncHz, 200.0).unwrap();
        let before = t.clone();
        // 200 Hz is not below 0.45 × 250 Hz.
        let r = t.set(P::LoopInnerHz, 250.0).unwrap_err();
        let SetRefused::Conflict { conflict, .. } = &r else { panic!("{r:?}") };
        assert!(matches!(conflict, Conflict::Indi(e) if e.field == "sync_cutoff_hz"));
        assert_eq!(conflict.blamed(), Some(P::IndiSyncHz));
        assert!(r.to_string().starts_with("LOOP_INNER_HZ = 250: the INDI configuration would be invalid"));
        assert_eq!(t, before);
        assert!(t.snapshot().indi_config().is_ok());
    }

    #[test]
    fn reset_restores_the_defaults() {
        let mut t = table();
        t.set(P::PidRatePx, 12.0).unwrap();
        t.reset_to_defaults();
        assert_eq!(t.values(), t.defaults());
        assert_eq!(t.version(), 2);
        t.reset_to_defaults();
        assert_eq!(t.version(), 2);
    }
}
