//! [`diff`]: the parameters whose value in a file differs from the vehicle's.

use super::ParamFile;
use super::value_text::value_to_string;
use crate::table::{COUNT, ParamId};
use std::fmt;

/// One parameter whose value in a file differs from the vehicle's. `Display`:
/// `INDI_RATE_K_X: 120.0 → 100.0` (vehicle → file), `… : not on the vehicle → 100.0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiffEntry {
    /// The parameter.
    pub id: ParamId,
    /// The value in the file (finite, in range: the file parsed).
    pub file_value: f32,
    /// The vehicle's value, or `None` when the vehicle did not report one.
    pub vehicle_value: Option<f32>,
}

impl fmt::Display for DiffEntry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: ", self.id.name())?;
        match self.vehicle_value {
            Some(v) => f.write_str(&value_to_string(self.id, v))?,
            None => f.write_str("not on the vehicle")?,
        }
        write!(f, " → {}", value_to_string(self.id, self.file_value))
    }
}

/// Every parameter of `file` whose value differs from `vehicle`'s, in table order.
///
/// Values compare exactly, as `f32`s (`0.0` equals `-0.0`; the table stores neither `-0.0` nor
/// NaN, and a NaN from `vehicle` differs from everything). A parameter `vehicle` has no value for
/// (`None`) differs; a parameter the file does not hold is left out.
pub fn diff(file: &ParamFile, vehicle: impl Fn(ParamId) -> Option<f32>) -> Vec<DiffEntry> {
    let mut in_file: [Option<f32>; COUNT] = [None; COUNT];
    for entry in file.entries() {
        in_file[entry.id.index()] = Some(entry.value);
    }
    ParamId::ALL
        .iter()
        .filter_map(|&id| {
            let file_value = in_file[id.index()]?;
            let vehicle_value = vehicle(id);
            (vehicle_value != Some(file_value)).then_some(DiffEntry { id, file_value, vehicle_value })
        })
        .collect()
}
