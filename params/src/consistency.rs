//! Checks across parameters: the configurations the snapshot builds must pass the core's own
//! validators, and the controller selection must name implementations compiled into this build. Every single value is already within its range, and the ranges lie inside the
//! validators' ones, so what is left is a combination, e.g. `INDI_SYNC_HZ` ≥ 0.45 × `LOOP_INNER_HZ`.

use crate::snapshot::ParamSnapshot;
use crate::table::{COUNT, ParamId};
use core::fmt;
use cyb_core::allocation::WlsConfigError;
use cyb_core::control::inner::indi::IndiConfigError;

/// A combination of values that a core validator refuses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Conflict {
    /// `IndiConfig::validate` refuses the INDI configuration.
    Indi(IndiConfigError),
    /// `WlsConfig::validate` refuses the allocation configuration.
    Allocation(WlsConfigError),
    /// The selection names an implementation this firmware was built without.
    NotCompiled {
        /// `CTL_OUTER`, `CTL_INNER` or `CTL_ESTIMATOR`.
        id: ParamId,
        /// The implementation's name.
        name: &'static str,
    },
}

impl Conflict {
    /// The parameter behind the field the validator named (`sync_cutoff_hz` → `INDI_SYNC_HZ`), if
    /// the table holds that field.
    pub fn blamed(&self) -> Option<ParamId> {
        use ParamId as P;
        Some(match self {
            Conflict::NotCompiled { id, .. } => *id,
            Conflict::Indi(e) => match e.field {
                "rate_gain_per_s.x" => P::IndiRateKx,
                "rate_gain_per_s.y" => P::IndiRateKy,
                "rate_gain_per_s.z" => P::IndiRateKz,
                "actuator_lead_s" => P::IndiActLead,
                "feedforward" => P::IndiFfScale,
                "sample_rate_hz" => P::LoopInnerHz,
                "sync_cutoff_hz" => P::IndiSyncHz,
                "thrust_correction" => P::IndiThrCorr,
                "max_thrust_correction" => P::IndiThrCorrMx,
                "max_torque_increment_nm" => P::IndiTqIncMax,
                "feedback_stale_s" => P::IndiFbStale,
                "ground_gain" => P::IndiGroundK,
                "overrun_periods" => P::IndiOverrun,
                _ => return None,
            },
            Conflict::Allocation(e) => match e.field {
                "thrust_weight" => P::AllocWThrust,
                "roll_weight" => P::AllocWRoll,
                "pitch_weight" => P::AllocWPitch,
                "yaw_weight" => P::AllocWYaw,
                "regularisation" => P::AllocEps,
                "max_iterations" => P::AllocIterMax,
                _ => return None,
            },
        })
    }
}

impl fmt::Display for Conflict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Conflict::Indi(e) => write!(f, "the INDI configuration would be invalid ({e})"),
            Conflict::Allocation(e) => write!(f, "the allocation configuration would be invalid ({e})"),
            Conflict::NotCompiled { name, .. } => write!(f, "'{name}' is not compiled into this firmware"),
        }
    }
}

/// Checks a full set of values, each already in range.
pub(crate) fn check(values: &[f32; COUNT]) -> Result<(), Conflict> {
    let snap = ParamSnapshot::from_values(*values, 0);
    snap.indi_config().map_err(Conflict::Indi)?;
    snap.wls_config().map_err(Conflict::Allocation)?;
    let sel = snap.selection();
    for (id, compiled, name) in [
        (ParamId::CtlOuter, sel.outer.is_compiled(), sel.outer.name()),
        (ParamId::CtlInner, sel.inner.is_compiled(), sel.inner.name()),
        (ParamId::CtlEstimator, sel.estimator.is_compiled(), sel.estimator.name()),
    ] {
        if !compiled {
            return Err(Conflict::NotCompiled { id, name });
        }
    }
    Ok(())
}
