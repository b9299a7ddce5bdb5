//! [`FlightStack`]: the whole flight graph behind one set of callbacks and one `tick`.

use super::attitude_only::level_hover;
use super::counters::{StackCounters, bump, fault_index};
use crate::allocation::{AllocationError, WlsAllocation, WlsConfig};
use crate::control::outer::{GeometricGains, MpcTuning};
use crate::frames::Vec3;
use crate::graph::{
    Allocation, ControlFault, InnerInputs, InnerOutput, OuterDiagnostics, ReferenceSampling, Sampler,
    Trajectory, UpdateOutcome,
};
use crate::sampling::{SpatialSampler, SpatialSamplerConfig, TimeSampler};
use crate::supervisor::failsafe::{EventQueue, FailsafeMonitor};
use crate::supervisor::{
    ArmRefusal, CommandRefusal, FailsafeAction, FailsafeConfig, FailsafeKind, FlightMode, PlanLimits,
    Supervisor, SupervisorConfig, plans,
};
use crate::time::{DurationUs, TimeUs};
use crate::trajectory::PiecewisePolynomial;
use crate::trajectory::feasibility::{self, FeasibilityLimits};
use crate::types::{
    BaroSample, FlatOutput, ImuBias, ImuSample, MagSample, Odometry, Reference, RotorCommands, RotorFeedback,
    ThrustRates, VehicleState, Wrench,
};
use crate::variants::{
    EstimatorKind, EstimatorVariant, InnerKind, InnerTuning, InnerVariant, OuterKind, OuterVariant,
};
use crate::vehicle::VehicleParams;

/// Loop rates and supervisor thresholds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StackConfig {
    /// Outer-loop rate of the geometric controller [Hz].
    pub outer_rate_hz: f32,
    /// Outer-loop rate of the MPCs [Hz] (one solve per tick).
    pub mpc_rate_hz: f32,
    /// Tuning of the MPC outer loops.
    pub mpc: MpcTuning,
    /// Hold each MPC command back by its solve time ([`MpcTuning::solve_delay_us`]) before it takes
    /// effect. On the board the solve itself takes that long; SITL solves in no simulated time, so
    /// it turns this on to match the board's timing.
    pub emulate_solve_delay: bool,
    /// Bounds of the spatial sampler MPCTC flies uploaded trajectories on.
    pub spatial_sampler: SpatialSamplerConfig,
    /// Inner-loop rate [Hz].
    pub inner_rate_hz: f32,
    /// Oldest estimate the controllers may fly on [s]; past it the stack stops the motors.
    pub estimate_timeout_s: f32,
    /// Supervisor thresholds.
    pub supervisor: SupervisorConfig,
    /// Failsafe thresholds and actions.
    pub failsafe: FailsafeConfig,
    /// The battery pack, for the remaining-charge estimate.
    pub battery: crate::sensors::BatteryPack,
    /// Gains of the geometric controller, as the outer loop and as the fallback; `None` takes the
    /// set matched to the inner loop ([`GeometricGains::matched_to`]).
    pub geometric_gains: Option<GeometricGains>,
    /// Tuning of the inner loops.
    pub inner: InnerTuning,
    /// Weights and iterations of the allocation.
    pub allocation: WlsConfig,
}

impl Default for StackConfig {
    fn default() -> Self {
        Self {
            outer_rate_hz: 250.0,
            mpc_rate_hz: 100.0,
            mpc: MpcTuning::default(),
            emulate_solve_delay: false,
            spatial_sampler: SpatialSamplerConfig::default(),
            inner_rate_hz: 1000.0,
            estimate_timeout_s: 0.1,
            supervisor: SupervisorConfig::default(),
            failsafe: FailsafeConfig::default(),
            battery: crate::sensors::BatteryPack::default(),
            geometric_gains: None,
            inner: InnerTuning::default(),
            allocation: WlsConfig::default(),
        }
    }
}

impl StackConfig {
    /// The geometric gains a stack with `inner` flies on: the configured set, or the one matched
    /// to the inner loop.
    pub fn geometric_gains_for(&self, inner: InnerKind) -> GeometricGains {
        self.geometric_gains.unwrap_or_else(|| GeometricGains::matched_to(inner))
    }

    /// The outer-loop period for `outer`.
    pub fn outer_period_for(&self, outer: OuterKind) -> DurationUs {
        match outer {
            OuterKind::Mpctc | OuterKind::Nmpc => DurationUs::from_rate_hz(self.mpc_rate_hz),
            _ => DurationUs::from_rate_hz(self.outer_rate_hz),
        }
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
    /// The vehicle is flying the trajectory (or, for an estimator, is armed); nothing was replaced.
    Flying,
}

impl core::fmt::Display for LoadRefused {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("the vehicle is flying it: hold, land or disarm first")
    }
}

/// Which plan the sampler is playing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ActivePlan {
    /// None (disarmed or idle on the ground).
    None,
    /// A plan the vehicle made itself (takeoff, hold, land, transfer).
    Onboard,
    /// The loaded trajectory.
    Loaded,
}

/// What follows the onboard plan when it ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum AfterOnboard {
    /// Nothing: the sampler holds the end (hold, land).
    Stay,
    /// Hold at the end (takeoff).
    Hold,
    /// Start the loaded trajectory (transfer).
    StartLoaded,
}

mod failsafes;
mod outer_job;
use outer_job::OuterSlot;
pub use outer_job::{OuterJob, SolvedOuterJob};
#[cfg(feature = "outer-nn")]
mod nn_policy;
#[cfg(feature = "outer-nn")]
pub use nn_policy::PolicyRefused;

/// The flight graph, scheduled.
pub struct FlightStack {
    vehicle: VehicleParams,
    config: StackConfig,
    estimator: EstimatorVariant,
    /// The outer controller, or what the stack keeps of it while it is out in a job.
    outer: OuterSlot,
    /// Outer updates are handed out as jobs ([`FlightStack::set_outer_offload`]).
    offload: bool,
    /// The state of an outer step whose update waits to be taken as a job.
    job_due: Option<VehicleState>,
    /// The last job's number (a returned job must carry the lent controller's).
    job_ticket: u32,
    fallback: Option<OuterVariant>,
    inner: InnerVariant,
    allocation: WlsAllocation,
    sampler: TimeSampler,
    /// The spatial sampler, for outer loops that ask for it on the loaded trajectory.
    spatial: SpatialSampler,
    /// An outer command waiting for its emulated solve time, and when it takes effect.
    pending: Option<(TimeUs, ThrustRates)>,
    /// The uploaded trajectory, flown in `Trajectory` mode.
    loaded: Option<PiecewisePolynomial>,
    /// The plan the vehicle made itself for the current mode.
    onboard: PiecewisePolynomial,
    active: ActivePlan,
    after_onboard: AfterOnboard,
    /// The active plan's final point (the supervisor's landing reference), computed when it starts.
    plan_end: FlatOutput,
    /// The loaded trajectory was flown to its end (since it was loaded or last started).
    loaded_finished: bool,
    supervisor: Supervisor,
    outer_period: DurationUs,
    inner_period: DurationUs,
    next_outer: TimeUs,
    next_inner: TimeUs,
    last_inner: Option<TimeUs>,
    imu: ImuSample,
    rotor_feedback: Option<RotorFeedback>,
    battery: Option<crate::types::BatterySample>,
    reference: Reference,
    thrust_rates: ThrustRates,
    wrench: Wrench,
    commands: RotorCommands,
    counters: StackCounters,
    failsafe: FailsafeState,
}

/// Failsafe events kept for reports, per flight.
pub const FAILSAFE_HISTORY: usize = 16;

/// What the failsafes need to remember between steps.
#[derive(Clone, Copy, Debug, Default)]
struct FailsafeState {
    monitor: FailsafeMonitor,
    /// Raised events, for the endpoint to report.
    events: EventQueue,
    /// The first [`FAILSAFE_HISTORY`] events since arming, for reports.
    history: [Option<crate::supervisor::FailsafeEvent>; FAILSAFE_HISTORY],
    /// The most severe action taken in this flight.
    action: FailsafeAction,
    /// The ground station's last heartbeat.
    last_gcs: Option<TimeUs>,
    /// Since when the IMU has repeated the same sample.
    imu_repeating_since: Option<TimeUs>,
    /// Since when every position fix has been refused by the gate.
    refusing_since: Option<TimeUs>,
    /// Failed outer steps in a row.
    outer_faults_in_row: u32,
    /// The descent on attitude alone: since when, and since when it has stopped descending.
    descent: Option<(TimeUs, Option<TimeUs>)>,
}

impl FlightStack {
    /// Builds the stack with the selected implementations.
    pub fn new(
        vehicle: VehicleParams,
        config: StackConfig,
        selection: Selection,
    ) -> Result<Self, StackError> {
        let gains = config.geometric_gains_for(selection.inner);
        let outer = OuterVariant::with_tuning(selection.outer, &vehicle, gains, &config.mpc).ok_or(
            if selection.outer.is_compiled() {
                StackError::Refused(selection.outer.name())
            } else {
                StackError::NotCompiled(selection.outer.name())
            },
        )?;
        let inner = InnerVariant::with_tuning(selection.inner, &vehicle, config.inner_rate_hz, &config.inner)
            .ok_or_else(|| {
                if selection.inner.is_compiled() {
                    StackError::Refused(selection.inner.name())
                } else {
                    StackError::NotCompiled(selection.inner.name())
                }
            })?;
        let estimator = EstimatorVariant::new(selection.estimator, &vehicle)
            .ok_or(StackError::NotCompiled(selection.estimator.name()))?;
        let allocation = WlsAllocation::new(&vehicle, config.allocation).map_err(StackError::Allocation)?;
        // The geometric controller is the safe fallback whenever it is compiled in.
        let fallback = OuterVariant::with_tuning(OuterKind::Geometric, &vehicle, gains, &config.mpc);
        Ok(Self {
            vehicle,
            config,
            estimator,
            outer: OuterSlot::Here(outer),
            offload: false,
            job_due: None,
            job_ticket: 0,
            fallback,
            inner,
            allocation,
            sampler: TimeSampler::default(),
            spatial: SpatialSampler::new(config.spatial_sampler, TimeUs::ZERO),
            pending: None,
            loaded: None,
            onboard: PiecewisePolynomial::new(),
            active: ActivePlan::None,
            after_onboard: AfterOnboard::Stay,
            plan_end: FlatOutput::default(),
            loaded_finished: false,
            supervisor: Supervisor::new(config.supervisor),
            outer_period: config.outer_period_for(selection.outer),
            inner_period: DurationUs::from_rate_hz(config.inner_rate_hz),
            next_outer: TimeUs::ZERO,
            next_inner: TimeUs::ZERO,
            last_inner: None,
            imu: ImuSample::default(),
            rotor_feedback: None,
            battery: None,
            reference: Reference::default(),
            thrust_rates: ThrustRates::default(),
            wrench: Wrench::default(),
            commands: RotorCommands::disarmed(TimeUs::ZERO),
            counters: StackCounters::default(),
            failsafe: FailsafeState::default(),
        })
    }

    /// Loads (copies) the trajectory that `start_trajectory` flies. Refused while that trajectory
    /// is being flown, leaving it in place; allowed in every other mode.
    pub fn load_trajectory(&mut self, trajectory: &PiecewisePolynomial) -> Result<(), LoadRefused> {
        if self.supervisor.mode() == FlightMode::Trajectory {
            return Err(LoadRefused::Flying);
        }
        self.loaded = Some(trajectory.clone());
        self.loaded_finished = false;
        Ok(())
    }

    /// Replaces the estimator (e.g. one built with a non-default configuration). Refused while armed.
    pub fn set_estimator(&mut self, estimator: EstimatorVariant) -> Result<(), LoadRefused> {
        if self.supervisor.mode().is_armed() {
            return Err(LoadRefused::Flying);
        }
        self.estimator = estimator;
        Ok(())
    }

    /// A fresh estimate at `now`, if there is one.
    fn fresh_state(&self, now: TimeUs) -> Option<VehicleState> {
        self.estimator.as_dyn().state().filter(|s| now.secs_since(s.time) <= self.config.estimate_timeout_s)
    }

    /// True when `state` rests on the floor.
    fn resting_on_ground(&self, state: &VehicleState) -> bool {
        let sup = &self.config.supervisor;
        state.position_m.z() <= sup.landed_altitude_m && state.velocity_mps.norm() <= sup.landed_speed_mps
    }

    /// Arms: the rotors go to idle on the ground (mode `Idle`). Already armed is not an error.
    pub fn arm(&mut self, now: TimeUs) -> Result<(), ArmRefusal> {
        if self.supervisor.mode().is_armed() {
            return Ok(());
        }
        if !self.estimator.as_dyn().healthy() {
            return Err(ArmRefusal::EstimatorNotReady);
        }
        let state = self.fresh_state(now).ok_or(ArmRefusal::EstimateStale)?;
        if !self.resting_on_ground(&state) {
            return Err(ArmRefusal::NotOnGround);
        }
        if now.secs_since(self.imu.time) > self.config.estimate_timeout_s {
            return Err(ArmRefusal::ImuStale);
        }
        if state.attitude.tilt_rad() > self.config.supervisor.arm_max_tilt_rad {
            return Err(ArmRefusal::NotLevel);
        }
        // The failsafe conditions, checked now (they are watched at the outer rate only in flight).
        self.observe_failsafes(now, &state);
        if let Some(kind) = FailsafeKind::ALL.into_iter().find(|k| self.failsafe.monitor.is_active(*k)) {
            return Err(ArmRefusal::Failsafe(kind));
        }
        if self.loaded.as_ref().is_some_and(|t| failsafes::leaves_fence(t, &self.config.failsafe)) {
            return Err(ArmRefusal::TrajectoryOutsideFence);
        }
        self.failsafe.monitor.rearm();
        self.failsafe.history = [None; FAILSAFE_HISTORY];
        self.failsafe.action = FailsafeAction::None;
        self.failsafe.descent = None;
        self.failsafe.outer_faults_in_row = 0;
        self.outer.reset();
        if let Some(f) = self.fallback.as_mut() {
            f.as_dyn_mut().reset();
        }
        self.inner.as_dyn_mut().reset();
        self.allocation.reset();
        self.active = ActivePlan::None;
        self.drop_pending();
        self.next_outer = now;
        self.next_inner = now;
        self.last_inner = None;
        self.supervisor.enter(FlightMode::Idle, now);
        Ok(())
    }

    /// Stops the motors at once, in any mode (flight termination).
    pub fn kill(&mut self, now: TimeUs) {
        self.supervisor.disarm(now);
        self.active = ActivePlan::None;
        self.drop_pending();
        self.failsafe.descent = None;
    }

    /// Disarms. On the ground (idle, or resting at the end of a landing) it always may; in the air
    /// only with `force`.
    pub fn disarm(&mut self, now: TimeUs, force: bool) -> Result<(), CommandRefusal> {
        let mode = self.supervisor.mode();
        let on_ground = self.state().is_some_and(|s| self.resting_on_ground(&s));
        if mode.is_flying() && !on_ground && !force {
            return Err(CommandRefusal::InAir);
        }
        self.kill(now);
        Ok(())
    }

    /// The reference the vehicle is flying now (or, idle on the ground, its resting estimate): the
    /// state every onboard plan starts from, so that mode changes are bumpless.
    fn current_reference(&self, now: TimeUs) -> Result<FlatOutput, CommandRefusal> {
        if self.supervisor.mode().is_flying() {
            let r = self.reference.flat;
            return if r.is_finite() { Ok(r) } else { Err(CommandRefusal::PlanFailed) };
        }
        let s = self.fresh_state(now).ok_or(CommandRefusal::NoEstimate)?;
        Ok(FlatOutput::hover(s.position_m, s.attitude.yaw_rad()))
    }

    fn plan_limits(&self) -> PlanLimits {
        let s = &self.config.supervisor;
        PlanLimits {
            takeoff_speed_mps: s.takeoff_speed_mps,
            land_speed_mps: s.land_speed_mps,
            transfer_speed_mps: s.transfer_speed_mps,
        }
    }

    /// Starts playing `plan` (the onboard one, or the loaded trajectory) at `now`, in `mode`.
    fn begin(&mut self, now: TimeUs, mode: FlightMode, active: ActivePlan, after: AfterOnboard) {
        let end = match active {
            ActivePlan::Onboard => self.onboard.evaluate(self.onboard.duration_s()),
            ActivePlan::Loaded => {
                self.loaded.as_ref().map_or_else(FlatOutput::default, |t| t.evaluate(t.duration_s()))
            }
            ActivePlan::None => FlatOutput::default(),
        };
        self.plan_end = end;
        if active == ActivePlan::Loaded {
            self.loaded_finished = false;
        }
        self.active = active;
        self.after_onboard = after;
        self.sampler.restart(now);
        self.spatial.restart(now);
        self.next_outer = self.next_outer.min(now);
        self.supervisor.enter(mode, now);
    }

    fn begin_onboard(
        &mut self,
        now: TimeUs,
        mode: FlightMode,
        plan: Result<PiecewisePolynomial, crate::trajectory::TrajectoryError>,
        after: AfterOnboard,
    ) -> Result<(), CommandRefusal> {
        self.onboard = plan.map_err(|_| CommandRefusal::PlanFailed)?;
        self.begin(now, mode, ActivePlan::Onboard, after);
        Ok(())
    }

    /// Takes off from `Idle`, climbing `height_m` (default: the configured takeoff height) and then
    /// holding. Repeating it while taking off is accepted and changes nothing.
    pub fn takeoff(&mut self, now: TimeUs, height_m: Option<f32>) -> Result<(), CommandRefusal> {
        let height = height_m.unwrap_or(self.config.supervisor.takeoff_height_m);
        if !(height.is_finite() && (0.2..=50.0).contains(&height)) {
            return Err(CommandRefusal::BadArgument {
                name: "takeoff height",
                value: height,
                allowed: "0.2 … 50 m",
            });
        }
        self.take_over(FailsafeAction::None)?;
        match self.supervisor.mode() {
            FlightMode::Takeoff => return Ok(()),
            FlightMode::Idle => {}
            FlightMode::Disarmed => return Err(CommandRefusal::Disarmed),
            mode => return Err(CommandRefusal::WrongMode { mode, needs: "idle on the ground" }),
        }
        let from = self.current_reference(now)?;
        let plan = plans::takeoff(&from, height, &self.plan_limits());
        self.begin_onboard(now, FlightMode::Takeoff, plan, AfterOnboard::Hold)
    }

    /// Starts the loaded trajectory. On the ground it must start where the vehicle is; in the air
    /// the vehicle first brakes and flies to its start. Repeating it while flying it is accepted.
    pub fn start_trajectory(&mut self, now: TimeUs) -> Result<(), CommandRefusal> {
        let mode = self.supervisor.mode();
        if mode == FlightMode::Trajectory {
            return Ok(());
        }
        if mode == FlightMode::Disarmed {
            return Err(CommandRefusal::Disarmed);
        }
        self.take_over(FailsafeAction::None)?;
        if self.loaded.as_ref().is_some_and(|t| failsafes::leaves_fence(t, &self.config.failsafe)) {
            return Err(CommandRefusal::Arm(ArmRefusal::TrajectoryOutsideFence));
        }
        if mode == FlightMode::Land {
            return Err(CommandRefusal::WrongMode { mode, needs: "idle, takeoff or hold" });
        }
        let start = self.loaded.as_ref().ok_or(CommandRefusal::NoTrajectory)?.evaluate(0.0);
        let from = self.current_reference(now)?;
        let distance_m = (start.position_m - from.position_m).norm();
        if mode == FlightMode::Idle {
            let tolerance_m = self.config.supervisor.start_tolerance_m;
            if distance_m > tolerance_m {
                return Err(CommandRefusal::StartTooFar { distance_m, tolerance_m });
            }
            // From the ground the plan flies as it is: it must start at rest, or the reference steps.
            let speed = start.velocity_mps.norm();
            if speed > START_AT_REST_MPS {
                return Err(CommandRefusal::BadArgument {
                    name: "trajectory start speed",
                    value: speed,
                    allowed: "at rest (≤ 0.1 m/s) to start on the ground",
                });
            }
            self.begin(now, FlightMode::Trajectory, ActivePlan::Loaded, AfterOnboard::Stay);
            return Ok(());
        }
        let plan =
            plans::transfer(&from, &start, &self.plan_limits()).map_err(|_| CommandRefusal::PlanFailed)?;
        // The vehicle's own plan is checked like an upload (a fast start close by swings back).
        feasibility::check(&plan, &self.vehicle, &FeasibilityLimits::default())
            .map_err(CommandRefusal::TransferInfeasible)?;
        self.begin_onboard(now, FlightMode::Trajectory, Ok(plan), AfterOnboard::StartLoaded)
    }

    /// Brakes and holds where the vehicle can stop. Repeating it while holding is accepted.
    pub fn hold(&mut self, now: TimeUs) -> Result<(), CommandRefusal> {
        self.take_over(FailsafeAction::Hold)?;
        match self.supervisor.mode() {
            FlightMode::Hold => return Ok(()),
            FlightMode::Takeoff | FlightMode::Trajectory | FlightMode::Land => {}
            FlightMode::Disarmed => return Err(CommandRefusal::Disarmed),
            mode => return Err(CommandRefusal::WrongMode { mode, needs: "to be in the air" }),
        }
        let from = self.current_reference(now)?;
        self.begin_onboard(now, FlightMode::Hold, plans::hold(&from), AfterOnboard::Stay)
    }

    /// Brakes, descends to the floor and disarms once landed. Idle on the ground it disarms at
    /// once. Repeating it while landing is accepted.
    pub fn land(&mut self, now: TimeUs) -> Result<(), CommandRefusal> {
        // A user's land during a descent on attitude alone (once no condition holds) plans a
        // landing on the estimate instead.
        let blind = self.failsafe.descent.is_some();
        self.take_over(FailsafeAction::Land)?;
        match self.supervisor.mode() {
            FlightMode::Land if !blind => return Ok(()),
            FlightMode::Idle => {
                self.kill(now);
                return Ok(());
            }
            FlightMode::Disarmed => return Err(CommandRefusal::Disarmed),
            _ => {}
        }
        let from = self.current_reference(now)?;
        let plan = plans::land(&from, 0.0, &self.plan_limits());
        self.begin_onboard(now, FlightMode::Land, plan, AfterOnboard::Stay)
    }

    /// Live tuning, applied between ticks: the geometric gains, the MPC tuning (before the next
    /// solve), the inner loops' tunings, the allocation's weights, the supervisor's thresholds and
    /// the estimate timeout. Rates and the
    /// selection are not changed here (see [`FlightStack::select`]). Controllers keep their state.
    /// On `Err` (the allocation or the inner loop refused its tuning; the field is named) nothing
    /// changed.
    pub fn retune(&mut self, config: &StackConfig) -> Result<(), &'static str> {
        config.allocation.validate().map_err(|e| e.field)?;
        // Checked before anything changes, so a refusal leaves the flying controller untouched.
        config.mpc.solver_settings(&self.vehicle)?;
        self.inner.retune(&config.inner)?;
        // Checked above, so this cannot fail.
        let _ = self.outer.set_mpc_tuning(&config.mpc);
        self.config.mpc = config.mpc;
        // Validated above, so this cannot fail.
        let _ = self.allocation.set_config(config.allocation);
        self.config.allocation = config.allocation;
        let gains = config.geometric_gains_for(self.inner.kind());
        self.outer.set_geometric_gains(gains);
        if let Some(f) = self.fallback.as_mut() {
            f.set_geometric_gains(gains);
        }
        self.config.geometric_gains = config.geometric_gains;
        self.config.inner = config.inner;
        self.config.supervisor = config.supervisor;
        self.config.failsafe = config.failsafe;
        self.config.battery = config.battery;
        self.config.estimate_timeout_s = config.estimate_timeout_s;
        self.supervisor.set_config(config.supervisor);
        Ok(())
    }

    /// Switches the outer and inner loops among the compiled-in variants, in flight too. The switch
    /// is bumpless: the new inner loop starts from the commands the old one left (INDI is
    /// incremental on them), the outer gains follow the inner loop as at build time, and nothing
    /// else is reset. On `Err` nothing changed.
    pub fn select(&mut self, outer: OuterKind, inner: InnerKind) -> Result<(), StackError> {
        let gains = self.config.geometric_gains_for(inner);
        let new_inner = if inner == self.inner.kind() {
            None
        } else {
            let v = InnerVariant::with_tuning(
                inner,
                &self.vehicle,
                self.config.inner_rate_hz,
                &self.config.inner,
            )
            .ok_or(if inner.is_compiled() {
                StackError::Refused(inner.name())
            } else {
                StackError::NotCompiled(inner.name())
            })?;
            Some(v)
        };
        let new_outer = if outer == self.outer.kind() {
            None
        } else {
            Some(OuterVariant::with_tuning(outer, &self.vehicle, gains, &self.config.mpc).ok_or(
                if outer.is_compiled() {
                    StackError::Refused(outer.name())
                } else {
                    StackError::NotCompiled(outer.name())
                },
            )?)
        };
        if let Some(v) = new_inner {
            self.inner = v;
        }
        let was = self.outer.sampling();
        match new_outer {
            Some(v) => {
                self.outer = OuterSlot::Here(v);
                self.outer_period = self.config.outer_period_for(outer);
                self.drop_pending();
            }
            // Selecting the flying controller again restarts it: an MPC that gave up flies again.
            None => self.outer.reset(),
        }
        self.keep_progress(was);
        self.outer.set_geometric_gains(gains);
        if let Some(f) = self.fallback.as_mut() {
            f.set_geometric_gains(gains);
        }
        Ok(())
    }

    /// An IMU sample.
    pub fn on_imu(&mut self, imu: &ImuSample) {
        let same = imu.gyro_radps == self.imu.gyro_radps && imu.accel_mps2 == self.imu.accel_mps2;
        if same && self.imu.time != TimeUs::ZERO {
            self.failsafe.imu_repeating_since.get_or_insert(self.imu.time);
        } else {
            self.failsafe.imu_repeating_since = None;
        }
        self.imu = *imu;
        let o = self.estimator.as_dyn_mut().on_imu(imu);
        self.counters.imu.record(o);
    }
    /// An odometry fix.
    pub fn on_odometry(&mut self, odometry: &Odometry) {
        let o = self.estimator.as_dyn_mut().on_odometry(odometry);
        self.counters.odometry.record(o);
        match o {
            UpdateOutcome::Applied => self.note_fix_outcome(odometry.time, false),
            UpdateOutcome::Rejected { .. } => self.note_fix_outcome(odometry.time, true),
            _ => {}
        }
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
    /// A battery-monitor sample (stored; the latest one is [`FlightStack::battery`]).
    pub fn on_battery(&mut self, sample: &crate::types::BatterySample) {
        self.battery = Some(*sample);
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
        if self.supervisor.observe_idle(now) {
            self.active = ActivePlan::None;
        }
        if !self.supervisor.mode().is_armed() {
            self.commands = RotorCommands::disarmed(now);
            return self.commands;
        }
        // Flying blind is worse than stopping: without a fresh estimate the motors stop. (The failsafe
        // issue replaces this with a controlled descent.)
        let Some(state) = self.fresh_state(now) else {
            bump(&mut self.counters.missing_estimate);
            self.kill(now);
            self.commands = RotorCommands::disarmed(now);
            return self.commands;
        };
        if now >= self.next_outer {
            self.observe_failsafes(now, &state);
            if !self.supervisor.mode().is_armed() {
                self.commands = RotorCommands::disarmed(now);
                return self.commands;
            }
            self.run_outer(now, &state);
            self.next_outer = advance(self.next_outer, self.outer_period, now);
        }
        if let Some((ready, cmd)) = self.pending
            && now >= ready
        {
            self.thrust_rates = cmd;
            self.pending = None;
        }
        if now >= self.next_inner {
            self.run_inner(now, &state);
            self.next_inner = advance(self.next_inner, self.inner_period, now);
        }
        self.commands
    }

    /// The plan the sampler plays.
    fn active_plan(&self) -> Option<&PiecewisePolynomial> {
        plan_of(self.active, &self.onboard, &self.loaded)
    }

    /// Follows an ended onboard plan with what it leads to (hold after a takeoff, the loaded
    /// trajectory after a transfer).
    fn chain_plans(&mut self, now: TimeUs) {
        match self.after_onboard {
            AfterOnboard::Stay => {}
            AfterOnboard::Hold => {
                let end = self.plan_end;
                let _ = self.begin_onboard(now, FlightMode::Hold, plans::hold(&end), AfterOnboard::Stay);
            }
            AfterOnboard::StartLoaded => {
                self.begin(now, FlightMode::Trajectory, ActivePlan::Loaded, AfterOnboard::Stay)
            }
        }
    }

    fn run_outer(&mut self, now: TimeUs, state: &VehicleState) {
        if self.run_descent(now, state) {
            return;
        }
        if self.active == ActivePlan::Onboard
            && self.after_onboard != AfterOnboard::Stay
            && now.secs_since(self.sampler.start()) >= self.onboard.duration_s()
        {
            self.chain_plans(now);
        }
        let Some(traj) = plan_of(self.active, &self.onboard, &self.loaded) else {
            // Idle on the ground: the rotors idle until a takeoff or a trajectory.
            self.thrust_rates = ThrustRates { time: now, ..ThrustRates::default() };
            self.drop_pending();
            return;
        };
        let duration_s = traj.duration_s();
        let spatial =
            self.active == ActivePlan::Loaded && self.outer.sampling() == ReferenceSampling::Spatial;
        self.reference = if spatial {
            self.spatial.sample(traj, now, state)
        } else {
            self.sampler.sample(traj, now, state)
        };
        bump(&mut self.counters.outer_ticks);

        let done = self.reference.trajectory_time_s >= duration_s;
        if done && self.active == ActivePlan::Loaded {
            self.loaded_finished = true;
        }
        let end = &self.plan_end;
        let on_ground = end.position_m.z() <= self.config.supervisor.landed_altitude_m;
        let height = state.position_m.z() - end.position_m.z();
        if self.supervisor.observe(now, done, on_ground, height, state.velocity_mps.norm()) {
            self.active = ActivePlan::None;
            self.commands = RotorCommands::disarmed(now);
            return;
        }
        // A trajectory that ended in the air holds at its end.
        if done
            && !on_ground
            && self.supervisor.mode() == FlightMode::Trajectory
            && self.active == ActivePlan::Loaded
        {
            let end = self.plan_end;
            let _ = self.begin_onboard(now, FlightMode::Hold, plans::hold(&end), AfterOnboard::Stay);
        }

        if plan_of(self.active, &self.onboard, &self.loaded).is_none() {
            return;
        }
        self.outer_update(now, state);
        // Touched down at the end of the plan: the floor carries the weight, and flying on would only
        // slide and rock the vehicle on its feet, so the rotors go to idle until the supervisor
        // confirms the landing.
        if done && on_ground && height <= self.config.supervisor.spool_down_height_m {
            bump(&mut self.counters.spool_down_ticks);
            self.thrust_rates = ThrustRates { time: now, ..ThrustRates::default() };
            // A command still waiting for its solve time must not end the spool-down.
            self.drop_pending();
        }
    }

    /// The outer controller's update at `now`: here, or handed out as a job (`outer_job.rs`).
    fn outer_update(&mut self, now: TimeUs, state: &VehicleState) {
        let offload = self.offloads();
        let (OuterSlot::Here(outer), false) = (&mut self.outer, offload) else {
            self.offload_update(now, state);
            return;
        };
        let Some(plan) = plan_of(self.active, &self.onboard, &self.loaded) else {
            return;
        };
        let kind = outer.kind();
        let outcome = outer.as_dyn_mut().update(state, &self.reference, plan);
        self.failsafe.note_outer_step(outcome.is_err());
        match outcome {
            Ok(cmd) => {
                let delay = match kind {
                    OuterKind::Mpctc | OuterKind::Nmpc if self.config.emulate_solve_delay => {
                        self.config.mpc.solve_delay_us
                    }
                    _ => 0,
                };
                if delay == 0 {
                    self.thrust_rates = cmd;
                } else {
                    // A command still waiting when the next is ready is late already: it flies now.
                    if let Some((_, late)) = self.pending.take() {
                        self.thrust_rates = late;
                    }
                    self.pending = Some((now + DurationUs(i64::from(delay)), cmd));
                }
            }
            Err(fault) => {
                self.drop_pending();
                self.fly_fallback(now, state, fault);
            }
        }
    }

    /// A failed outer step: counted, and flown by the geometric fallback, or, when that fails
    /// too, by the levelling hover command.
    fn fly_fallback(&mut self, now: TimeUs, state: &VehicleState, fault: ControlFault) {
        bump(&mut self.counters.outer_faults[fault_index(fault)]);
        bump(&mut self.counters.outer_fallbacks);
        let plan = plan_of(self.active, &self.onboard, &self.loaded);
        let reference = &self.reference;
        let fb = match (self.fallback.as_mut(), plan) {
            (Some(f), Some(plan)) => f.as_dyn_mut().update(state, reference, plan).ok(),
            _ => None,
        };
        self.thrust_rates = fb.unwrap_or_else(|| level_hover(&self.vehicle, state, now));
    }

    /// Drops every outer command still on its way: the one waiting for its emulated solve time,
    /// the job due to be taken, and the command of the job out.
    fn drop_pending(&mut self) {
        self.pending = None;
        self.job_due = None;
        self.outer.unwant();
    }

    fn run_inner(&mut self, now: TimeUs, state: &VehicleState) {
        if !self.supervisor.mode().is_armed() {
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
            on_ground: self.resting_on_ground(state),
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

    /// After a switch between samplers, the new one continues from the old one's progress.
    fn keep_progress(&mut self, was: ReferenceSampling) {
        let now = self.reference.time;
        let progress = self.reference.trajectory_time_s;
        match (was, self.outer.sampling()) {
            (ReferenceSampling::Time, ReferenceSampling::Spatial) => {
                self.spatial.resume(self.sampler.start(), progress)
            }
            (ReferenceSampling::Spatial, ReferenceSampling::Time) => {
                let lag_us = (progress.max(0.0) * 1e6) as u64;
                self.sampler.restart(TimeUs(now.0.saturating_sub(lag_us)));
            }
            _ => {}
        }
    }

    /// The outer loop's solver figures, for loops with a solver.
    pub fn outer_diagnostics(&self) -> Option<OuterDiagnostics> {
        self.outer.diagnostics()
    }
    /// The outer loop in use; `None` while it is out in a job ([`FlightStack::take_outer_job`]).
    pub fn outer(&self) -> Option<&OuterVariant> {
        self.outer.here()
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
    /// The latest IMU sample.
    pub fn last_imu(&self) -> &ImuSample {
        &self.imu
    }
    /// The latest rotor-speed feedback.
    pub fn rotor_feedback(&self) -> Option<&RotorFeedback> {
        self.rotor_feedback.as_ref()
    }
    /// The latest battery-monitor sample, if one has arrived.
    pub fn battery(&self) -> Option<&crate::types::BatterySample> {
        self.battery.as_ref()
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
        self.loaded.as_ref()
    }
    /// Which plan is being flown, and how far along it the reference is [s] with its duration [s].
    pub fn plan_progress(&self) -> (ActivePlan, f32, f32) {
        let duration = self.active_plan().map_or(0.0, |p| p.duration_s());
        (self.active, self.reference.trajectory_time_s.min(duration), duration)
    }
    /// True once the loaded trajectory has been flown to its end (until it is replaced or started
    /// again).
    pub fn trajectory_finished(&self) -> bool {
        self.loaded_finished
    }
    /// When the current mode was entered.
    pub fn mode_since(&self) -> TimeUs {
        self.supervisor.mode_since()
    }
    /// The stack's configuration.
    pub fn config(&self) -> &StackConfig {
        &self.config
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

/// The plan `active` names (a free function, so the sampler can be borrowed beside it).
fn plan_of<'a>(
    active: ActivePlan,
    onboard: &'a PiecewisePolynomial,
    loaded: &'a Option<PiecewisePolynomial>,
) -> Option<&'a PiecewisePolynomial> {
    match active {
        ActivePlan::None => None,
        ActivePlan::Onboard => Some(onboard),
        ActivePlan::Loaded => loaded.as_ref(),
    }
}

/// Fastest start a trajectory may have when it is started from the ground [m/s].
const START_AT_REST_MPS: f32 = 0.1;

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

    /// Armed on the ground at the origin, flying `traj` (which starts there).
    fn flying(traj: &PiecewisePolynomial) -> FlightStack {
        let mut s = stack();
        s.on_ground_truth(&at_rest(TimeUs(0), 0.0));
        s.load_trajectory(traj).unwrap();
        s.arm(TimeUs(0)).unwrap();
        s.start_trajectory(TimeUs(0)).unwrap();
        s
    }

    #[test]
    fn arming_checks_the_estimate_and_the_ground() {
        let mut s = stack();
        assert_eq!(s.arm(TimeUs(0)), Err(ArmRefusal::EstimatorNotReady));
        s.on_ground_truth(&at_rest(TimeUs(0), 1.0));
        assert_eq!(s.arm(TimeUs(0)), Err(ArmRefusal::NotOnGround));
        assert_eq!(s.arm(TimeUs(200_000)), Err(ArmRefusal::EstimateStale));
        s.on_ground_truth(&at_rest(TimeUs(0), 0.0));
        assert_eq!(s.arm(TimeUs(0)), Ok(()));
        assert_eq!(s.mode(), FlightMode::Idle);
        assert_eq!(s.arm(TimeUs(0)), Ok(()), "arming twice is not an error");
        assert_eq!(s.start_trajectory(TimeUs(0)), Err(CommandRefusal::NoTrajectory));
    }

    #[test]
    fn the_flown_trajectory_cannot_be_replaced_but_a_held_one_can() {
        let mut s = flying(&hold(Vec3::zeros(), 5.0));
        assert_eq!(s.load_trajectory(&hold(Vec3::zeros(), 1.0)), Err(LoadRefused::Flying));
        assert_eq!(s.trajectory().unwrap().duration_s(), 5.0, "the old one is intact");
        s.hold(TimeUs(1000)).unwrap();
        assert_eq!(s.load_trajectory(&hold(Vec3::zeros(), 1.0)), Ok(()));
    }

    #[test]
    fn on_the_ground_a_trajectory_must_start_at_the_vehicle() {
        let mut s = stack();
        s.on_ground_truth(&at_rest(TimeUs(0), 0.0));
        s.load_trajectory(&hold(Vec3::new(2.0, 0.0, 0.0), 5.0)).unwrap();
        s.arm(TimeUs(0)).unwrap();
        match s.start_trajectory(TimeUs(0)) {
            Err(CommandRefusal::StartTooFar { distance_m, .. }) => assert!((distance_m - 2.0).abs() < 1e-5),
            other => panic!("{other:?}"),
        }
        assert_eq!(s.mode(), FlightMode::Idle);
    }

    #[test]
    fn idle_on_the_ground_disarms_by_itself() {
        let mut s = stack();
        s.on_ground_truth(&at_rest(TimeUs(0), 0.0));
        s.arm(TimeUs(0)).unwrap();
        let idle_s = StackConfig::default().supervisor.idle_disarm_s;
        for k in 0..=(idle_s as u64 * 100) {
            let now = TimeUs(k * 10_000);
            s.on_ground_truth(&at_rest(now, 0.0));
            let c = s.tick(now);
            if k < idle_s as u64 * 100 {
                assert!(c.armed, "{k}");
            }
        }
        assert_eq!(s.mode(), FlightMode::Disarmed);
    }

    /// A whole flight on commands: the truth estimator is fed the reference itself, as if the
    /// vehicle tracked perfectly, so the mode logic is what is under test.
    #[test]
    fn takeoff_hold_trajectory_land_on_commands() {
        let mut s = stack();
        let mut now = TimeUs(0);
        let mut state = at_rest(now, 0.0);
        s.on_ground_truth(&state);
        s.arm(now).unwrap();
        assert_eq!(s.disarm(now, false), Ok(()), "on the ground a disarm needs no force");
        s.arm(now).unwrap();
        assert_eq!(
            s.hold(now),
            Err(CommandRefusal::WrongMode { mode: FlightMode::Idle, needs: "to be in the air" })
        );
        s.takeoff(now, Some(1.5)).unwrap();
        assert_eq!(s.takeoff(now, Some(1.5)), Ok(()), "a repeated takeoff changes nothing");
        let run = |s: &mut FlightStack, seconds: f32, now: &mut TimeUs, state: &mut VehicleState| {
            for _ in 0..(seconds * 1000.0) as u64 {
                *now = *now + DurationUs(1000);
                state.time = *now;
                s.on_ground_truth(state);
                s.tick(*now);
                state.position_m = s.reference().flat.position_m;
                state.velocity_mps = s.reference().flat.velocity_mps;
            }
        };
        run(&mut s, 6.0, &mut now, &mut state);
        assert_eq!(s.mode(), FlightMode::Hold, "the takeoff ends in a hold");
        assert!((state.position_m.z() - 1.5).abs() < 1e-3, "{:?}", state.position_m);
        assert_eq!(s.disarm(now, false), Err(CommandRefusal::InAir));

        // A trajectory elsewhere in the air: the vehicle flies to its start, flies it, then holds.
        let far = Vec3::new(2.0, 1.0, 2.0);
        s.load_trajectory(&hold(far, 1.0)).unwrap();
        s.start_trajectory(now).unwrap();
        assert_eq!(s.plan_progress().0, ActivePlan::Onboard, "transfer first");
        assert!(!s.trajectory_finished());
        run(&mut s, 8.0, &mut now, &mut state);
        assert_eq!(s.mode(), FlightMode::Hold, "a trajectory that ends in the air holds");
        assert!(s.trajectory_finished());
        assert!((state.position_m - far).norm() < 1e-3, "{:?}", state.position_m);

        s.land(now).unwrap();
        assert_eq!(s.mode(), FlightMode::Land);
        // 2 m at a peak of 0.5 m/s takes 7.5 s, then 1 s at rest and 0.3 s to confirm.
        run(&mut s, 10.0, &mut now, &mut state);
        assert_eq!(s.mode(), FlightMode::Disarmed, "landed and disarmed");
        assert_eq!(s.completed_flights(), 1);
        assert!(state.position_m.z().abs() < 1e-3);
    }

    #[test]
    fn kill_stops_the_motors_in_the_air() {
        let mut s = flying(&hold(Vec3::zeros(), 5.0));
        assert!(s.tick(TimeUs(1000)).armed);
        s.kill(TimeUs(2000));
        assert!(!s.tick(TimeUs(3000)).armed);
        assert_eq!(s.mode(), FlightMode::Disarmed);
    }

    #[test]
    fn loops_run_at_their_rates_and_hover_commands_weight() {
        let mut s = flying(&hold(Vec3::zeros(), 5.0));
        for k in 0..1000u64 {
            let now = TimeUs(k * 1000);
            s.on_ground_truth(&at_rest(now, 0.0));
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
        // A septic coefficient that overflows f32 a few seconds in.
        let mut seg = PolySegment::hold(Vec3::zeros(), 0.0, 10.0);
        seg.coeffs[0][7] = 3.0e38;
        let traj = PiecewisePolynomial::from_segments(&[seg]).unwrap();
        // The fence refuses it: it leaves any box.
        let mut s = stack();
        s.on_ground_truth(&at_rest(TimeUs(0), 0.0));
        s.load_trajectory(&traj).unwrap();
        assert_eq!(s.arm(TimeUs(0)), Err(ArmRefusal::TrajectoryOutsideFence));
        // Without the fence it flies, and the fallback catches the non-finite reference.
        let mut config = StackConfig::default();
        config.failsafe.fence.action = FailsafeAction::None;
        s.retune(&config).unwrap();
        s.arm(TimeUs(0)).unwrap();
        s.start_trajectory(TimeUs(0)).unwrap();
        let now = TimeUs(5_000_000);
        s.on_ground_truth(&at_rest(now, 0.0));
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
        let mut s = flying(&hold(Vec3::zeros(), 5.0));
        assert!(s.tick(TimeUs(50_000)).armed);
        let c = s.tick(TimeUs(150_000));
        assert!(!c.armed);
        assert_eq!(s.mode(), FlightMode::Disarmed);
        assert_eq!(s.counters().missing_estimate, 1);
    }

    #[test]
    fn a_plan_that_ends_on_the_ground_auto_disarms() {
        let mut s = flying(&hold(Vec3::zeros(), 0.5));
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

    /// An MPCTC stack over PID on the truth estimator, armed on the ground at the origin, flying a
    /// climb to 1 m.
    #[cfg(feature = "outer-mpctc")]
    fn mpc_flying(config: StackConfig) -> FlightStack {
        let sel =
            Selection { outer: OuterKind::Mpctc, inner: InnerKind::Pid, estimator: EstimatorKind::Truth };
        let mut s = FlightStack::new(VehicleParams::reference(), config, sel).unwrap();
        s.on_ground_truth(&at_rest(TimeUs(0), 0.0));
        s.arm(TimeUs(0)).unwrap();
        s.takeoff(TimeUs(0), Some(1.0)).unwrap();
        s
    }

    /// With the solve delay emulated, an MPC command reaches the inner loop only after the solve
    /// time; without, at once.
    #[cfg(feature = "outer-mpctc")]
    #[test]
    fn mpc_commands_wait_for_their_emulated_solve_time() {
        let mut config = StackConfig { emulate_solve_delay: true, ..StackConfig::default() };
        config.mpc.solve_delay_us = 3000;
        let mut s = mpc_flying(config);
        s.on_ground_truth(&at_rest(TimeUs(0), 0.0));
        s.tick(TimeUs(0));
        assert!(s.outer_diagnostics().is_some_and(|d| d.iterations == 1), "{:?}", s.outer_diagnostics());
        assert_eq!(s.thrust_rates().collective_thrust_n, 0.0, "held back");
        s.on_ground_truth(&at_rest(TimeUs(2000), 0.0));
        s.tick(TimeUs(2000));
        assert_eq!(s.thrust_rates().collective_thrust_n, 0.0, "still held back at 2 ms");
        s.on_ground_truth(&at_rest(TimeUs(3000), 0.0));
        s.tick(TimeUs(3000));
        assert!(s.thrust_rates().collective_thrust_n > 1.0, "{:?}", s.thrust_rates());

        let mut now = mpc_flying(StackConfig::default());
        now.on_ground_truth(&at_rest(TimeUs(0), 0.0));
        now.tick(TimeUs(0));
        assert!(now.thrust_rates().collective_thrust_n > 1.0, "{:?}", now.thrust_rates());
    }

    /// A non-finite solve latches the MPC's fault: the geometric fallback flies and is counted on
    /// every tick after, until the MPC is selected again.
    #[cfg(all(feature = "outer-mpctc", feature = "outer-geometric"))]
    #[test]
    fn a_failed_mpc_latches_the_geometric_fallback_until_selected_again() {
        let mut s = mpc_flying(StackConfig::default());
        let t = core::cell::Cell::new(0u64);
        let tick = |s: &mut FlightStack, z: f32| {
            let mut st = at_rest(TimeUs(t.get()), 0.0);
            st.position_m = Vec3::new(0.0, 0.0, z);
            s.on_ground_truth(&st);
            s.tick(TimeUs(t.get()));
            t.set(t.get() + 10_000);
        };
        tick(&mut s, 0.0);
        assert_eq!(s.counters().outer_fallbacks, 0);
        // A state so far off that the cost overflows f32: the solve is non-finite.
        tick(&mut s, 1e19);
        let after_fault = s.counters().outer_fallbacks;
        assert_eq!(after_fault, 1);
        assert!(s.thrust_rates().is_finite());
        // Back to a sane state: the fault stays latched, the fallback keeps flying.
        tick(&mut s, 0.2);
        tick(&mut s, 0.2);
        assert_eq!(s.counters().outer_fallbacks, after_fault + 2);
        // Selecting MPCTC again restarts it.
        s.select(OuterKind::Mpctc, InnerKind::Pid).unwrap();
        tick(&mut s, 0.2);
        assert_eq!(s.counters().outer_fallbacks, after_fault + 2);
        // So does re-arming after another latch.
        tick(&mut s, 1e19);
        tick(&mut s, 0.2);
        assert_eq!(s.counters().outer_fallbacks, after_fault + 4);
        let now = TimeUs(t.get());
        s.kill(now);
        s.on_ground_truth(&at_rest(now, 0.0));
        s.arm(now).unwrap();
        s.takeoff(now, Some(1.0)).unwrap();
        tick(&mut s, 0.0);
        tick(&mut s, 0.05);
        assert_eq!(s.counters().outer_fallbacks, after_fault + 4);
    }

    /// MPCTC samples the loaded trajectory spatially: a vehicle that lags its plan by 0.3 s is given
    /// the reference where it is, not where the clock is; geometric gets the clock's.
    #[cfg(all(feature = "outer-mpctc", feature = "outer-geometric"))]
    #[test]
    fn mpctc_flies_the_loaded_trajectory_on_the_spatial_sampler() {
        let mut seg = PolySegment::hold(Vec3::new(0.0, 0.0, 0.0), 0.0, 4.0);
        // x(t) = t²/2 for a while, then the rest of the segment (only the first second matters).
        seg.coeffs[0][2] = 0.5;
        let traj = PiecewisePolynomial::from_segments(&[seg]).unwrap();
        for (outer, expect_lag) in [(OuterKind::Mpctc, true), (OuterKind::Geometric, false)] {
            let sel = Selection { outer, inner: InnerKind::Pid, estimator: EstimatorKind::Truth };
            let mut s = FlightStack::new(VehicleParams::reference(), StackConfig::default(), sel).unwrap();
            s.on_ground_truth(&at_rest(TimeUs(0), 0.0));
            s.load_trajectory(&traj).unwrap();
            s.arm(TimeUs(0)).unwrap();
            s.start_trajectory(TimeUs(0)).unwrap();
            for k in 0..=100u64 {
                let t = k as f32 * 0.01;
                // The vehicle flies the plan 0.3 s late.
                let late = (t - 0.3).max(0.0);
                let mut st = at_rest(TimeUs(k * 10_000), 0.0);
                st.position_m = Vec3::new(0.5 * late * late, 0.0, 0.0);
                st.velocity_mps = Vec3::new(late, 0.0, 0.0);
                s.on_ground_truth(&st);
                s.tick(TimeUs(k * 10_000));
            }
            let progress = s.reference().trajectory_time_s;
            if expect_lag {
                assert!((progress - 0.7).abs() < 0.05, "{outer:?}: progress {progress}");
            } else {
                assert!((progress - 1.0).abs() < 0.02, "{outer:?}: progress {progress}");
            }
        }
    }
}
