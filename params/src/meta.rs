//! What the table says about each parameter: [`ParamMeta`], its [`ParamType`] and its [`Group`].

use crate::table::{self, ParamId};

/// The type of a parameter's value. Every value is held as an `f32`; the integer types hold whole
/// numbers within ±2²⁴, which `f32` represents exactly.
///
/// On the wire (MAVLink `PARAM_VALUE`/`PARAM_SET` with C_CAST encoding) a float goes as `REAL32` and
/// every integer-like type as `INT32`, its value cast to the float field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamType {
    /// A real number (MAVLink `REAL32`).
    Float,
    /// A whole number (MAVLink `INT32`).
    Int,
    /// 0 = off, 1 = on (MAVLink `INT32`).
    Bool,
    /// A choice: the value is an index into these labels, `0 ..= len − 1` (MAVLink `INT32`).
    Enum(&'static [&'static str]),
}

impl ParamType {
    /// The MAVLink `MAV_PARAM_TYPE` name without its prefix: `"REAL32"` or `"INT32"`.
    pub const fn mavlink_type_name(self) -> &'static str {
        match self {
            ParamType::Float => "REAL32",
            ParamType::Int | ParamType::Bool | ParamType::Enum(_) => "INT32",
        }
    }

    /// True when only whole numbers are allowed.
    pub const fn is_integer(self) -> bool {
        !matches!(self, ParamType::Float)
    }

    /// The type's name in the docs and the JSON export: `float`, `int`, `bool` or `enum`.
    pub const fn name(self) -> &'static str {
        match self {
            ParamType::Float => "float",
            ParamType::Int => "int",
            ParamType::Bool => "bool",
            ParamType::Enum(_) => "enum",
        }
    }

    /// The labels of the values of a [`ParamType::Enum`] (`["off", "on"]` for a bool), else empty.
    pub const fn labels(self) -> &'static [&'static str] {
        match self {
            ParamType::Enum(labels) => labels,
            ParamType::Bool => &["off", "on"],
            ParamType::Float | ParamType::Int => &[],
        }
    }
}

labelled_enum! {
    /// The groups the table is organised in, in the order the docs list them.
    pub enum Group {
        /// `CTL_*`.
        Selection = "Controller selection", "Which implementation fills each slot of the flight graph (the integer is the index into the core's kind list).";
        /// `LOOP_*`.
        LoopRates = "Loop rates", "Rates of the scheduled loops (`StackConfig`).";
        /// `INDI_*`.
        Indi = "INDI inner loop", "Incremental nonlinear dynamic inversion of body rates and thrust (`IndiConfig`).";
        /// `PID_*`.
        Pid = "PID inner loop", "PID body-rate control (`PidGains`).";
        /// `GEO_*`.
        Geometric = "Geometric outer loop", "Geometric SE(3) tracking with flatness feed-forward (`GeometricGains`).";
        /// `MPC_*`.
        Mpc = "MPC outer loops", "The two model predictive outer loops, MPCTC (contour tracking) and the rigid-body NMPC (`MpcTuning`, `TrackingWeights`): cost weights and solver settings, applied to the flying MPC between solves. Both share these values; the NMPC's quadratic cost uses MPC_W_CONTOUR in every direction and ignores MPC_W_LAG. The stage cost is a sum of weighted squared errors against the reference (`docs/mpc.md`): what shapes the plan is each weight relative to the others.";
        /// `ALLOC_*`.
        Allocation = "Allocation", "Weighted least-squares rotor allocation (`WlsConfig`).";
        /// `EKF_*`.
        Eskf = "ESKF estimator", "Error-state Kalman filter: process noise, gates, sensor models, health (`EskfConfig`). The filter takes its configuration when it is built, so every one needs a reboot.";
        /// `FS_*`.
        Failsafe = "Failsafe", "What the vehicle does by itself when an input it flies on goes bad: the ground link, the position source, the estimator, the outer loop, the ESC telemetry, the battery, a flip or an impact (`FailsafeConfig`, docs/failsafes.md).";
        /// `GF_*`.
        Geofence = "Geofence", "A box in the local frame and a ceiling the vehicle must stay inside (`GeofenceBox`).";
        /// `LND_*`, `COM_*`.
        Supervisor = "Supervisor", "Landing detection and the automatic disarms (`SupervisorConfig`).";
        /// `MIS_*`.
        Mission = "Mission", "The takeoff, landing and transfer plans the supervisor flies (`SupervisorConfig`), and the limits an uploaded trajectory is checked against (`FeasibilityLimits`).";
        /// `BAT_*`.
        Battery = "Battery", "The pack the battery monitor measures: its capacity and cells, for the remaining charge in SYS_STATUS and BATTERY_STATUS.";
    }
}

/// Everything the table declares about one parameter except its default, which depends on the
/// vehicle ([`ParamTable::default_value`](crate::ParamTable::default_value)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamMeta {
    /// Which parameter.
    pub id: ParamId,
    /// The MAVLink `param_id`: upper case, at most [`NAME_MAX_BYTES`](crate::NAME_MAX_BYTES) bytes.
    pub name: &'static str,
    /// The value's type.
    pub ty: ParamType,
    /// Smallest allowed value, in [`ParamMeta::unit`].
    pub min: f32,
    /// Largest allowed value, in [`ParamMeta::unit`].
    pub max: f32,
    /// The unit (`"s"`, `"rad/s"`, …), empty for a dimensionless value.
    pub unit: &'static str,
    /// The group it is listed under.
    pub group: Group,
    /// The flight stack reads it only when it is built: a change takes effect at the next boot.
    pub reboot_required: bool,
    /// What it does, with the formula where there is one.
    pub description: &'static str,
}

impl ParamMeta {
    /// The metadata of every parameter, in index order.
    pub fn all() -> &'static [ParamMeta; table::COUNT] {
        &table::META
    }
}
