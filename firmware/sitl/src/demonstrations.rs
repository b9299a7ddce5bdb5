//! Demonstrations for the learned outer controller: at every outer-loop step of the mission
//! trajectory, the policy's input (its features of the estimate against the plan) and what the
//! flying controller commanded, the label a behaviour-cloned policy learns (docs/nn.md).
//!
//! Two labellers:
//! - the flying controller itself (behaviour cloning: the expert flies). A step counts only when it
//!   produced the command: steps served by the fallback, and the commands of a landing or a hold,
//!   are not the expert's and are skipped;
//! - an expert MPCTC riding along (DAgger: the learned policy flies and the expert says what it
//!   would have commanded in each state the policy reached). It sees the same estimate, the same
//!   sampled reference and the same plan as the flying controller, so its label is for exactly the
//!   policy's input.

use cyb_core::control::mpc::PositionCost;
use cyb_core::control::outer::nn::features::{FEATURES, OUTPUTS, features};
use cyb_core::control::outer::{GeometricController, MpcController, MpcTuning};
use cyb_core::graph::OuterController;
use cyb_core::scheduler::{ActivePlan, FlightStack};
use cyb_core::supervisor::FlightMode;
use cyb_core::vehicle::VehicleParams;

/// One outer-loop step of the expert.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Demonstration {
    /// Sim time of the step [s].
    pub time_s: f64,
    /// The policy's input ([`cyb_core::control::outer::nn::features`]).
    pub features: [f32; FEATURES],
    /// What the controller commanded: `[T/m, ω_x, ω_y, ω_z]` (m/s², rad/s).
    pub label: [f32; OUTPUTS],
    /// What the geometric controller (the stack's gains) commands for the same state and
    /// reference, in the same units: a residual policy learns `label − prior`.
    pub prior: [f32; OUTPUTS],
}

/// Watches the stack tick by tick and takes a [`Demonstration`] after each outer step.
#[derive(Clone, Debug, Default)]
pub struct DemonstrationRecorder {
    outer_ticks: u32,
    fallbacks: u32,
    expert: Option<Box<MpcController>>,
    prior: Option<GeometricController>,
}

impl DemonstrationRecorder {
    /// A recorder whose labels come from an MPCTC with `tuning` riding along (its solve delay is
    /// taken as zero: the label is the command for the state as it is). `Err` names the refused
    /// tuning field.
    pub fn with_expert(vehicle: VehicleParams, tuning: MpcTuning) -> Result<Self, &'static str> {
        let tuning = MpcTuning { solve_delay_us: 0, ..tuning };
        let expert = MpcController::new(vehicle, tuning, PositionCost::Contour)?;
        Ok(Self { expert: Some(Box::new(expert)), ..Self::default() })
    }

    /// The step the stack just ran, if it ran an outer step of the loaded trajectory with its own
    /// controller. The stack must fly without the emulated solve delay, so that the command in force
    /// after the tick is the one this step computed.
    pub fn observe(&mut self, stack: &FlightStack) -> Option<Demonstration> {
        let c = stack.counters();
        let stepped = c.outer_ticks != self.outer_ticks;
        let fell_back = c.outer_fallbacks != self.fallbacks;
        self.outer_ticks = c.outer_ticks;
        self.fallbacks = c.outer_fallbacks;
        let flying_it =
            stack.mode() == FlightMode::Trajectory && stack.plan_progress().0 == ActivePlan::Loaded;
        // An expert labels every step, the fallback's too (those states are the policy's to learn).
        if !stepped || !flying_it || (fell_back && self.expert.is_none()) {
            return None;
        }
        let state = stack.state()?;
        let plan = stack.trajectory()?;
        let reference = stack.reference();
        let cmd = match self.expert.as_mut() {
            Some(expert) => expert.update(&state, reference, plan).ok()?,
            None => *stack.thrust_rates(),
        };
        let vehicle = *stack.vehicle();
        let prior =
            self.prior.get_or_insert_with(|| GeometricController::new(vehicle, stack.geometric_gains()));
        let base = prior.update(&state, reference, plan).ok()?;
        let as_row = |c: &cyb_core::types::ThrustRates| {
            let rate = c.body_rate_radps.raw();
            [c.collective_thrust_n / vehicle.mass_kg, rate.x, rate.y, rate.z]
        };
        Some(Demonstration {
            time_s: reference.time.as_secs_f64(),
            features: features(&state, reference, plan),
            label: as_row(&cmd),
            prior: as_row(&base),
        })
    }
}
