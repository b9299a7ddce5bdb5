//! The failsafe conditions, checked once per outer step.
//!
//! Each condition is latched: it raises its event once, when it first holds, and is cleared when
//! it no longer does (or the vehicle disarms), so a condition that comes back raises a new event.
//! Conditions that need a source to have been seen first (the ground station, the ESC telemetry)
//! stay quiet until it has.

use super::{FailsafeAction, FailsafeConfig, FailsafeEvent, FailsafeKind};
use crate::time::TimeUs;

/// The battery as the failsafe sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BatteryLevel {
    /// Loaded voltage per cell [V].
    pub cell_voltage_v: f32,
    /// Remaining charge, a fraction of the capacity (`None` when unknown).
    pub remaining_fraction: Option<f32>,
}

/// What the monitor looks at in one step. Ages are `None` when the source was never seen.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Observations {
    /// The controllers fly a plan (not disarmed, not idle on the ground).
    pub flying: bool,
    /// Time since the ground station's last heartbeat [s].
    pub gcs_silence_s: Option<f32>,
    /// Age of the last fused position fix [s].
    pub position_fix_age_s: Option<f32>,
    /// The estimate's position σ [m].
    pub position_std_m: f32,
    /// How long every position fix has been refused by the gate [s] (0 when the last was fused).
    pub fixes_refused_s: f32,
    /// Failed outer steps in a row.
    pub outer_faults_in_row: u32,
    /// Estimated position, world ENU [m].
    pub position_m: [f32; 3],
    /// Age of the last rotor-speed feedback [s].
    pub esc_silence_s: Option<f32>,
    /// The battery, once a reading arrived.
    pub battery: Option<BatteryLevel>,
    /// Angle between the estimated body z axis and the thrust direction the reference asks for
    /// (world up when it asks for none) [rad]: a trajectory may loop, a flipped vehicle does
    /// not follow it.
    pub thrust_axis_error_rad: f32,
    /// Magnitude of the measured specific force [m/s²].
    pub specific_force_mps2: f32,
    /// Estimated speed [m/s].
    pub speed_mps: f32,
    /// How long the IMU has repeated the same sample [s].
    pub imu_repeated_s: f32,
}

/// The latched conditions and the timers of the ones that must last (module docs).
#[derive(Clone, Copy, Debug, Default)]
pub struct FailsafeMonitor {
    active: u16,
    raised: u16,
    tilted_since: Option<TimeUs>,
    battery_low_since: Option<TimeUs>,
}

impl FailsafeMonitor {
    /// The set of conditions that hold, as [`FailsafeKind::bit`]s.
    pub fn active(&self) -> u16 {
        self.active
    }

    /// True while `kind` holds.
    pub fn is_active(&self, kind: FailsafeKind) -> bool {
        self.active & kind.bit() != 0
    }

    /// Forgets which conditions raised their event (on disarm): the next flight raises them anew.
    pub fn rearm(&mut self) {
        self.raised = 0;
    }

    /// Checks every condition at `now`; calls `raise` for each that starts to hold, in
    /// [`FailsafeKind::ALL`] order. Nothing is raised while the vehicle is not flying, but
    /// conditions still latch and clear, so [`FailsafeMonitor::active`] serves the pre-arm checks.
    pub fn observe(
        &mut self,
        now: TimeUs,
        o: &Observations,
        c: &FailsafeConfig,
        raise: &mut dyn FnMut(FailsafeEvent),
    ) {
        let past = |age: Option<f32>, limit: f32| age.filter(|a| *a > limit);
        let lasting = |since: &mut Option<TimeUs>, holds: bool, need_s: f32| {
            if !holds {
                *since = None;
                return false;
            }
            now.secs_since(*since.get_or_insert(now)) >= need_s
        };
        let tilted = o.thrust_axis_error_rad > c.flip_tilt_rad;
        let flipped = lasting(&mut self.tilted_since, o.flying && tilted, c.flip_time_s);
        let battery_value = o.battery.map_or(f32::INFINITY, |b| b.cell_voltage_v);
        let battery_low = o.battery.is_some_and(|b| {
            (c.battery_low_cell_v > 0.0 && b.cell_voltage_v < c.battery_low_cell_v)
                || b.remaining_fraction
                    .is_some_and(|r| c.battery_low_fraction > 0.0 && r < c.battery_low_fraction)
        });
        let battery_low = lasting(&mut self.battery_low_since, battery_low, c.battery_low_time_s);

        let fence = c.fence.excess_m(o.position_m);
        let checks: [(FailsafeKind, Option<f32>, FailsafeAction); 11] = [
            (FailsafeKind::LinkLost, past(o.gcs_silence_s, c.link_timeout_s), c.link_action),
            (
                FailsafeKind::PositionLost,
                past(o.position_fix_age_s, c.position_timeout_s),
                FailsafeAction::Land,
            ),
            (
                FailsafeKind::EstimatorDiverged,
                (o.position_std_m > c.diverged_std_m).then_some(o.position_std_m),
                FailsafeAction::Descend,
            ),
            (
                FailsafeKind::FixesRefused,
                (o.fixes_refused_s > c.reject_timeout_s).then_some(o.fixes_refused_s),
                FailsafeAction::Land,
            ),
            (
                FailsafeKind::OuterFailed,
                (c.outer_fault_limit > 0 && o.outer_faults_in_row >= c.outer_fault_limit)
                    .then_some(o.outer_faults_in_row as f32),
                FailsafeAction::Land,
            ),
            (
                FailsafeKind::Geofence,
                (c.fence.action != FailsafeAction::None && fence > 0.0).then_some(fence),
                c.fence.action,
            ),
            (FailsafeKind::EscFeedbackLost, past(o.esc_silence_s, c.esc_timeout_s), FailsafeAction::Land),
            (FailsafeKind::BatteryLow, battery_low.then_some(battery_value), FailsafeAction::Land),
            (
                FailsafeKind::ImuStuck,
                (o.imu_repeated_s > c.imu_stuck_s).then_some(o.imu_repeated_s),
                FailsafeAction::Disarm,
            ),
            (
                FailsafeKind::Flip,
                flipped.then_some(o.thrust_axis_error_rad.to_degrees()),
                FailsafeAction::Disarm,
            ),
            (
                FailsafeKind::Crash,
                (o.flying
                    && o.specific_force_mps2 > c.crash_accel_mps2
                    && o.speed_mps > c.crash_min_speed_mps)
                    .then_some(o.specific_force_mps2),
                FailsafeAction::Disarm,
            ),
        ];
        for (kind, value, action) in checks {
            let Some(value) = value else {
                self.active &= !kind.bit();
                self.raised &= !kind.bit();
                continue;
            };
            self.active |= kind.bit();
            // On the ground a condition is a pre-arm refusal, not an event: it raises one if it
            // still holds once the vehicle flies.
            if o.flying && self.raised & kind.bit() == 0 {
                self.raised |= kind.bit();
                raise(FailsafeEvent { time: now, kind, action, value });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::vec::Vec;

    fn flying() -> Observations {
        Observations { flying: true, position_fix_age_s: Some(0.0), ..Observations::default() }
    }

    /// Runs `steps` (time [s], observations) and returns what was raised.
    fn run(m: &mut FailsafeMonitor, c: &FailsafeConfig, steps: &[(f64, Observations)]) -> Vec<FailsafeEvent> {
        let mut got = Vec::new();
        for (t, o) in steps {
            m.observe(TimeUs::from_secs_f64(*t), o, c, &mut |e| got.push(e));
        }
        got
    }

    #[test]
    fn a_lost_link_raises_once_and_again_after_it_came_back() {
        let c = FailsafeConfig::default();
        let mut m = FailsafeMonitor::default();
        let silent = |s: Option<f32>| Observations { gcs_silence_s: s, ..flying() };
        let got = run(
            &mut m,
            &c,
            &[
                (0.0, silent(None)),
                (1.0, silent(Some(4.9))),
                (2.0, silent(Some(5.1))),
                (3.0, silent(Some(6.1))),
            ],
        );
        assert_eq!(got.len(), 1, "{got:?}");
        assert_eq!(
            (got[0].kind, got[0].action, got[0].time),
            (FailsafeKind::LinkLost, FailsafeAction::Land, TimeUs(2_000_000))
        );
        assert!(m.is_active(FailsafeKind::LinkLost));
        let got = run(&mut m, &c, &[(4.0, silent(Some(0.1))), (5.0, silent(Some(5.5)))]);
        assert!(!got.is_empty() && got[0].kind == FailsafeKind::LinkLost, "{got:?}");
    }

    #[test]
    fn on_the_ground_conditions_latch_without_events_and_raise_once_flying() {
        let c = FailsafeConfig::default();
        let mut m = FailsafeMonitor::default();
        let stale = Observations { flying: false, position_fix_age_s: Some(3.0), ..Observations::default() };
        assert!(run(&mut m, &c, &[(0.0, stale)]).is_empty());
        assert!(m.is_active(FailsafeKind::PositionLost));
        let got = run(&mut m, &c, &[(0.1, Observations { flying: true, ..stale })]);
        assert_eq!(got.iter().map(|e| e.kind).collect::<Vec<_>>(), [FailsafeKind::PositionLost]);
    }

    #[test]
    fn a_battery_sag_must_last_before_it_counts() {
        let c = FailsafeConfig::default();
        let mut m = FailsafeMonitor::default();
        let at = |v: f32| Observations {
            battery: Some(BatteryLevel { cell_voltage_v: v, remaining_fraction: Some(0.6) }),
            ..flying()
        };
        // A 1.5 s sag under a burst of thrust, then recovered, then low for good.
        let got = run(
            &mut m,
            &c,
            &[(0.0, at(3.3)), (1.5, at(3.3)), (1.6, at(3.8)), (2.0, at(3.3)), (3.9, at(3.3))],
        );
        assert!(got.is_empty(), "{got:?}");
        let got = run(&mut m, &c, &[(4.1, at(3.3))]);
        assert_eq!(got.len(), 1);
        assert_eq!((got[0].kind, got[0].action), (FailsafeKind::BatteryLow, FailsafeAction::Land));
        assert!((got[0].value - 3.3).abs() < 1e-6);
        // Low charge counts too, at a healthy voltage.
        let mut m = FailsafeMonitor::default();
        let low = Observations {
            battery: Some(BatteryLevel { cell_voltage_v: 3.8, remaining_fraction: Some(0.1) }),
            ..flying()
        };
        assert_eq!(run(&mut m, &c, &[(0.0, low), (2.5, low)]).len(), 1);
    }

    #[test]
    fn a_lasting_thrust_axis_error_is_a_flip_and_a_fast_impact_a_crash() {
        let c = FailsafeConfig::default();
        let tilted = Observations { thrust_axis_error_rad: 100f32.to_radians(), ..flying() };
        let mut m = FailsafeMonitor::default();
        let brief = Observations { thrust_axis_error_rad: 0.2, ..tilted };
        assert!(
            run(&mut m, &c, &[(0.0, tilted), (0.2, tilted), (0.25, brief)]).is_empty(),
            "0.25 s is not a flip"
        );
        let got = run(&mut m, &c, &[(1.0, tilted), (1.2, tilted), (1.31, tilted)]);
        assert_eq!(got.len(), 1);
        assert_eq!(
            (got[0].kind, got[0].action, got[0].time),
            (FailsafeKind::Flip, FailsafeAction::Disarm, TimeUs(1_310_000))
        );
        let mut m = FailsafeMonitor::default();
        let touchdown = Observations { specific_force_mps2: 200.0, speed_mps: 0.5, ..flying() };
        assert!(run(&mut m, &c, &[(0.0, touchdown)]).is_empty(), "a landing's contact is not a crash");
        let hit = Observations { speed_mps: 4.0, ..touchdown };
        assert_eq!(run(&mut m, &c, &[(0.1, hit)])[0].kind, FailsafeKind::Crash);
    }

    #[test]
    fn divergence_lands_on_the_estimate_or_descends_without_it() {
        let c = FailsafeConfig::default();
        let mut m = FailsafeMonitor::default();
        let refused = Observations { fixes_refused_s: 1.5, position_std_m: 0.3, ..flying() };
        let got = run(&mut m, &c, &[(0.0, refused)]);
        assert_eq!((got[0].kind, got[0].action), (FailsafeKind::FixesRefused, FailsafeAction::Land));
        assert_eq!(std::format!("{}", got[0]), "failsafe: every position fix refused for 1.5 s: landing");
        let mut m = FailsafeMonitor::default();
        let lost = Observations { position_std_m: 2.5, ..flying() };
        let got = run(&mut m, &c, &[(0.0, lost)]);
        assert_eq!((got[0].kind, got[0].action), (FailsafeKind::EstimatorDiverged, FailsafeAction::Descend));
    }

    #[test]
    fn the_fence_measures_the_breach_and_can_be_turned_off() {
        let mut c = FailsafeConfig::default();
        c.fence.east_m = (-10.0, 10.0);
        c.fence.ceiling_m = 5.0;
        assert_eq!(c.fence.excess_m([0.0, 0.0, 0.0]), 0.0);
        assert_eq!(c.fence.excess_m([0.0, 0.0, -3.0]), 0.0, "below the floor is not a breach");
        assert!((c.fence.excess_m([12.5, 0.0, 6.0]) - 2.5).abs() < 1e-6);
        assert_eq!(c.fence.excess_m([f32::NAN, 0.0, 0.0]), f32::INFINITY);
        let mut m = FailsafeMonitor::default();
        let out = Observations { position_m: [11.0, 0.0, 1.0], ..flying() };
        let got = run(&mut m, &c, &[(0.0, out)]);
        assert_eq!((got[0].kind, got[0].action), (FailsafeKind::Geofence, FailsafeAction::Land));
        c.fence.action = FailsafeAction::None;
        let mut m = FailsafeMonitor::default();
        assert!(run(&mut m, &c, &[(0.0, out)]).is_empty());
    }

    #[test]
    fn sources_never_seen_raise_nothing() {
        let c = FailsafeConfig::default();
        let mut m = FailsafeMonitor::default();
        let o = Observations { flying: true, position_fix_age_s: Some(0.0), ..Observations::default() };
        assert!(run(&mut m, &c, &[(0.0, o), (100.0, o)]).is_empty());
        assert_eq!(m.active(), 0);
    }
}
