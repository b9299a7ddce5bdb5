//! The flight stack's side of the failsafes: what it observes for the
//! [`FailsafeMonitor`](crate::supervisor::failsafe::FailsafeMonitor), how it carries out each
//! action, the descent on attitude alone, and which user commands a failsafe in progress refuses.
//!
//! A user command milder than the failsafe action in progress (takeoff and start are milder than
//! hold, hold than land, land than the descent) is refused while any failsafe condition still
//! holds; once every condition has cleared (the ground station is back, say), the user takes over
//! and the next condition acts again. Kill and disarm are never refused.

use super::{ActivePlan, FlightStack};
use crate::frames::Vec3;
use crate::graph::Trajectory;
use crate::scheduler::attitude_only::level_descent;
use crate::sensors::battery_gauge;
use crate::supervisor::failsafe::{BatteryLevel, Observations};
use crate::supervisor::{CommandRefusal, FailsafeAction, FailsafeEvent, FailsafeKind, FlightMode};
use crate::time::TimeUs;
use crate::trajectory::PiecewisePolynomial;
use crate::types::{RotorCommands, VehicleState};
use crate::variants::{InnerKind, OuterKind};

/// Smallest reference thrust acceleration whose direction the flip check trusts [m/s²].
const MIN_THRUST_ACCEL_MPS2: f32 = 3.0;
/// How long the descent on attitude alone runs before it looks for the touchdown [s].
const DESCENT_SETTLE_S: f32 = 1.5;
/// Vertical speed under which the descent counts as stopped [m/s].
const DESCENT_STOPPED_MPS: f32 = 0.2;
/// How long the descent must have stopped to count as touched down [s].
const DESCENT_TOUCHDOWN_S: f32 = 1.0;
/// Step between the samples of a trajectory checked against the fence [s] (longer for a
/// trajectory of more than [`FENCE_CHECK_SAMPLES`] steps).
const FENCE_CHECK_STEP_S: f32 = 0.05;
/// Most samples of one fence check.
const FENCE_CHECK_SAMPLES: u32 = 4000;

impl FlightStack {
    /// A heartbeat from a ground station (the link failsafe watches for their silence).
    pub fn on_gcs_heartbeat(&mut self, now: TimeUs) {
        self.failsafe.last_gcs = Some(now);
    }

    /// The failsafe events of this flight (since arming), oldest first, the first
    /// [`FAILSAFE_HISTORY`](super::FAILSAFE_HISTORY) of them.
    pub fn failsafe_history(&self) -> impl Iterator<Item = &FailsafeEvent> {
        self.failsafe.history.iter().flatten()
    }

    /// The oldest failsafe event not yet taken (for the endpoint's STATUSTEXT).
    pub fn take_failsafe_event(&mut self) -> Option<FailsafeEvent> {
        self.failsafe.events.pop()
    }

    /// The most severe failsafe action taken since arming.
    pub fn failsafe_action(&self) -> FailsafeAction {
        self.failsafe.action
    }

    /// True while the vehicle descends on attitude alone.
    pub fn descending_blind(&self) -> bool {
        self.failsafe.descent.is_some()
    }

    /// Records whether a position fix was refused by the gate (the divergence check's timer).
    pub(super) fn note_fix_outcome(&mut self, fix_time: TimeUs, refused: bool) {
        if refused {
            self.failsafe.refusing_since.get_or_insert(fix_time);
        } else {
            self.failsafe.refusing_since = None;
        }
    }

    fn observations(&self, now: TimeUs, state: &VehicleState) -> Observations {
        let mode = self.supervisor.mode();
        let position = self.estimator.as_dyn().position_health();
        let battery = self.battery_level(now);
        Observations {
            flying: mode.is_flying(),
            gcs_silence_s: self.failsafe.last_gcs.map(|t| now.secs_since(t)),
            position_fix_age_s: position.fix_age_s,
            position_std_m: position.std_m,
            fixes_refused_s: self.failsafe.refusing_since.map_or(0.0, |t| now.secs_since(t)),
            outer_faults_in_row: self.failsafe.outer_faults_in_row,
            position_m: [state.position_m.x(), state.position_m.y(), state.position_m.z()],
            esc_silence_s: self.rotor_feedback.map(|f| now.secs_since(f.time)),
            battery,
            thrust_axis_error_rad: self.thrust_axis_error_rad(state),
            specific_force_mps2: self.imu.accel_mps2.norm(),
            speed_mps: state.velocity_mps.norm(),
            imu_repeated_s: self.failsafe.imu_repeating_since.map_or(0.0, |t| self.imu.time.secs_since(t)),
        }
    }

    /// The angle between the body z axis and the thrust direction the reference asks for,
    /// `(a_ref + g e_z) / |a_ref + g e_z|`; world up while not flying a plan, during the descent on
    /// attitude alone, and when the reference asks for less than [`MIN_THRUST_ACCEL_MPS2`]
    /// (its direction is then meaningless) [rad].
    fn thrust_axis_error_rad(&self, state: &VehicleState) -> f32 {
        let up = Vec3::new(0.0, 0.0, 1.0);
        let a = self.reference.flat.acceleration_mps2 + up * crate::vehicle::GRAVITY_MPS2;
        let planned = self.active != ActivePlan::None && self.failsafe.descent.is_none();
        let wanted = if planned && a.is_finite() && a.norm() > MIN_THRUST_ACCEL_MPS2 {
            a * (1.0 / a.norm())
        } else {
            up
        };
        let cos = state.attitude.thrust_axis_world().dot(&wanted);
        libm::acosf(if cos.is_finite() { cos.clamp(-1.0, 1.0) } else { -1.0 })
    }

    /// The battery as the failsafe sees it: none until a reading arrives, and none once the
    /// latest is stale (a silent monitor is not a low battery).
    fn battery_level(&self, now: TimeUs) -> Option<BatteryLevel> {
        let pack = &self.config.battery;
        let b = battery_gauge::fresh(self.battery.as_ref(), now)?;
        Some(BatteryLevel {
            cell_voltage_v: b.voltage_v / pack.cells.max(1.0),
            remaining_fraction: Some(battery_gauge::remaining(b, pack)),
        })
    }

    /// Checks the failsafe conditions at `now` and carries out what they raise.
    pub(super) fn observe_failsafes(&mut self, now: TimeUs, state: &VehicleState) {
        let o = self.observations(now, state);
        // Each kind raises at most one event per step.
        let mut raised = [None; FailsafeKind::ALL.len()];
        let mut n = 0;
        let config = self.config.failsafe;
        self.failsafe.monitor.observe(now, &o, &config, &mut |e| {
            if let Some(slot) = raised.get_mut(n) {
                *slot = Some(e);
                n += 1;
            }
        });
        for e in raised.into_iter().flatten() {
            self.carry_out(now, e);
        }
    }

    /// Carries out the action of `e`, unless a more severe one is in progress, and queues `e` with
    /// the action taken.
    fn carry_out(&mut self, now: TimeUs, mut e: FailsafeEvent) {
        match e.kind {
            FailsafeKind::OuterFailed if self.outer.kind() != OuterKind::Geometric => {
                let _ = self.select(OuterKind::Geometric, self.inner.kind());
            }
            FailsafeKind::EscFeedbackLost if self.inner.kind() == InnerKind::Indi => {
                let _ = self.select(self.outer.kind(), InnerKind::Pid);
            }
            _ => {}
        }
        if e.action <= self.failsafe.action {
            // Reported with what the vehicle keeps doing.
            e.action = e.action.max(self.failsafe.action);
            self.failsafe.record(e);
            return;
        }
        let done = match e.action {
            FailsafeAction::None => Ok(()),
            // Holding is for a vehicle on its way somewhere; one already landing keeps landing.
            FailsafeAction::Hold => match self.supervisor.mode() {
                FlightMode::Takeoff | FlightMode::Trajectory => self.hold(now),
                _ => Ok(()),
            },
            FailsafeAction::Land => self.land(now),
            FailsafeAction::Descend => {
                self.begin_descent(now);
                Ok(())
            }
            FailsafeAction::Disarm => {
                self.kill(now);
                Ok(())
            }
        };
        // A landing that cannot be planned (no usable reference) descends on attitude instead.
        if done.is_err() && e.action >= FailsafeAction::Hold {
            self.begin_descent(now);
            e.action = FailsafeAction::Descend;
        }
        self.failsafe.action = e.action;
        self.failsafe.record(e);
    }

    /// Refuses a user command of severity `level` while a more severe failsafe action is in
    /// progress and a condition still holds; otherwise the user takes over (module docs).
    pub(super) fn take_over(&mut self, level: FailsafeAction) -> Result<(), CommandRefusal> {
        if level >= self.failsafe.action {
            return Ok(());
        }
        if let Some(kind) = FailsafeKind::ALL.into_iter().find(|k| self.failsafe.monitor.is_active(*k)) {
            return Err(CommandRefusal::Failsafe { kind, action: self.failsafe.action });
        }
        self.failsafe.action = level;
        self.failsafe.descent = None;
        Ok(())
    }

    fn begin_descent(&mut self, now: TimeUs) {
        if self.failsafe.descent.is_none() {
            self.failsafe.descent = Some((now, None));
        }
        self.active = ActivePlan::None;
        self.drop_pending();
        self.supervisor.enter(FlightMode::Land, now);
    }

    /// One outer step of the descent on attitude alone; disarms once it has touched down.
    /// Returns `false` when no descent is in progress.
    pub(super) fn run_descent(&mut self, now: TimeUs, state: &VehicleState) -> bool {
        let Some((since, stopped)) = self.failsafe.descent else {
            return false;
        };
        let speed = self.config.failsafe.descent_speed_mps;
        self.thrust_rates = level_descent(&self.vehicle, state, speed, now);
        let settled = now.secs_since(since) >= DESCENT_SETTLE_S;
        let still = state.velocity_mps.z().abs() < DESCENT_STOPPED_MPS;
        let stopped = if settled && still { Some(stopped.unwrap_or(now)) } else { None };
        self.failsafe.descent = Some((since, stopped));
        if stopped.is_some_and(|t| now.secs_since(t) >= DESCENT_TOUCHDOWN_S) {
            self.kill(now);
            self.commands = RotorCommands::disarmed(now);
        }
        true
    }
}

/// True when `trajectory` leaves the fence of `config` anywhere (sampled every
/// [`FENCE_CHECK_STEP_S`] and at its end). A fence whose action is none never refuses.
pub(super) fn leaves_fence(
    trajectory: &PiecewisePolynomial,
    config: &crate::supervisor::FailsafeConfig,
) -> bool {
    if config.fence.action == FailsafeAction::None {
        return false;
    }
    let duration = trajectory.duration_s();
    let step = FENCE_CHECK_STEP_S.max(duration / FENCE_CHECK_SAMPLES as f32);
    let steps = ((duration / step) as u32).min(FENCE_CHECK_SAMPLES) + 1;
    (0..=steps).any(|k| {
        let p = trajectory.evaluate((k as f32 * step).min(duration)).position_m;
        config.fence.excess_m([p.x(), p.y(), p.z()]) > 0.0
    })
}

impl super::FailsafeState {
    /// Queues `e` for the endpoint and keeps it in the flight's history.
    fn record(&mut self, e: FailsafeEvent) {
        self.events.push(e);
        if let Some(slot) = self.history.iter_mut().find(|s| s.is_none()) {
            *slot = Some(e);
        }
    }

    /// Records the outcome of one outer step (the outer-failure check's count).
    pub(super) fn note_outer_step(&mut self, failed: bool) {
        self.outer_faults_in_row = if failed { self.outer_faults_in_row.saturating_add(1) } else { 0 };
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Selection, StackConfig};
    use super::*;
    use crate::frames::Attitude;
    use crate::supervisor::ArmRefusal;
    use crate::types::ImuSample;
    use crate::variants::EstimatorKind;
    use crate::vehicle::VehicleParams;

    fn stack(config: StackConfig) -> FlightStack {
        let sel =
            Selection { outer: OuterKind::Geometric, inner: InnerKind::Pid, estimator: EstimatorKind::Truth };
        FlightStack::new(VehicleParams::reference(), config, sel).unwrap()
    }

    fn state(t: TimeUs, p: [f32; 3], vz: f32) -> VehicleState {
        VehicleState {
            time: t,
            position_m: Vec3::new(p[0], p[1], p[2]),
            velocity_mps: Vec3::new(0.0, 0.0, vz),
            ..VehicleState::default()
        }
    }

    /// Feeds the truth `s` and a level IMU sample reading `accel` [m/s²] up (with a little noise,
    /// as a working IMU has), then ticks.
    fn step(st: &mut FlightStack, s: VehicleState, accel: f32) {
        step_imu(st, s, accel, (s.time.0 / 1000 % 7) as f32 * 1e-4);
    }

    fn step_imu(st: &mut FlightStack, s: VehicleState, accel: f32, gyro_x: f32) {
        st.on_ground_truth(&s);
        st.on_imu(&ImuSample {
            time: s.time,
            gyro_radps: Vec3::new(gyro_x, 0.0, 0.0),
            accel_mps2: Vec3::new(0.0, 0.0, accel),
        });
        st.tick(s.time);
    }

    #[test]
    fn a_stuck_imu_disarms_after_its_time() {
        let mut st = holding(StackConfig::default());
        for k in 10_001..=10_049u64 {
            step_imu(&mut st, state(TimeUs(k * 1000), [0.0, 0.0, 1.0], 0.0), 9.81, 0.001);
        }
        assert_eq!(st.mode(), FlightMode::Hold, "49 ms repeated is not yet stuck");
        for k in 10_050..=10_060u64 {
            step_imu(&mut st, state(TimeUs(k * 1000), [0.0, 0.0, 1.0], 0.0), 9.81, 0.001);
        }
        assert_eq!(st.mode(), FlightMode::Disarmed);
        let e = st.take_failsafe_event().unwrap();
        assert_eq!((e.kind, e.action), (FailsafeKind::ImuStuck, FailsafeAction::Disarm));
    }

    /// Armed, taken off and holding at 1 m at 10 s (the truth is put there).
    fn holding(config: StackConfig) -> FlightStack {
        let mut st = stack(config);
        step(&mut st, state(TimeUs(0), [0.0; 3], 0.0), 9.81);
        st.arm(TimeUs(0)).unwrap();
        st.takeoff(TimeUs(0), Some(1.0)).unwrap();
        for k in 1..=10_000u64 {
            step(&mut st, state(TimeUs(k * 1000), [0.0, 0.0, 1.0], 0.0), 9.81);
        }
        assert_eq!(st.mode(), FlightMode::Hold);
        st
    }

    #[test]
    fn a_lost_link_lands_refuses_the_user_until_it_is_back_and_is_reported() {
        let mut st = holding(StackConfig::default());
        st.on_gcs_heartbeat(TimeUs(10_000_000));
        let mut landed_at = None;
        for k in 10_001..=16_000u64 {
            let now = TimeUs(k * 1000);
            step(&mut st, state(now, [0.0, 0.0, 1.0], 0.0), 9.81);
            if landed_at.is_none() && st.mode() == FlightMode::Land {
                landed_at = Some(now);
            }
        }
        // Heard at 10 s, silent for more than 5 s: the first outer step after 15 s.
        let t = landed_at.expect("landing").as_secs_f64();
        assert!((15.0..15.01).contains(&t), "landed at {t} s");
        let e = st.take_failsafe_event().expect("an event");
        assert_eq!((e.kind, e.action), (FailsafeKind::LinkLost, FailsafeAction::Land));
        assert!(st.take_failsafe_event().is_none(), "raised once");
        assert_eq!(st.failsafe_action(), FailsafeAction::Land);
        let now = TimeUs(16_000_000);
        assert!(matches!(st.hold(now), Err(CommandRefusal::Failsafe { kind: FailsafeKind::LinkLost, .. })));
        // The ground station is back: the user takes over.
        st.on_gcs_heartbeat(now);
        step(&mut st, state(TimeUs(16_010_000), [0.0, 0.0, 0.9], 0.0), 9.81);
        assert_eq!(st.hold(TimeUs(16_010_000)), Ok(()));
        assert_eq!(st.mode(), FlightMode::Hold);
    }

    #[test]
    fn the_descent_on_attitude_alone_flies_its_speed_and_disarms_once_down() {
        let mut st = holding(StackConfig::default());
        let e = FailsafeEvent {
            time: TimeUs(10_000_000),
            kind: FailsafeKind::EstimatorDiverged,
            action: FailsafeAction::Descend,
            value: 3.0,
        };
        st.carry_out(TimeUs(10_000_000), e);
        assert!(st.descending_blind() && st.mode() == FlightMode::Land);
        // Descending at its speed for 2 s: still armed, at about hover thrust.
        for k in 10_001..=12_000u64 {
            step(&mut st, state(TimeUs(k * 1000), [0.0, 0.0, 0.5], -0.7), 9.81);
        }
        assert!(st.mode().is_armed());
        let w = VehicleParams::reference().weight_n();
        assert!((st.thrust_rates().collective_thrust_n - w).abs() < 0.02 * w);
        // On the floor: stopped for a second, then disarmed.
        let mut disarmed_at = None;
        for k in 12_001..=14_000u64 {
            let now = TimeUs(k * 1000);
            step(&mut st, state(now, [0.0, 0.0, 0.0], 0.0), 9.81);
            if disarmed_at.is_none() && !st.mode().is_armed() {
                disarmed_at = Some(now.as_secs_f64());
            }
        }
        let t = disarmed_at.expect("disarmed");
        assert!((13.0..13.02).contains(&t), "disarmed at {t} s");
        assert!(!st.descending_blind());
    }

    #[test]
    fn leaving_the_fence_lands_and_an_impact_disarms() {
        let mut config = StackConfig::default();
        config.failsafe.fence.east_m = (-10.0, 10.0);
        let mut st = holding(config);
        step(&mut st, state(TimeUs(10_001_000), [10.5, 0.0, 1.0], 0.0), 9.81);
        for k in 10_002..=10_010u64 {
            step(&mut st, state(TimeUs(k * 1000), [10.5, 0.0, 1.0], 0.0), 9.81);
        }
        assert_eq!(st.mode(), FlightMode::Land);
        let e = st.take_failsafe_event().unwrap();
        assert_eq!(e.kind, FailsafeKind::Geofence);
        assert!((e.value - 0.5).abs() < 1e-4, "{e:?}");
        for k in 10_011..=10_020u64 {
            step(&mut st, state(TimeUs(k * 1000), [10.5, 0.0, 1.0], -4.0), 200.0);
        }
        assert_eq!(st.mode(), FlightMode::Disarmed);
        assert_eq!(
            st.take_failsafe_event().map(|e| (e.kind, e.action)),
            Some((FailsafeKind::Crash, FailsafeAction::Disarm))
        );
    }

    #[test]
    fn pre_arm_refuses_outside_the_fence_tilted_or_without_an_imu() {
        let mut config = StackConfig::default();
        config.failsafe.fence.east_m = (-10.0, 10.0);
        let mut st = stack(config);
        step(&mut st, state(TimeUs(0), [12.0, 0.0, 0.0], 0.0), 9.81);
        assert_eq!(st.arm(TimeUs(0)), Err(ArmRefusal::Failsafe(FailsafeKind::Geofence)));
        let mut tilted = state(TimeUs(1000), [0.0; 3], 0.0);
        tilted.attitude = Attitude::from_euler_rad(0.4, 0.0, 0.0);
        step(&mut st, tilted, 9.81);
        assert_eq!(st.arm(TimeUs(1000)), Err(ArmRefusal::NotLevel));
        st.on_ground_truth(&state(TimeUs(500_000), [0.0; 3], 0.0));
        assert_eq!(st.arm(TimeUs(500_000)), Err(ArmRefusal::ImuStale));
        step(&mut st, state(TimeUs(600_000), [0.0; 3], 0.0), 9.81);
        assert_eq!(st.arm(TimeUs(600_000)), Ok(()));
    }
}
