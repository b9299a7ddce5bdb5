//! Outer and inner controller contracts.

use super::allocation::SpinUp;
use super::trajectory::Trajectory;
use crate::control::mpc::SolveStatus;
use crate::types::{
    ImuBias, ImuSample, Reference, RotorCommands, RotorFeedback, ThrustRates, VehicleState, Wrench,
};

/// Why a controller produced no command. The scheduler counts each and falls back to a safe variant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ControlFault {
    /// An input (state, reference or command) had a NaN or infinity.
    NonFiniteInput,
    /// The computed output had a NaN or infinity.
    NonFiniteOutput,
    /// An iterative solver failed to converge.
    Diverged,
    /// The computation did not finish within its budget.
    Overrun,
    /// The input is outside what the controller is valid for (a learned policy beyond the states
    /// it was trained on).
    OutOfEnvelope,
}

/// How an outer loop wants its reference sampled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReferenceSampling {
    /// By the clock ([`crate::sampling::TimeSampler`]).
    Time,
    /// By the nearest point of the path ([`crate::sampling::SpatialSampler`]).
    Spatial,
}

/// What a solver-based outer loop reports of its last update.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OuterDiagnostics {
    /// Solver iterations.
    pub iterations: u8,
    /// KKT residual.
    pub kkt: f32,
    /// Cost of the plan.
    pub cost: f32,
    /// How the solve ended.
    pub status: SolveStatus,
    /// The solve time the controller assumes (its configured delay) [µs].
    pub solve_time_us: u32,
}

/// Outer loop: state + reference → collective thrust and body rates.
pub trait OuterController {
    /// One control step. `reference` is the sampled point; `plan` is the trajectory it was sampled
    /// from, for controllers that look ahead along it.
    fn update(
        &mut self,
        state: &VehicleState,
        reference: &Reference,
        plan: &dyn Trajectory,
    ) -> Result<ThrustRates, ControlFault>;
    /// Forgets integrators and warm starts (on arming and on a controller switch).
    fn reset(&mut self);
    /// How the reference should be sampled.
    fn sampling(&self) -> ReferenceSampling {
        ReferenceSampling::Time
    }
    /// The last update's solver figures, for controllers with a solver.
    fn diagnostics(&self) -> Option<OuterDiagnostics> {
        None
    }
}

/// What the inner loop may read besides the estimate.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct InnerInputs {
    /// The newest IMU sample (raw gyro and specific force).
    pub imu: ImuSample,
    /// The estimator's IMU biases (zero when it estimates none): incremental laws measure with
    /// `imu − imu_bias`, the rate and specific force the estimate believes in.
    pub imu_bias: ImuBias,
    /// The newest rotor-speed feedback, if the ESCs report it.
    pub rotor_feedback: Option<RotorFeedback>,
    /// The rotor commands sent on the previous tick.
    pub last_commands: RotorCommands,
    /// True while the vehicle may rest on the floor (estimated height within the supervisor's
    /// landed altitude of it and speed below its landed speed): the floor's reaction then cancels
    /// torque and thrust, so incremental laws must not integrate against it.
    pub on_ground: bool,
}

/// What the inner loop asks of the allocation.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct InnerOutput {
    /// Collective thrust and body torque to produce.
    pub wrench: Wrench,
    /// The rotors' spin-up yaw torque, for inner loops that model it (INDI's G2); `None` otherwise.
    pub spin_up: Option<SpinUp>,
}

impl InnerOutput {
    /// An output without a spin-up model.
    pub fn wrench(wrench: Wrench) -> Self {
        Self { wrench, spin_up: None }
    }
}

/// Inner loop: thrust-and-rates command → body wrench.
pub trait InnerController {
    /// One control step of length `dt_s`.
    fn update(
        &mut self,
        command: &ThrustRates,
        state: &VehicleState,
        inputs: &InnerInputs,
        dt_s: f32,
    ) -> Result<InnerOutput, ControlFault>;
    /// Forgets integrators and filter states.
    fn reset(&mut self);
}
