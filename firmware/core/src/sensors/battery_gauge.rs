//! The battery's remaining charge, estimated onboard from the battery monitor's latest sample.
//!
//! Two estimates, and the smaller one is reported (the pessimistic one, so a pack that was not full
//! at power-on is not taken for full):
//!
//! ```text
//! r_count   = 1 − consumed / capacity                   (coulomb counting since power-on)
//! r_voltage = OCV⁻¹(V / cells)                          (a typical LiPo cell's curve)
//! remaining = clamp(min(r_count, r_voltage), 0, 1)
//! ```
//!
//! The voltage estimate reads the loaded voltage, so it is low by the sag `I·R` (a few percent in
//! hover); it is what catches a pack that started part-empty. A sample older than
//! [`BATTERY_STALE_US`] counts as no battery at all.

use crate::time::TimeUs;
use crate::types::BatterySample;

/// A battery sample older than this is not reported [µs].
pub const BATTERY_STALE_US: u64 = 1_000_000;

/// The pack the gauge estimates for (`BAT_CAPACITY_MAH`, `BAT_CELLS`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BatteryPack {
    /// Capacity [mAh].
    pub capacity_mah: f32,
    /// Cells in series.
    pub cells: f32,
}

impl Default for BatteryPack {
    /// The reference vehicle's 6S 1300 mAh pack.
    fn default() -> Self {
        Self { capacity_mah: 1300.0, cells: 6.0 }
    }
}

/// Open-circuit voltage of a LiPo cell at 0 %, 10 %, …, 100 % charge [V].
const CELL_OCV_V: [f32; 11] = [3.30, 3.60, 3.70, 3.75, 3.79, 3.83, 3.87, 3.92, 3.98, 4.06, 4.20];

/// The charge fraction whose open-circuit voltage is `cell_v` (piecewise linear, clamped to [0, 1]).
pub fn charge_from_cell_voltage(cell_v: f32) -> f32 {
    if !cell_v.is_finite() || cell_v <= CELL_OCV_V[0] {
        return 0.0;
    }
    for (k, pair) in CELL_OCV_V.windows(2).enumerate() {
        let (lo, hi) = (pair[0], pair[1]);
        if cell_v <= hi {
            return (k as f32 + (cell_v - lo) / (hi - lo)) / 10.0;
        }
    }
    1.0
}

/// The latest sample, unless it is stale at `now`.
pub fn fresh(sample: Option<&BatterySample>, now: TimeUs) -> Option<&BatterySample> {
    sample.filter(|s| now.0.saturating_sub(s.time.0) <= BATTERY_STALE_US)
}

/// Remaining charge fraction, 0 to 1 (module docs), of `pack`.
pub fn remaining(sample: &BatterySample, pack: &BatteryPack) -> f32 {
    let by_count = 1.0 - sample.consumed_mah / pack.capacity_mah.max(1.0);
    let by_voltage = charge_from_cell_voltage(sample.voltage_v / pack.cells.max(1.0));
    let r = by_count.min(by_voltage);
    if r.is_finite() { r.clamp(0.0, 1.0) } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(voltage_v: f32, consumed_mah: f32) -> BatterySample {
        BatterySample { time: TimeUs(0), voltage_v, current_a: 1.0, consumed_mah }
    }

    #[test]
    fn the_curve_inverts_at_its_points_and_clamps() {
        assert_eq!(charge_from_cell_voltage(4.2), 1.0);
        assert_eq!(charge_from_cell_voltage(4.5), 1.0);
        assert_eq!(charge_from_cell_voltage(3.0), 0.0);
        assert_eq!(charge_from_cell_voltage(f32::NAN), 0.0);
        assert!((charge_from_cell_voltage(3.83) - 0.5).abs() < 1e-5);
        assert!((charge_from_cell_voltage(3.85) - 0.55).abs() < 1e-5);
    }

    #[test]
    fn the_smaller_estimate_wins() {
        // Full pack, 650 of 1300 mAh drawn: the count says 50 %.
        assert!(
            (remaining(&sample(6.0 * 4.2, 650.0), &BatteryPack { capacity_mah: 1300.0, cells: 6.0 }) - 0.5)
                .abs()
                < 1e-5
        );
        // A pack at 25 % at power-on: nothing counted yet, the voltage says 25 %.
        assert!(
            (remaining(&sample(6.0 * 3.725, 0.0), &BatteryPack { capacity_mah: 1300.0, cells: 6.0 }) - 0.25)
                .abs()
                < 1e-3
        );
        assert_eq!(remaining(&sample(20.0, 2000.0), &BatteryPack { capacity_mah: 1300.0, cells: 6.0 }), 0.0);
    }

    #[test]
    fn a_stale_sample_is_no_sample() {
        let s = sample(24.0, 0.0);
        assert!(fresh(Some(&s), TimeUs(BATTERY_STALE_US)).is_some());
        assert!(fresh(Some(&s), TimeUs(BATTERY_STALE_US + 1)).is_none());
    }
}
