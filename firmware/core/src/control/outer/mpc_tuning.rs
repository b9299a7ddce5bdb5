//! Tuning of the MPC outer loops (always compiled: the stack's configuration carries it, whichever
//! outer loops are built in). Every field is a run-time parameter (`MPC_*`), applied between solves.

use crate::control::mpc::TrackingWeights;

/// The time one N = 20 MPCTC solve takes on the board [µs]: the instructions `cyb-m7-count` counts
/// under QEMU for it (834 k, `tools/m7-baseline.json`) at the STM32H743's 480 MHz, one instruction
/// per cycle. A test in `tools/` keeps it within 10 % of the baseline.
pub const M7_SOLVE_US: u32 = 1740;

/// Tuning shared by MPCTC and the rigid-body NMPC.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MpcTuning {
    /// Cost weights (the NMPC's quadratic cost uses `contour` in every direction and ignores `lag`).
    pub weights: TrackingWeights,
    /// Stages, `1 ..= MAX_HORIZON`.
    pub horizon: usize,
    /// Gauss–Newton iterations per solve (1: real-time iteration).
    pub iterations: u8,
    /// Initial regularisation of the backward sweep.
    pub regularization: f32,
    /// Weight of the cubic input-bound penalty.
    pub bound_penalty: f32,
    /// Predict with the rotor and body drag.
    pub drag: bool,
    /// Consecutive failed solves after which the geometric fallback takes over (until the
    /// controller is selected again or the vehicle re-arms).
    pub failure_limit: u8,
    /// The time a solve takes on the board [µs]: the initial state is predicted over it with the
    /// command in force, and in SITL the command takes effect only after it.
    pub solve_delay_us: u32,
    /// Scale of the collective's motor-lag lead (1 = the vehicle's motor time constant): the
    /// command leads the plan's thrust by `c τ_m` along its slope, as the geometric controller's.
    pub thrust_lag_compensation: f32,
    /// Where in the plan the command is read, in stages from `u₀` (linearly between stage inputs):
    /// each planned input holds for a whole stage, so it is the *average* the stage needs, about the
    /// value at the stage's middle; the inner loop gets a new command every outer tick, so the value
    /// due now is about half a stage before it (`−0.5`).
    pub command_phase: f32,
    /// Upper thrust bound, as a fraction of the vehicle's full collective thrust (the lower bound
    /// is the rotors' idle thrust).
    pub thrust_fraction: f32,
    /// Body-rate bounds, as a fraction of the vehicle's body-rate limits.
    pub rate_fraction: f32,
    /// Where the cubic bound penalty starts, as a fraction of each input's range inside its bounds
    /// ([`crate::control::mpc::SolverSettings::penalty_margin`]).
    pub penalty_margin: f32,
}

impl Default for MpcTuning {
    fn default() -> Self {
        Self {
            weights: TrackingWeights::default(),
            horizon: 20,
            iterations: 1,
            regularization: 1e-6,
            bound_penalty: 1000.0,
            drag: true,
            failure_limit: 3,
            solve_delay_us: M7_SOLVE_US,
            thrust_lag_compensation: 1.0,
            command_phase: -0.5,
            thrust_fraction: 1.0,
            rate_fraction: 1.0,
            penalty_margin: 0.05,
        }
    }
}
