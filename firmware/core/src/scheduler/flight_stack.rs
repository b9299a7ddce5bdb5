//! [`FlightStack`]: the whole flight graph behind one set of callbacks and one `tick`.

use super::counters::{StackCounters, bump, fault_index};
use crate::allocation::{AllocationError, WlsAllocation, WlsConfig};
use crate::control::outer::GeometricGains;
use crate::frames::Vec3;
use crate::graph::{Allocation, InnerInputs, InnerOutput, Sampler, Trajectory, UpdateOutcome};
use crate::sampling::TimeSampler;
use crate::supervisor::{ArmRefusal, FlightMode, Supervisor, SupervisorConfig};
use crate::time::{DurationUs, TimeUs};
use crate::trajectory::PiecewisePolynomial;
use crate::types::{
    BaroSample, FlatOutput, ImuBias, ImuSample, MagSample, Odometry, Reference, RotorCommands, RotorFeedback,
    ThrustRates, VehicleState, Wrench,
};
use crate::variants::{EstimatorKind, EstimatorVariant, InnerKind, InnerVariant, OuterKind, OuterVariant};
use crate::vehicle::VehicleParams;

/// Loop rates and supervisor thresholds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StackConfig {
    /// Outer-loop rate [Hz].
    pub outer_rate_hz: f32,
    /// Inner-loop rate [Hz].
    pub inner_rate_hz: f32,
    /// Oldest estimate the controllers may fly on [s]; past it the stack stops the motors.
    pub estimate_timeout_s: f32,
    /// Supervisor thresholds.
    pub supervisor: SupervisorConfig,
    /// Gains of the geometric controller, as the outer loop and as the fallback; `None` takes the
    /// set matched to the inner loop ([`GeometricGains::matched_to`]).
    pub geometric_gains: Option<GeometricGains>,
}

impl Default for StackConfig {
    fn default() -> Self {
        Self {
            outer_rate_hz: 250.0,
            inner_rate_hz: 1000.0,
            estimate_timeout_s: 0.1,
            supervisor: SupervisorConfig::default(),
            geometric_gains: None,
        }
    }
}

impl StackConfig {
    /// The geometric gains a stack with `inner` flies on: the configured set, or the one matched
    /// to the inner loop.
    pub fn geometric_gains_for(&self, inner: InnerKind) -> GeometricGains {
        self.geometric_gains.unwrap_or_else(|| GeometricGains::matched_to(inner))
    }
}

/// Which implementation fills each slot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Selection {
    /// Outer loop.
    pub outer: OuterKind,
    /// Inner loop.
    pub inner: InnerKind,
    /// Estimator.
    pub estimator: EstimatorKind,
}

/// Why a stack could not be built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StackError {
    /// A selected implementation is not compiled in.
    NotCompiled(&'static str),
    /// A compiled-in implementation refuses the vehicle or the loop rate.
    Refused(&'static str),
    /// The allocation does not fit the vehicle.
    Allocation(AllocationError),
}

impl core::fmt::Display for StackError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            StackError::NotCompiled(n) => write!(f, "'{n}' is not compiled into this build"),
            StackError::Refused(n) => write!(f, "'{n}' refuses this vehicle or loop rate"),
            StackError::Allocation(e) => write!(f, "allocation: {e}"),
        }
    }
}

/// Why a trajectory or estimator was not loaded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoadRefused {
    /// The vehicle is flying; a swap mid-flight is not allowed here.
    Flying,
}

/// The flight graph, scheduled.
pub struct FlightStack {
    vehicle: VehicleParams,
    config: StackConfig,
    estimator: EstimatorVariant,
    outer: OuterVariant,
    fallback: Option<OuterVariant>,
    inner: InnerVariant,
    allocation: WlsAllocation,
    sampler: TimeSampler,
    trajectory: Option<PiecewisePolynomial>,
    /// The loaded trajectory's final point (the supervisor's landing reference), computed at load.
    trajectory_end: FlatOutput,
    supervisor: Supervisor,
    outer_period: DurationUs,
    inner_period: DurationUs,
    next_outer: TimeUs,
    next_inner: TimeUs,
    last_inner: Option<TimeUs>,
    imu: ImuSample,
    rotor_feedback: Option<RotorFeedback>,
    reference: Reference,
    thrust_rates: ThrustRates,
    wrench: Wrench,
    commands: RotorCommands,
    counters: StackCounters,
}

impl FlightStack {
    /// Builds the stack with the selected implementations.
    pub fn new(
        vehicle: VehicleParams,
        config: StackConfig,
        selection: Selection,
    ) -> Result<Self, StackError> {
        let gains = config.geometric_gains_for(selection.inner);
        let outer = OuterVariant::with_gains(selection.outer, &vehicle, gains)
            .ok_or(StackError::NotCompiled(selection.outer.name()))?;
        let inner = InnerVariant::new(selection.inner, &vehicle, config.inner_rate_hz).ok_or_else(|| {
            if selection.inner.is_compiled() {
                StackError::Refused(selection.inner.name())
            } else {
                StackError::NotCompiled(selection.inner.name())
            }
        })?;
        let estimator = EstimatorVariant::new(selection.estimator, &vehicle)
            .ok_or(StackError::NotCompiled(selection.estimator.name()))?;
        let allocation =
            WlsAllocation::new(&vehicle, WlsConfig::default()).map_err(StackError::Allocation)?;
        // The geometric controller is the safe fallback whenever it is compiled in.
        let fallback = OuterVariant::with_gains(OuterKind::Geometric, &vehicle, gains);
        Ok(Self {
            vehicle,
            config,
            estimator,
            outer,
            fallback,
            inner,
            allocation,
            sampler: TimeSampler::default(),
            trajectory: None,
            trajectory_end: FlatOutput::default(),
            supervisor: Supervisor::new(config.supervisor),
            outer_period: DurationUs::from_rate_hz(config.outer_rate_hz),
            inner_period: DurationUs::from_rate_hz(config.inner_rate_hz),
            next_outer: TimeUs::ZERO,
            next_inner: TimeUs::ZERO,
            last_inner: None,
            imu: ImuSample::default(),
            rotor_feedback: None,
            reference: Reference::default(),
            thrust_rates: ThrustRates::default(),
            wrench: Wrench::default(),
            commands: RotorCommands::disarmed(TimeUs::ZERO),
            counters: StackCounters::default(),
        })
    }

    /// Loads (copies) the trajectory to fly on the next arming. Refused while flying, leaving the
    /// current one in place.
    pub fn load_trajectory(&mut self, trajectory: &PiecewisePolynomial) -> Result<(), LoadRefused> {
        if self.supervisor.mode() == FlightMode::Flying {
            return Err(LoadRefused::Flying);
        }
        self.trajectory = Some(trajectory.clone());
        self.trajectory_end = trajectory.evaluate(trajectory.duration_s());
        Ok(())
    }

    /// Replaces the estimator (e.g. one built with a non-default configuration). Refused while flying.
    pub fn set_estimator(&mut self, estimator: EstimatorVariant) -> Result<(), LoadRefused> {
        if self.supervisor.mode() == FlightMode::Flying {
            return Err(LoadRefused::Flying);
        }
        self.estimator = estimator;
        Ok(())
    }

    /// Arms and starts the trajectory clock at `now`.
    pub fn arm(&mut self, now: TimeUs) -> Result<(), ArmRefusal> {
        let ready = self.estimator.as_dyn().healthy();
        self.supervisor.arm(ready, self.trajectory.is_some())?;
        self.sampler.restart(now);
        self.outer.as_dyn_mut().reset();
        if let Some(f) = self.fallback.as_mut() {
            f.as_dyn_mut().reset();
        }
        self.inner.as_dyn_mut().reset();
        self.allocation.reset();
        self.next_outer = now;
        self.next_inner = now;
        self.last_inner = None;
        Ok(())
    }

    /// Stops the motors at once.
    pub fn disarm(&mut self) {
        self.supervisor.disarm();
    }

    /// An IMU sample.
    pub fn on_imu(&mut self, imu: &ImuSample) {
        self.imu = *imu;
        let o = self.estimator.as_dyn_mut().on_imu(imu);
        self.counters.imu.record(o);
    }
    /// An odometry fix.
    pub fn on_odometry(&mut self, odometry: &Odometry) {
        let o = self.estimator.as_dyn_mut().on_odometry(odometry);
        self.counters.odometry.record(o);
    }
    /// A barometer sample.
    pub fn on_baro(&mut self, baro: &BaroSample) {
        let o = self.estimator.as_dyn_mut().on_baro(baro);
        self.counters.baro.record(o);
    }
    /// A magnetometer sample.
    pub fn on_mag(&mut self, mag: &MagSample) {
        let o = self.estimator.as_dyn_mut().on_mag(mag);
        self.counters.mag.record(o);
    }
    /// Rotor-speed feedback.
    pub fn on_rotor_feedback(&mut self, feedback: &RotorFeedback) {
        self.rotor_feedback = Some(*feedback);
    }
    /// The simulator's true state (SITL only; used by the `truth` estimator).
    pub fn on_ground_truth(&mut self, truth: &VehicleState) {
        let o = self.estimator.as_dyn_mut().on_ground_truth(truth);
        self.counters.truth.record(o);
    }
    /// The simulated IMU's true biases (SITL only; used by the `truth` estimator, see
    /// [`crate::graph::Estimator::on_ground_truth_imu_bias`]). Not counted: they come with every
    /// truth sample, which is.
    pub fn on_ground_truth_imu_bias(&mut self, bias: &ImuBias) -> UpdateOutcome {
        self.estimator.as_dyn_mut().on_ground_truth_imu_bias(bias)
    }

    /// Runs every loop whose deadline is due at `now` and returns the rotor commands to apply.
    pub fn tick(&mut self, now: TimeUs) -> RotorCommands {
        if self.supervisor.mode() != FlightMode::Flying {
            self.commands = RotorCommands::disarmed(now);
            return self.commands;
        }
        // Flying blind is worse than stopping: without a fresh estimate the motors stop. (The failsafe
        // issue replaces this with a controlled descent.)
        let fresh = self
            .estimator
            .as_dyn()
            .state()
            .filter(|s| now.secs_since(s.time) <= self.config.estimate_timeout_s);
        let Some(state) = fresh else {
            bump(&mut self.counters.missing_estimate);
            self.supervisor.disarm();
            self.commands = RotorCommands::disarmed(now);
            return self.commands;
        };
        if now >= self.next_outer {
            self.run_outer(now, &state);
            self.next_outer = advance(self.next_outer, self.outer_period, now);
        }
        if now >= self.next_inner {
            self.run_inner(now, &state);
            self.next_inner = advance(self.next_inner, self.inner_period, now);
        }
        self.commands
    }

    fn run_outer(&mut self, now: TimeUs, state: &VehicleState) {
        let Some(traj) = self.trajectory.as_ref() else { return };
        self.reference = self.sampler.sample(traj, now, state);
        bump(&mut self.counters.outer_ticks);

        let done = self.reference.trajectory_time_s >= traj.duration_s();
        let end = &self.trajectory_end;
        let on_ground = end.position_m.z() <= self.config.supervisor.landed_altitude_m;
        let height = state.position_m.z() - end.position_m.z();
        if self.supervisor.observe(now, done, on_ground, height, state.velocity_mps.norm()) {
            self.commands = RotorCommands::disarmed(now);
            return;
        }

        match self.outer.as_dyn_mut().update(state, &self.reference) {
            Ok(cmd) => self.thrust_rates = cmd,
            Err(fault) => {
                bump(&mut self.counters.outer_faults[fault_index(fault)]);
                bump(&mut self.counters.outer_fallbacks);
                let fb =
                    self.fallback.as_mut().and_then(|f| f.as_dyn_mut().update(state, &self.reference).ok());
                self.thrust_rates = fb.unwrap_or_else(|| level_hover(&self.vehicle, state, now));
            }
        }
        // Touched down at the end of the plan: the floor carries the weight, and flying on would only
        // slide and rock the vehicle on its feet, so the rotors go to idle until the supervisor
        // confirms the landing.
        if done && on_ground && height <= self.config.supervisor.spool_down_height_m {
            bump(&mut self.counters.spool_down_ticks);
            self.thrust_rates = ThrustRates { time: now, ..ThrustRates::default() };
        }
    }

    fn run_inner(&mut self, now: TimeUs, state: &VehicleState) {
        if self.supervisor.mode() != FlightMode::Flying {
            return;
        }
        let dt = self.last_inner.map_or(self.inner_period.as_secs_f32(), |t| now.secs_since(t));
        self.last_inner = Some(now);
        bump(&mut self.counters.inner_ticks);
        let inputs = InnerInputs {
            imu: self.imu,
            imu_bias: self.estimator.as_dyn().imu_bias().unwrap_or_default(),
            rotor_feedback: self.rotor_feedback,
            last_commands: self.commands,
            // Resting, not passing low: within the landed altitude of the floor and slower than
            // the landed speed.
            on_ground: state.position_m.z() <= self.config.supervisor.landed_altitude_m
                && state.velocity_mps.norm() <= self.config.supervisor.landed_speed_mps,
        };
        let output = match self.inner.as_dyn_mut().update(&self.thrust_rates, state, &inputs, dt) {
            Ok(o) => o,
            Err(fault) => {
                bump(&mut self.counters.inner_faults[fault_index(fault)]);
                bump(&mut self.counters.inner_fallbacks);
                InnerOutput::wrench(Wrench {
                    time: now,
                    collective_thrust_n: self.vehicle.weight_n(),
                    torque_nm: Vec3::zeros(),
                })
            }
        };
        self.wrench = output.wrench;
        let allocated = self.allocation.allocate(&self.wrench, output.spin_up.as_ref());
        if allocated.saturated {
            bump(&mut self.counters.saturated_allocations);
        }
        self.commands = allocated.commands;
        self.commands.time = now;
    }

    /// The current flight mode.
    pub fn mode(&self) -> FlightMode {
        self.supervisor.mode()
    }
    /// Flights that ended by landing and auto-disarming.
    pub fn completed_flights(&self) -> u32 {
        self.supervisor.completed_flights()
    }
    /// The geometric gains this stack was built with (the outer loop's when it is the geometric
    /// controller, and the fallback's).
    pub fn geometric_gains(&self) -> GeometricGains {
        self.config.geometric_gains_for(self.inner.kind())
    }
    /// The inner controller in use (for diagnostics such as INDI's status).
    pub fn inner(&self) -> &InnerVariant {
        &self.inner
    }
    /// The estimator in use (for diagnostics such as its covariance).
    pub fn estimator(&self) -> &EstimatorVariant {
        &self.estimator
    }
    /// The current estimate.
    pub fn state(&self) -> Option<VehicleState> {
        self.estimator.as_dyn().state()
    }
    /// The latest reference.
    pub fn reference(&self) -> &Reference {
        &self.reference
    }
    /// The latest outer-loop command.
    pub fn thrust_rates(&self) -> &ThrustRates {
        &self.thrust_rates
    }
    /// The latest inner-loop wrench.
    pub fn wrench(&self) -> &Wrench {
        &self.wrench
    }
    /// The latest rotor commands.
    pub fn commands(&self) -> &RotorCommands {
        &self.commands
    }
    /// The counters.
    pub fn counters(&self) -> &StackCounters {
        &self.counters
    }
    /// The loaded trajectory.
    pub fn trajectory(&self) -> Option<&PiecewisePolynomial> {
        self.trajectory.as_ref()
    }
    /// The vehicle description in use.
    pub fn vehicle(&self) -> &VehicleParams {
        &self.vehicle
    }
    /// The implementations in use.
    pub fn selection(&self) -> Selection {
        Selection { outer: self.outer.kind(), inner: self.inner.kind(), estimator: self.estimator.kind() }
    }
}

/// Gain of the levelling fallback [1/s].
const LEVEL_GAIN_PER_S: f32 = 6.0;

/// The last-resort outer command: level the vehicle (keeping its heading) at hover thrust. When the
/// state itself is unusable it holds zero rates.
fn level_hover(vehicle: &VehicleParams, state: &VehicleState, now: TimeUs) -> ThrustRates {
    let yaw = state.attitude.yaw_rad();
    let level = crate::frames::Attitude::from_euler_rad(0.0, 0.0, yaw);
    let q_e = state.attitude.0.inverse() * level.0;
    let sign = if q_e.w >= 0.0 { 1.0 } else { -1.0 };
    let rate = Vec3::new(q_e.i, q_e.j, 0.0) * (2.0 * sign * LEVEL_GAIN_PER_S);
    let rate = if rate.is_finite() { rate.clamp_abs(&vehicle.max_body_rate_radps) } else { Vec3::zeros() };
    ThrustRates {
        time: now,
        collective_thrust_n: vehicle.weight_n(),
        body_rate_radps: rate,
        body_accel_radps2: Vec3::zeros(),
    }
}

/// The next deadline after `deadline`; when the host fell behind by more than a period, the schedule
/// restarts from `now` instead of running a burst of late steps.
fn advance(deadline: TimeUs, period: DurationUs, now: TimeUs) -> TimeUs {
    let next = deadline + period;
    if next <= now { now + period } else { next }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::World;
    use crate::trajectory::PolySegment;

    fn stack() -> FlightStack {
        let sel =
            Selection { outer: OuterKind::Geometric, inner: InnerKind::Pid, estimator: EstimatorKind::Truth };
        FlightStack::new(VehicleParams::reference(), StackConfig::default(), sel).unwrap()
    }

    /// Without configured gains the stack builds the set matched to its inner loop; configured
    /// gains win over the match.
    #[test]
    fn outer_gains_follow_the_inner_loop_unless_configured() {
        let build = |inner: InnerKind, gains: Option<GeometricGains>| {
            let sel = Selection { outer: OuterKind::Geometric, inner, estimator: EstimatorKind::Truth };
            let config = StackConfig { geometric_gains: gains, ..StackConfig::default() };
            FlightStack::new(VehicleParams::reference(), config, sel).map(|s| s.geometric_gains())
        };
        assert_eq!(build(InnerKind::Pid, None), Ok(GeometricGains::default()));
        if InnerKind::Indi.is_compiled() {
            assert_eq!(build(InnerKind::Indi, None), Ok(GeometricGains::agile()));
            assert_eq!(
                build(InnerKind::Indi, Some(GeometricGains::default())),
                Ok(GeometricGains::default())
            );
        }
        assert_eq!(build(InnerKind::Pid, Some(GeometricGains::agile())), Ok(GeometricGains::agile()));
    }

    fn hold(at: Vec3<World>, duration_s: f32) -> PiecewisePolynomial {
        PiecewisePolynomial::from_segments(&[PolySegment::hold(at, 0.0, duration_s)]).unwrap()
    }

    fn at_rest(time: TimeUs, z_m: f32) -> VehicleState {
        VehicleState { time, position_m: Vec3::new(0.0, 0.0, z_m), ..VehicleState::default() }
    }

    /// INDI's sync filter is designed for the rate the stack runs it at; a rate it refuses is an
    /// error that says so, not "not compiled".
    #[test]
    fn indi_follows_the_stack_s_inner_rate() {
        let sel = Selection {
            outer: OuterKind::Geometric,
            inner: InnerKind::Indi,
            estimator: EstimatorKind::Truth,
        };
        let config = StackConfig { inner_rate_hz: 2000.0, ..StackConfig::default() };
        let s = FlightStack::new(VehicleParams::reference(), config, sel).unwrap();
        match s.inner() {
            InnerVariant::Indi(c) => assert_eq!(c.config().sample_rate_hz, 2000.0),
            other => panic!("expected INDI, got {other:?}"),
        }
        let too_slow = StackConfig { inner_rate_hz: 50.0, ..StackConfig::default() };
        let e = FlightStack::new(VehicleParams::reference(), too_slow, sel).err();
        assert_eq!(e, Some(StackError::Refused("indi")));
    }

    #[test]
    fn late_host_does_not_burst() {
        assert_eq!(advance(TimeUs(0), DurationUs(1000), TimeUs(500)), TimeUs(1000));
        assert_eq!(advance(TimeUs(0), DurationUs(1000), TimeUs(5000)), TimeUs(6000));
    }

    #[test]
    fn arming_needs_an_estimate_and_a_trajectory() {
        let mut s = stack();
        assert_eq!(s.arm(TimeUs(0)), Err(ArmRefusal::EstimatorNotReady));
        s.on_ground_truth(&at_rest(TimeUs(0), 1.0));
        assert_eq!(s.arm(TimeUs(0)), Err(ArmRefusal::NoTrajectory));
        s.load_trajectory(&hold(Vec3::new(0.0, 0.0, 1.0), 5.0)).unwrap();
        assert_eq!(s.arm(TimeUs(0)), Ok(()));
        assert_eq!(s.load_trajectory(&hold(Vec3::zeros(), 1.0)), Err(LoadRefused::Flying));
    }

    #[test]
    fn loops_run_at_their_rates_and_hover_commands_weight() {
        let mut s = stack();
        s.on_ground_truth(&at_rest(TimeUs(0), 1.0));
        s.load_trajectory(&hold(Vec3::new(0.0, 0.0, 1.0), 5.0)).unwrap();
        s.arm(TimeUs(0)).unwrap();
        for k in 0..1000u64 {
            let now = TimeUs(k * 1000);
            s.on_ground_truth(&at_rest(now, 1.0));
            let c = s.tick(now);
            assert!(c.armed && c.throttle[..4].iter().all(|u| (0.0..=1.0).contains(u)));
        }
        assert_eq!(s.counters().outer_ticks, 250);
        assert_eq!(s.counters().inner_ticks, 1000);
        assert!((s.thrust_rates().collective_thrust_n - VehicleParams::reference().weight_n()).abs() < 1e-3);
        assert_eq!(s.counters().outer_fallbacks, 0);
    }

    #[test]
    fn a_non_finite_reference_falls_back_to_level_hover() {
        let mut s = stack();
        // A septic coefficient that overflows f32 a few seconds in.
        let mut seg = PolySegment::hold(Vec3::new(0.0, 0.0, 1.0), 0.0, 10.0);
        seg.coeffs[0][7] = 3.0e38;
        s.on_ground_truth(&at_rest(TimeUs(0), 1.0));
        s.load_trajectory(&PiecewisePolynomial::from_segments(&[seg]).unwrap()).unwrap();
        s.arm(TimeUs(0)).unwrap();
        let now = TimeUs(5_000_000);
        s.on_ground_truth(&at_rest(now, 1.0));
        let c = s.tick(now);
        assert!(s.counters().outer_faults[0] >= 1, "{:?}", s.counters());
        assert!(s.counters().outer_fallbacks >= 1);
        assert!((s.thrust_rates().collective_thrust_n - VehicleParams::reference().weight_n()).abs() < 1e-3);
        assert!(c.armed && c.throttle.iter().all(|u| u.is_finite()));
    }

    #[test]
    fn level_hover_rolls_back_towards_level_and_keeps_heading() {
        let v = VehicleParams::reference();
        let mut st = at_rest(TimeUs(0), 1.0);
        st.attitude = crate::frames::Attitude::from_euler_rad(0.3, -0.2, 1.0);
        let c = level_hover(&v, &st, TimeUs(0));
        assert!(c.body_rate_radps.x() < -0.5 && c.body_rate_radps.y() > 0.3, "{:?}", c.body_rate_radps);
        assert_eq!(c.body_rate_radps.z(), 0.0);
    }

    #[test]
    fn a_stale_estimate_stops_the_motors() {
        let mut s = stack();
        s.on_ground_truth(&at_rest(TimeUs(0), 1.0));
        s.load_trajectory(&hold(Vec3::new(0.0, 0.0, 1.0), 5.0)).unwrap();
        s.arm(TimeUs(0)).unwrap();
        assert!(s.tick(TimeUs(50_000)).armed);
        let c = s.tick(TimeUs(150_000));
        assert!(!c.armed);
        assert_eq!(s.mode(), FlightMode::Disarmed);
        assert_eq!(s.counters().missing_estimate, 1);
    }

    #[test]
    fn a_plan_that_ends_on_the_ground_auto_disarms() {
        let mut s = stack();
        s.on_ground_truth(&at_rest(TimeUs(0), 0.0));
        s.load_trajectory(&hold(Vec3::zeros(), 0.5)).unwrap();
        s.arm(TimeUs(0)).unwrap();
        let mut disarmed_at = None;
        for k in 0..2000u64 {
            let now = TimeUs(k * 1000);
            s.on_ground_truth(&at_rest(now, 0.0));
            s.tick(now);
            if s.mode() == FlightMode::Disarmed {
                disarmed_at = Some(now);
                break;
            }
        }
        // Trajectory ends at 0.5 s; the landed condition must then hold for 0.3 s.
        let t = disarmed_at.expect("auto-disarm").as_secs_f64();
        assert!((0.79..0.82).contains(&t), "disarmed at {t} s");
        assert_eq!(s.completed_flights(), 1);
    }
}
