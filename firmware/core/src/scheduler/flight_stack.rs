//! [`FlightStack`]: the whole flight graph behind one set of callbacks and one `tick`.

use super::counters::{StackCounters, fault_index};
use crate::allocation::{AllocationError, QuadXAllocation};
use crate::frames::Vec3;
use crate::graph::{Allocation, InnerInputs, Sampler, Trajectory};
use crate::sampling::TimeSampler;
use crate::supervisor::{ArmRefusal, FlightMode, Supervisor, SupervisorConfig};
use crate::time::{DurationUs, TimeUs};
use crate::trajectory::PiecewisePolynomial;
use crate::types::{
    BaroSample, ImuSample, MagSample, Odometry, Reference, RotorCommands, RotorFeedback, ThrustRates,
    VehicleState, Wrench,
};
use crate::variants::{
    EstimatorKind, EstimatorVariant, InnerKind, InnerVariant, OuterKind, OuterVariant, SelectError,
};
use crate::vehicle::VehicleParams;

/// Loop rates and supervisor thresholds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StackConfig {
    /// Outer-loop rate [Hz].
    pub outer_rate_hz: f32,
    /// Inner-loop rate [Hz].
    pub inner_rate_hz: f32,
    /// Supervisor thresholds.
    pub supervisor: SupervisorConfig,
}

impl Default for StackConfig {
    fn default() -> Self {
        Self { outer_rate_hz: 250.0, inner_rate_hz: 1000.0, supervisor: SupervisorConfig::default() }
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
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StackError {
    /// A selected implementation is not compiled in.
    NotCompiled(&'static str),
    /// The allocation does not fit the vehicle.
    Allocation(AllocationError),
}

impl core::fmt::Display for StackError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            StackError::NotCompiled(n) => write!(f, "'{n}' is not compiled into this build"),
            StackError::Allocation(e) => write!(f, "allocation: {e}"),
        }
    }
}

impl From<SelectError> for StackError {
    fn from(_: SelectError) -> Self {
        StackError::NotCompiled("?")
    }
}

/// Why a trajectory was not loaded.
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
    allocation: QuadXAllocation,
    sampler: TimeSampler,
    trajectory: Option<PiecewisePolynomial>,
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
        let outer = OuterVariant::new(selection.outer, &vehicle)
            .ok_or(StackError::NotCompiled(selection.outer.name()))?;
        let inner = InnerVariant::new(selection.inner, &vehicle)
            .ok_or(StackError::NotCompiled(selection.inner.name()))?;
        let estimator = EstimatorVariant::new(selection.estimator, &vehicle)
            .ok_or(StackError::NotCompiled(selection.estimator.name()))?;
        let allocation = QuadXAllocation::new(&vehicle).map_err(StackError::Allocation)?;
        // The geometric controller is the safe fallback whenever it is compiled in.
        let fallback = OuterVariant::new(OuterKind::Geometric, &vehicle);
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

    /// Runs every loop whose deadline is due at `now` and returns the rotor commands to apply.
    pub fn tick(&mut self, now: TimeUs) -> RotorCommands {
        if self.supervisor.mode() != FlightMode::Flying {
            self.commands = RotorCommands::disarmed(now);
            return self.commands;
        }
        let Some(state) = self.estimator.as_dyn().state() else {
            self.counters.missing_estimate += 1;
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
        self.counters.outer_ticks += 1;

        let done = self.reference.trajectory_time_s >= traj.duration_s();
        let end = traj.evaluate(traj.duration_s());
        let on_ground = end.position_m.z() <= self.config.supervisor.landed_altitude_m;
        let height = state.position_m.z() - end.position_m.z();
        if self.supervisor.observe(now, done, on_ground, height, state.velocity_mps.norm()) {
            self.commands = RotorCommands::disarmed(now);
            return;
        }

        match self.outer.as_dyn_mut().update(state, &self.reference) {
            Ok(cmd) => self.thrust_rates = cmd,
            Err(fault) => {
                self.counters.outer_faults[fault_index(fault)] += 1;
                self.counters.outer_fallbacks += 1;
                let fb =
                    self.fallback.as_mut().and_then(|f| f.as_dyn_mut().update(state, &self.reference).ok());
                self.thrust_rates = fb.unwrap_or(ThrustRates {
                    time: now,
                    collective_thrust_n: self.vehicle.weight_n(),
                    body_rate_radps: Vec3::zeros(),
                    body_accel_radps2: Vec3::zeros(),
                });
            }
        }
    }

    fn run_inner(&mut self, now: TimeUs, state: &VehicleState) {
        if self.supervisor.mode() != FlightMode::Flying {
            return;
        }
        let dt = self.last_inner.map_or(self.inner_period.as_secs_f32(), |t| now.secs_since(t));
        self.last_inner = Some(now);
        self.counters.inner_ticks += 1;
        let inputs =
            InnerInputs { imu: self.imu, rotor_feedback: self.rotor_feedback, last_commands: self.commands };
        self.wrench = match self.inner.as_dyn_mut().update(&self.thrust_rates, state, &inputs, dt) {
            Ok(w) => w,
            Err(fault) => {
                self.counters.inner_faults[fault_index(fault)] += 1;
                self.counters.inner_fallbacks += 1;
                Wrench { time: now, collective_thrust_n: self.vehicle.weight_n(), torque_nm: Vec3::zeros() }
            }
        };
        let allocated = self.allocation.allocate(&self.wrench);
        if allocated.saturated {
            self.counters.saturated_allocations += 1;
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

/// The next deadline after `deadline`; when the host fell behind by more than a period, the schedule
/// restarts from `now` instead of running a burst of late steps.
fn advance(deadline: TimeUs, period: DurationUs, now: TimeUs) -> TimeUs {
    let next = deadline + period;
    if next <= now { now + period } else { next }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn late_host_does_not_burst() {
        assert_eq!(advance(TimeUs(0), DurationUs(1000), TimeUs(500)), TimeUs(1000));
        assert_eq!(advance(TimeUs(0), DurationUs(1000), TimeUs(5000)), TimeUs(6000));
    }
}
