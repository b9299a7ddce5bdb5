//! Battery monitor: the pack's terminal voltage and current as the flight controller's power module
//! measures them, and the charge it has counted (its current integrated since power-on).
//!
//! ```text
//! V̂ = V,   Î = I,   ĉ = ∫ I dt          (an ideal monitor: no noise, no offset)
//! ```
//!
//! The values are the [`Battery`](crate::battery::Battery) model's at the sample instant
//! ([`Truth::battery`]); a bias or a dropout comes from fault injection ([`crate::faults`]).

use super::channel::SensorModel;
use super::timing::SensorTiming;
use crate::truth::Truth;
use cyb_core::types::BatterySample;

/// Battery-monitor settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BatteryMonitorConfig {
    /// Rate and latency (default 50 Hz, no latency).
    pub timing: SensorTiming,
}

impl Default for BatteryMonitorConfig {
    fn default() -> Self {
        Self { timing: SensorTiming::new(50.0, 0.0) }
    }
}

/// The monitor model.
#[derive(Clone, Copy, Debug, Default)]
pub struct BatteryMonitor;

impl SensorModel for BatteryMonitor {
    type Sample = BatterySample;

    fn measure(&mut self, truth: &Truth) -> BatterySample {
        let b = &truth.battery;
        BatterySample {
            time: truth.time,
            voltage_v: b.voltage_v as f32,
            current_a: b.current_a as f32,
            consumed_mah: b.consumed_mah as f32,
        }
    }
}
