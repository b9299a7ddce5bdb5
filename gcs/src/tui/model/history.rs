//! The bounded histories behind the plots, each sized for ten minutes at the vehicle's default
//! stream rate (`docs/protocol.md`). A faster stream shortens what is kept, never grows memory.

use super::ring::Ring;
use super::samples::{
    CommandSample, ControllerSample, EstimatorSample, PositionSample, ProgressSample, ReferenceSample,
    RpmSample,
};

/// Seconds of history kept at the default rates.
pub const HISTORY_S: usize = 600;
/// LOCAL_POSITION_NED at 30 Hz.
pub const POSITION_CAPACITY: usize = 30 * HISTORY_S;
/// POSITION_TARGET_LOCAL_NED at 30 Hz (only while a plan is flown).
pub const REFERENCE_CAPACITY: usize = 30 * HISTORY_S;
/// CYB_CONTROLLER_STATUS at 20 Hz.
pub const CONTROLLER_CAPACITY: usize = 20 * HISTORY_S;
/// CYB_ESTIMATOR_STATUS at 5 Hz.
pub const ESTIMATOR_CAPACITY: usize = 5 * HISTORY_S;
/// ACTUATOR_OUTPUT_STATUS and ESC_STATUS at 10 Hz.
pub const MOTOR_CAPACITY: usize = 10 * HISTORY_S;
/// CYB_TRAJECTORY_PROGRESS at 5 Hz.
pub const PROGRESS_CAPACITY: usize = 5 * HISTORY_S;

/// Every history (module docs).
#[derive(Clone, Debug)]
pub struct History {
    /// The estimate.
    pub position: Ring<PositionSample>,
    /// The reference flown.
    pub reference: Ring<ReferenceSample>,
    /// Tracking error and solve time.
    pub controller: Ring<ControllerSample>,
    /// The estimator's 1σ, biases, health and rejections.
    pub estimator: Ring<EstimatorSample>,
    /// Rotor commands.
    pub commands: Ring<CommandSample>,
    /// Rotor speeds.
    pub rpm: Ring<RpmSample>,
    /// Trajectory progress.
    pub progress: Ring<ProgressSample>,
}

impl Default for History {
    fn default() -> Self {
        Self {
            position: Ring::with_capacity(POSITION_CAPACITY),
            reference: Ring::with_capacity(REFERENCE_CAPACITY),
            controller: Ring::with_capacity(CONTROLLER_CAPACITY),
            estimator: Ring::with_capacity(ESTIMATOR_CAPACITY),
            commands: Ring::with_capacity(MOTOR_CAPACITY),
            rpm: Ring::with_capacity(MOTOR_CAPACITY),
            progress: Ring::with_capacity(PROGRESS_CAPACITY),
        }
    }
}

impl History {
    /// Forgets the paths (estimate and reference), keeping everything else.
    pub fn clear_paths(&mut self) {
        self.position.clear();
        self.reference.clear();
    }
}
