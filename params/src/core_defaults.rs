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
    /// The vehicle the table is for (the MPCTC's thrust and rate bounds).
    pub vehicle: VehicleParams,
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
    /// `StackConfig::default()` (its supervisor thresholds are `SupervisorConfig::default()`).
    pub stack: StackConfig,
    /// The selection the SITL flies by default.
    pub selection: Selection,
    /// `FeasibilityLimits::default()`: what an uploaded trajectory is checked against.
    pub feasibility: FeasibilityLimits,
}

impl CoreDefaults {
    /// The core's defaults for `vehicle`.
    pub fn new(vehicle: &VehicleParams) -> Self {
        let stack = StackConfig::default();
        Self {
            vehicle: *vehicle,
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

    /// Smallest collective thrust of the vehicle: every rotor at idle [N].
    pub fn min_collective_thrust_n(&self) -> f32 {
        self.vehicle.motor.min_thrust_n() * self.vehicle.rotor_count as f32
    }
}

/// The selection the flight stack is built with unless `CTL_*` say otherwise: geometric over INDI on
/// the ESKF, the SITL's default (the core has no `Selection::default`).
pub(crate) const DEFAULT_SELECTION: Selection =
    Selection { outer: OuterKind::Geometric, inner: InnerKind::Indi, estimator: EstimatorKind::Eskf };
