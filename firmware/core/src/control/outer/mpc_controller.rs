//! The MPC outer loops: MPCTC (contour cost on a spatially sampled reference) and the rigid-body
//! NMPC (quadratic cost on a time-sampled one), one controller with two costs.
//!
//! Each update:
//! 1. builds the stage references from the plan at `τ_k = τ₀ + t_d + k·dt` through the flatness map
//!    (`q_r`, and `u_r = (m‖f‖, ω_r)`), `τ₀` the sampler's progress and `t_d` the solve delay;
//! 2. warm-starts from the previous plan shifted by the time since it was made (cold: the
//!    references' feed-forward);
//! 3. predicts the initial state over the solve delay with the command in force, and solves;
//! 4. commands the plan read half a stage before `u₀` ([`MpcTuning::command_phase`]: `u₀` is a
//!    stage average, so the value due now is extrapolated back along `u₁ − u₀`), with the thrust led
//!    by `c τ_m` along the plan's slope and the plan's rate change `(ω₁ − ω₀)/dt` as
//!    angular-acceleration feed-forward.
//!
//! A failed solve flies the shifted previous plan. [`MpcTuning::failure_limit`] consecutive failures,
//! a non-finite solve or a non-finite command latch a fault: every later update returns it (the stack
//! then flies its geometric fallback and the endpoint reports it) until [`OuterController::reset`]
//! (re-arming, or selecting the controller again).

use super::mpc_tuning::{MPC_DT_S, MpcTuning};
use crate::control::flatness::flat_to_attitude;
use crate::control::mpc::layout::{attitude_wxyz, pack_state, unpack_input};
use crate::control::mpc::{
    InputVec, MAX_HORIZON, PositionCost, QuadrotorModel, Rk4Quadrotor, SolveReport, SolveStatus, Solver,
    StageReference, StateVec, TrackingCost,
};
use crate::frames::{Attitude, Body, Vec3};
use crate::graph::{ControlFault, OuterController, OuterDiagnostics, ReferenceSampling, Trajectory};
use crate::time::TimeUs;
use crate::types::{FlatOutput, Reference, ThrustRates, VehicleState};
use crate::vehicle::{GRAVITY_MPS2, VehicleParams};

/// One solve's problem as it was posed: what a benchmark needs to pose it again.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MpcProblem {
    /// The initial state (after the delay prediction).
    pub x0: StateVec,
    /// Stages solved.
    pub horizon: usize,
    /// The references of stages `0 ..= horizon`.
    pub references: [StageReference; MAX_HORIZON + 1],
    /// The warm start the solve began from.
    pub warm_inputs: [InputVec; MAX_HORIZON],
    /// Solves so far (this one included).
    pub solves: u32,
}

/// The MPC outer loop.
#[derive(Clone, Debug)]
pub struct MpcController {
    vehicle: VehicleParams,
    tuning: MpcTuning,
    solver: Solver<MAX_HORIZON>,
    cost: TrackingCost<MAX_HORIZON>,
    dynamics: Rk4Quadrotor,
    last_solve: Option<TimeUs>,
    last_command: InputVec,
    failures: u8,
    latched: Option<ControlFault>,
    report: SolveReport,
    problem: MpcProblem,
}

impl MpcController {
    /// A controller for `vehicle` with the position cost `mode` (contour for MPCTC, quadratic for
    /// the NMPC); `Err` names the refused tuning field.
    pub fn new(vehicle: VehicleParams, tuning: MpcTuning, mode: PositionCost) -> Result<Self, &'static str> {
        let settings = tuning.solver_settings(&vehicle)?;
        let solver = Solver::new(settings).map_err(|e| e.field)?;
        Ok(Self {
            vehicle,
            tuning,
            solver,
            cost: TrackingCost::new(mode, tuning.weights),
            dynamics: Rk4Quadrotor {
                model: QuadrotorModel::of_vehicle(&vehicle, tuning.drag),
                dt_s: MPC_DT_S,
            },
            last_solve: None,
            last_command: InputVec::new(vehicle.weight_n(), 0.0, 0.0, 0.0),
            failures: 0,
            latched: None,
            report: SolveReport::default(),
            problem: MpcProblem {
                x0: StateVec::zeros(),
                horizon: tuning.horizon,
                references: [StageReference::default(); MAX_HORIZON + 1],
                warm_inputs: [InputVec::zeros(); MAX_HORIZON],
                solves: 0,
            },
        })
    }

    /// The tuning in force.
    pub fn tuning(&self) -> &MpcTuning {
        &self.tuning
    }

    /// Applies `tuning` before the next solve, keeping the warm start; `Err` names the refused field
    /// and nothing changes.
    pub fn set_tuning(&mut self, tuning: MpcTuning) -> Result<(), &'static str> {
        let settings = tuning.solver_settings(&self.vehicle)?;
        self.solver.set_settings(settings).map_err(|e| e.field)?;
        self.cost.set_weights(tuning.weights);
        self.dynamics.model = QuadrotorModel::of_vehicle(&self.vehicle, tuning.drag);
        self.tuning = tuning;
        Ok(())
    }

    /// The last solve's report.
    pub fn report(&self) -> &SolveReport {
        &self.report
    }
    /// The solver (its plan, for telemetry and the benchmarks).
    pub fn solver(&self) -> &Solver<MAX_HORIZON> {
        &self.solver
    }
    /// The cost with the last references.
    pub fn cost(&self) -> &TrackingCost<MAX_HORIZON> {
        &self.cost
    }
    /// The last solve's problem.
    pub fn problem(&self) -> &MpcProblem {
        &self.problem
    }
    /// The model the solver predicts with.
    pub fn dynamics(&self) -> &Rk4Quadrotor {
        &self.dynamics
    }
    /// The fault latched, if the controller has given up.
    pub fn latched_fault(&self) -> Option<ControlFault> {
        self.latched
    }

    fn stage_reference(&self, flat: &FlatOutput) -> StageReference {
        let m = self.vehicle.mass_kg;
        let (attitude, input) = match flat_to_attitude(flat) {
            Some(s) => (
                s.attitude,
                InputVec::new(
                    m * s.thrust_accel_mps2,
                    s.body_rate_radps.x(),
                    s.body_rate_radps.y(),
                    s.body_rate_radps.z(),
                ),
            ),
            // Free fall or a horizontal thrust axis along the heading: level at the heading, weight.
            None => (
                Attitude::from_euler_rad(0.0, 0.0, flat.yaw_rad),
                InputVec::new(m * GRAVITY_MPS2, 0.0, 0.0, 0.0),
            ),
        };
        StageReference {
            position_m: flat.position_m.into_raw(),
            velocity_mps: flat.velocity_mps.into_raw(),
            attitude_wxyz: attitude_wxyz(&attitude),
            input,
        }
    }

    fn latch(&mut self, fault: ControlFault) -> Result<ThrustRates, ControlFault> {
        self.latched = Some(fault);
        Err(fault)
    }
}

impl OuterController for MpcController {
    fn update(
        &mut self,
        state: &VehicleState,
        reference: &Reference,
        plan: &dyn Trajectory,
    ) -> Result<ThrustRates, ControlFault> {
        if let Some(fault) = self.latched {
            return Err(fault);
        }
        if !state.is_finite() || !reference.is_finite() {
            return Err(ControlFault::NonFiniteInput);
        }
        let now = reference.time;
        let h = self.solver.settings().horizon;
        let delay_s = self.tuning.solve_delay_us as f32 * 1e-6;
        let tau0 = reference.trajectory_time_s + delay_s;
        let mut refs = [StageReference::default(); MAX_HORIZON + 1];
        for (k, r) in refs.iter_mut().enumerate().take(h + 1) {
            *r = self.stage_reference(&plan.evaluate(tau0 + k as f32 * MPC_DT_S));
        }
        let stage = |k: usize| refs[k.min(h)];
        self.cost.set_references(h, stage);
        let tail = stage(h.saturating_sub(1)).input;
        match self.last_solve {
            Some(t) if now.secs_since(t) < h as f32 * MPC_DT_S => {
                self.solver.shift(now.secs_since(t) / MPC_DT_S, &tail);
            }
            _ => self.solver.set_inputs(|k| stage(k).input),
        }
        self.last_solve = Some(now);

        let mut x0 = pack_state(state);
        if delay_s > 0.0 {
            x0 = self.dynamics.step_for(&x0, &self.last_command, delay_s);
        }
        self.problem = MpcProblem {
            x0,
            horizon: h,
            references: refs,
            warm_inputs: self.solver.solution().u,
            solves: self.problem.solves.wrapping_add(1),
        };
        self.report = self.solver.solve(&x0, &self.dynamics, &self.cost);
        if self.report.status.is_usable() {
            self.failures = 0;
        } else {
            self.failures = self.failures.saturating_add(1);
            if self.report.status == SolveStatus::NonFinite {
                return self.latch(ControlFault::NonFiniteOutput);
            }
            if self.failures >= self.tuning.failure_limit {
                return self.latch(ControlFault::Diverged);
            }
        }
        let plan_u = self.solver.solution();
        let (u0, u1) = (*plan_u.input(0), *plan_u.input(1));
        let bounds = &self.solver.settings().bounds;
        let lead = self.tuning.thrust_lag_compensation * self.vehicle.motor.time_constant_s / MPC_DT_S;
        let mut command = u0 + (u1 - u0) * self.tuning.command_phase;
        command[0] += lead * (u1[0] - u0[0]);
        let command = bounds.clamp(&command);
        if !command.iter().all(|v| v.is_finite()) {
            return self.latch(ControlFault::NonFiniteOutput);
        }
        // What flies until the next command: the delay prediction integrates this.
        self.last_command = command;
        let (thrust, rate) = unpack_input(&command);
        let (_, rate0) = unpack_input(&u0);
        let (_, rate1) = unpack_input(&u1);
        let ff = self.tuning.accel_feedforward / MPC_DT_S;
        let accel: Vec3<Body> = if h > 1 { (rate1 - rate0) * ff } else { Vec3::zeros() };
        Ok(ThrustRates {
            time: now,
            collective_thrust_n: thrust,
            body_rate_radps: rate,
            body_accel_radps2: accel,
        })
    }

    fn reset(&mut self) {
        self.last_solve = None;
        self.failures = 0;
        self.latched = None;
        self.last_command = InputVec::new(self.vehicle.weight_n(), 0.0, 0.0, 0.0);
    }

    fn sampling(&self) -> ReferenceSampling {
        match self.cost.mode() {
            PositionCost::Contour => ReferenceSampling::Spatial,
            PositionCost::Quadratic => ReferenceSampling::Time,
        }
    }

    fn diagnostics(&self) -> Option<OuterDiagnostics> {
        Some(OuterDiagnostics {
            iterations: self.report.iterations,
            kkt: self.report.kkt,
            cost: self.report.cost,
            status: self.report.status,
            solve_time_us: self.tuning.solve_delay_us,
        })
    }
}
