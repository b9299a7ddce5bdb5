//! Battery: a LiPo pack of `n` cells in series behind an internal resistance, drained by the rotors.
//!
//! The pack is an open-circuit voltage that depends on the state of charge `s ∈ [0, 1]`, in series
//! with the pack resistance `R = n·R_cell`. The rotors draw the shaft power
//! `P_shaft = Σ τ_i·ω_i` ([`Rotors::shaft_power_w`](crate::rotors::Rotors::shaft_power_w)); motors,
//! ESCs and wiring turn electrical into shaft power with efficiency `η`; the avionics draw a constant
//! current `I_av`. With `E = OCV(s) − R·I_av`, the terminal voltage `V` solves
//! `V = OCV(s) − R·(P_shaft/(η·V) + I_av)`, i.e.
//!
//! ```text
//! V² − E·V + R·P_el = 0,   P_el = P_shaft/η
//! V = (E + √(E² − 4·R·P_el)) / 2           (the high-voltage root)
//! I = P_el/V + I_av
//! ṡ = −I / C                               (C = capacity [A·s])
//! ```
//!
//! When `E² < 4·R·P_el` the pack cannot deliver the power asked for: it gives its most,
//! `E²/(4R)`, at `V = E/2`. The state of charge is not clamped below zero, but the open-circuit
//! voltage is: past empty it stays at the curve's 0 % value (a real pack collapses; the failsafe
//! must have acted long before).
//!
//! Each physics step integrates the current of the state at the start of the step (forward Euler;
//! at 1 kHz the error is far below a microampere-hour per step).
//!
//! The open-circuit curve is a typical LiPo cell's, piecewise linear over ten-percent steps
//! ([`LIPO_OCV_PER_CELL_V`]): 4.20 V full, 3.83 V at half charge, 3.30 V empty.

use core::fmt;

/// Open-circuit voltage of one LiPo cell at state of charge 0 %, 10 %, …, 100 % [V].
pub const LIPO_OCV_PER_CELL_V: [f64; 11] = [3.30, 3.60, 3.70, 3.75, 3.79, 3.83, 3.87, 3.92, 3.98, 4.06, 4.20];

/// The pack and what it powers.
///
/// The default is a 6S 1300 mAh pack (the reference vehicle's configuration is a 6S racer,
/// `batt_nominal_v: 23.0` in the reference `sakura_vicon.yaml`; 1300 mAh is a common 6S size for a
/// 0.6 kg five-inch quadrotor), 3 mΩ per cell (18 mΩ for the pack), motors and ESCs 75 % efficient, 0.5 A of avionics.
/// Hovering the reference vehicle draws 8.6 A (9 min to empty); full throttle on every rotor
/// draws 225 A from a full pack, rising to 350 A as the voltage falls, and empties it in 18 s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BatteryConfig {
    /// Cells in series, 1 to 14.
    pub cells: u8,
    /// Capacity [mAh], positive.
    pub capacity_mah: f64,
    /// Internal resistance of one cell [Ω], non-negative.
    pub cell_resistance_ohm: f64,
    /// State of charge at power-on, 0 to 1 (e.g. 0.25 to start a test at 25 %).
    pub initial_soc: f64,
    /// Shaft power over electrical power of the motors, ESCs and wiring, in (0, 1].
    pub efficiency: f64,
    /// Constant current of the avionics [A], non-negative.
    pub avionics_current_a: f64,
}

impl Default for BatteryConfig {
    fn default() -> Self {
        Self {
            cells: 6,
            capacity_mah: 1300.0,
            cell_resistance_ohm: 0.003,
            initial_soc: 1.0,
            efficiency: 0.75,
            avionics_current_a: 0.5,
        }
    }
}

/// A battery setting out of range: the field, its value and what is allowed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BatteryConfigError {
    /// Field name, e.g. `battery.capacity_mah`.
    pub field: &'static str,
    /// The value given.
    pub value: f64,
    /// What is allowed.
    pub allowed: &'static str,
}

impl fmt::Display for BatteryConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: {}", self.field, self.value, self.allowed)
    }
}

impl BatteryConfig {
    /// Checks every field (module docs give the ranges).
    pub fn validate(&self) -> Result<(), BatteryConfigError> {
        let err = |field, value, allowed| Err(BatteryConfigError { field, value, allowed });
        if !(1..=14).contains(&self.cells) {
            return err("battery.cells", f64::from(self.cells), "must be 1 to 14");
        }
        if !(self.capacity_mah.is_finite() && self.capacity_mah > 0.0) {
            return err("battery.capacity_mah", self.capacity_mah, "must be finite and positive");
        }
        if !(self.cell_resistance_ohm.is_finite() && (0.0..=1.0).contains(&self.cell_resistance_ohm)) {
            return err("battery.cell_resistance_ohm", self.cell_resistance_ohm, "must be 0 to 1 Ω");
        }
        if !(0.0..=1.0).contains(&self.initial_soc) {
            return err("battery.initial_soc", self.initial_soc, "must be 0 to 1");
        }
        if !(self.efficiency > 0.0 && self.efficiency <= 1.0) {
            return err("battery.efficiency", self.efficiency, "must be in (0, 1]");
        }
        if !(self.avionics_current_a.is_finite() && self.avionics_current_a >= 0.0) {
            return err("battery.avionics_current_a", self.avionics_current_a, "must be finite and ≥ 0");
        }
        Ok(())
    }

    /// Pack resistance `n·R_cell` [Ω].
    pub fn pack_resistance_ohm(&self) -> f64 {
        f64::from(self.cells) * self.cell_resistance_ohm
    }

    /// Open-circuit voltage of the pack at state of charge `soc` (clamped to [0, 1]) [V].
    pub fn open_circuit_v(&self, soc: f64) -> f64 {
        let x = soc.clamp(0.0, 1.0) * 10.0;
        let i = (x.floor() as usize).min(9);
        let (lo, hi) = (LIPO_OCV_PER_CELL_V[i], LIPO_OCV_PER_CELL_V[i + 1]);
        f64::from(self.cells) * (lo + (hi - lo) * (x - i as f64))
    }
}

/// The pack's electrical state now.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct BatteryState {
    /// Terminal voltage under the present load [V].
    pub voltage_v: f64,
    /// Current drawn [A].
    pub current_a: f64,
    /// Charge drawn since power-on [mAh].
    pub consumed_mah: f64,
    /// State of charge (may go below zero past empty).
    pub soc: f64,
}

/// The battery model (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Battery {
    config: BatteryConfig,
    state: BatteryState,
}

impl Battery {
    /// A pack at its initial state of charge, drawing only the avionics current.
    pub fn new(config: BatteryConfig) -> Self {
        let mut b = Self { config, state: BatteryState { soc: config.initial_soc, ..Default::default() } };
        b.load(0.0);
        b
    }

    /// Sets voltage and current for a shaft load of `shaft_power_w` (negative taken as zero).
    fn load(&mut self, shaft_power_w: f64) {
        let c = &self.config;
        let r = c.pack_resistance_ohm();
        let e = c.open_circuit_v(self.state.soc) - r * c.avionics_current_a;
        let p_el = shaft_power_w.max(0.0) / c.efficiency;
        let disc = e * e - 4.0 * r * p_el;
        let (v, i_motor_a) = if disc >= 0.0 {
            let v = 0.5 * (e + disc.sqrt());
            (v, if v > 0.0 { p_el / v } else { 0.0 })
        } else {
            // Only reachable with `r > 0`: with no resistance `disc = E² ≥ 0`.
            (0.5 * e, e / (2.0 * r))
        };
        self.state.voltage_v = v.max(0.0);
        self.state.current_a = i_motor_a.max(0.0) + c.avionics_current_a;
    }

    /// Draws the present current over `dt_s`, then takes the new load `shaft_power_w` [W].
    pub fn step(&mut self, shaft_power_w: f64, dt_s: f64) {
        let drawn_mah = self.state.current_a * dt_s / 3.6;
        self.state.consumed_mah += drawn_mah;
        self.state.soc = self.config.initial_soc - self.state.consumed_mah / self.config.capacity_mah;
        self.load(shaft_power_w);
    }

    /// The state now.
    pub fn state(&self) -> &BatteryState {
        &self.state
    }

    /// The configuration.
    pub fn config(&self) -> &BatteryConfig {
        &self.config
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_curve_runs_from_empty_to_full_and_is_monotonic() {
        let c = BatteryConfig::default();
        assert_relative_eq!(c.open_circuit_v(1.0), 6.0 * 4.20, epsilon = 1e-12);
        assert_relative_eq!(c.open_circuit_v(0.0), 6.0 * 3.30, epsilon = 1e-12);
        assert_relative_eq!(c.open_circuit_v(0.55), 6.0 * 3.85, epsilon = 1e-9);
        assert_relative_eq!(c.open_circuit_v(-0.2), c.open_circuit_v(0.0));
        let mut last = 0.0;
        for k in 0..=1000 {
            let v = c.open_circuit_v(k as f64 / 1000.0);
            assert!(v >= last, "OCV falls at soc {}", k as f64 / 1000.0);
            last = v;
        }
    }

    #[test]
    fn the_voltage_sags_by_the_current_times_the_resistance() {
        let c = BatteryConfig { initial_soc: 0.5, ..Default::default() };
        let mut b = Battery::new(c);
        let idle = *b.state();
        assert_relative_eq!(idle.current_a, 0.5, epsilon = 1e-12);
        b.step(300.0, 0.0);
        let s = *b.state();
        // V = OCV − I·R and V·(I − I_av) = P/η, whatever the root.
        let r = c.pack_resistance_ohm();
        assert_relative_eq!(s.voltage_v, c.open_circuit_v(0.5) - s.current_a * r, epsilon = 1e-9);
        assert_relative_eq!(s.voltage_v * (s.current_a - 0.5), 300.0 / 0.75, max_relative = 1e-9);
        assert!(s.voltage_v < idle.voltage_v - 0.3, "sag {} → {}", idle.voltage_v, s.voltage_v);
        // No resistance, no sag.
        let mut stiff = Battery::new(BatteryConfig { cell_resistance_ohm: 0.0, ..c });
        stiff.step(300.0, 0.0);
        assert_relative_eq!(stiff.state().voltage_v, c.open_circuit_v(0.5), epsilon = 1e-12);
    }

    #[test]
    fn an_impossible_load_gets_the_most_the_pack_gives() {
        let c = BatteryConfig { avionics_current_a: 0.0, ..Default::default() };
        let mut b = Battery::new(c);
        b.step(1e6, 0.0);
        let e = c.open_circuit_v(1.0);
        let r = c.pack_resistance_ohm();
        assert_relative_eq!(b.state().voltage_v, e / 2.0, epsilon = 1e-9);
        assert_relative_eq!(
            b.state().voltage_v * b.state().current_a,
            e * e / (4.0 * r),
            max_relative = 1e-9
        );
    }

    #[test]
    fn the_charge_drawn_is_the_current_integrated() {
        let mut b = Battery::new(BatteryConfig::default());
        let dt = 1e-3;
        let mut by_hand_mah = 0.0;
        for k in 0..60_000 {
            let p = 100.0 + 50.0 * (k as f64 * 1e-3).sin();
            by_hand_mah += b.state().current_a * dt * 1000.0 / 3600.0;
            b.step(p, dt);
        }
        assert_relative_eq!(b.state().consumed_mah, by_hand_mah, max_relative = 1e-9);
        assert_relative_eq!(b.state().soc, 1.0 - by_hand_mah / 1300.0, epsilon = 1e-12);
        // 60 s at roughly 6 A is roughly 100 mAh.
        assert!((60.0..160.0).contains(&by_hand_mah), "{by_hand_mah} mAh");
    }

    #[test]
    fn a_constant_current_load_empties_the_pack_in_capacity_over_current() {
        // With no resistance the terminal voltage is the OCV; a load of P = V·I held by adjusting P
        // each step draws exactly I. Empty after C/I hours.
        let c = BatteryConfig {
            cell_resistance_ohm: 0.0,
            avionics_current_a: 0.0,
            efficiency: 1.0,
            ..Default::default()
        };
        let mut b = Battery::new(c);
        let i_a = 26.0; // 20 C
        let dt = 1e-3;
        let mut t = 0.0;
        while b.state().soc > 0.0 {
            let p = i_a * c.open_circuit_v(b.state().soc);
            b.step(p, dt);
            t += dt;
            assert!(t < 1000.0, "never empties");
        }
        let expected_s = 1.3 / i_a * 3600.0;
        assert!((t - expected_s).abs() < 0.01, "empty after {t} s, expected {expected_s} s");
    }

    #[test]
    fn bad_settings_name_their_field() {
        let bad = |c: BatteryConfig| c.validate().unwrap_err().to_string();
        let d = BatteryConfig::default();
        assert!(bad(BatteryConfig { cells: 0, ..d }).contains("battery.cells = 0"));
        assert!(bad(BatteryConfig { capacity_mah: -1.0, ..d }).contains("battery.capacity_mah = -1"));
        assert!(bad(BatteryConfig { initial_soc: 1.5, ..d }).contains("0 to 1"));
        assert!(bad(BatteryConfig { efficiency: 0.0, ..d }).contains("(0, 1]"));
        assert!(d.validate().is_ok());
    }
}
