//! [`ParamSnapshot`]: the values and the version at one instant, taken by the control loop once per
//! tick.
//!
//! A snapshot is a plain `Copy` value (`COUNT` floats and a `u32`), so a tick that takes one sees a
//! consistent table however the table changes meanwhile; whoever shares the
//! [`ParamTable`](crate::ParamTable) between the link task and the control loop takes the snapshot inside the
//! same critical section as the sets. A loop that caches configurations built from a snapshot
//! rebuilds them when [`ParamSnapshot::version`] differs from the one it built them from.
//!
//! The typed getters that build the core's configurations are in `config_builders.rs`.

use crate::table::{COUNT, ParamId};

/// Every value and the table version they belong to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamSnapshot {
    values: [f32; COUNT],
    version: u32,
}

impl ParamSnapshot {
    /// A snapshot of `values` at `version` (the table makes these; the values are valid).
    pub(crate) fn from_values(values: [f32; COUNT], version: u32) -> Self {
        Self { values, version }
    }

    /// The table's version when the snapshot was taken: it increments on every accepted change.
    pub fn version(&self) -> u32 {
        self.version
    }

    /// The value of `id`, in its unit.
    pub fn get(&self, id: ParamId) -> f32 {
        self.values[id.index()]
    }

    /// The value of an integer, bool or enum parameter as an integer (exact: such values are whole
    /// numbers within ±2²⁴). For a float parameter this truncates toward zero.
    pub fn get_i32(&self, id: ParamId) -> i32 {
        self.get(id) as i32
    }

    /// The value of a bool parameter (any non-zero value is `true`).
    pub fn get_bool(&self, id: ParamId) -> bool {
        self.get(id) != 0.0
    }

    /// Every value, indexed by [`ParamId::index`].
    pub fn values(&self) -> &[f32; COUNT] {
        &self.values
    }
}
