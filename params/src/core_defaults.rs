//! The core's own constructors, gathered once: the table's default expressions read from here, so
//! the defaults are what the core flies without a table.

use crate::choices::GeoGainSet;
use cyb_core::allocation::WlsConfig;
use cyb_core::control::inner::{IndiConfig, PidGains};
use cyb_core::control::outer::GeometricGains;
use cyb_core::estimation::EskfConfig;
use cyb_core::scheduler::{Selection, StackConfig};
use cyb_core::trajectory::feasibility::FeasibilityLimits;
use cyb_core::variants::{EstimatorKind, InnerKind, OuterKind};
use cyb_core::vehicle::VehicleParams;

/// Every configuration the table's defaults come from.
pub(crate) struct CoreDefaults {
    /// `IndiConfig::default()`.
    pub indi: IndiConfig,
    /// `PidGains::default()`.
    pub pid: PidGains,
    /// Which geometric set the stack flies on: matched to the inner loop unless `StackConfig`
    /// configures one.
    pub geo_gain_set: GeoGainSet,
    /// The custom `GEO_*` values: the set `StackConfig` configures, else `GeometricGains::agile()`.
    pub geo_custom: GeometricGains,
    /// `EskfConfig::default()`.
    pub eskf: EskfConfig,
    /// `WlsConfig::default()`.
    pub wls: WlsConfig,
    /// `StackConfig::default()` (its supervisor thresholds are `SupervisorConfig::default()`, its MPC
    /// tuning `MpcTuning::default()`).
    pub stack: StackConfig,
    /// The selection the SITL flies by default.
    pub selection: Selection,
    /// `FeasibilityLimits::default()`: what an uploaded trajectory is checked against.
    pub feasibility: FeasibilityLimits,
}

impl CoreDefaults {
    /// The core's defaults for `vehicle`. None of them depends on the vehicle at present (the MPCs
    /// take their input bounds from the vehicle itself); the table is still built per vehicle, so
    /// that one can.
    pub fn new(vehicle: &VehicleParams) -> Self {
        let _ = vehicle;
        let stack = StackConfig::default();
        Self {
            indi: IndiConfig::default(),
            pid: PidGains::default(),
            geo_gain_set: match stack.geometric_gains {
                None => GeoGainSet::Matched,
                Some(_) => GeoGainSet::Custom,
            },
            geo_custom: stack.geometric_gains.unwrap_or_else(GeometricGains::agile),
            eskf: EskfConfig::default(),
            wls: WlsConfig::default(),
            stack,
            selection: DEFAULT_SELECTION,
            feasibility: FeasibilityLimits::default(),
        }
    }
}

/// The selection the flight stack is built with unless `CTL_*` say otherwise: geometric over INDI on
/// the ESKF, the SITL's default (the core has no `Selection::default`).
pub(crate) const DEFAULT_SELECTION: Selection =
    Selection { outer: OuterKind::Geometric, inner: InnerKind::Indi, estimator: EstimatorKind::Eskf };
