//! The `truth` estimator: a diagnostic pass-through of the simulator's true state.
//!
//! It exists so that control can be developed and judged apart from estimation. It ignores every
//! sensor and reports the last ground-truth sample it was given, and the simulated IMU's true
//! biases as its [`Estimator::imu_bias`] (so bias-corrected inner loops see what they would on a
//! perfect estimate). It never runs on a board (nothing there calls [`Estimator::on_ground_truth`]),
//! so it simply stays uninitialised.

use crate::graph::{Estimator, UpdateOutcome};
use crate::types::{BaroSample, ImuBias, ImuSample, MagSample, Odometry, VehicleState};

/// Pass-through of the true state (module docs).
#[derive(Clone, Copy, Debug, Default)]
pub struct TruthEstimator {
    state: Option<VehicleState>,
    imu_bias: Option<ImuBias>,
}

impl TruthEstimator {
    /// An estimator that has seen no truth yet.
    pub fn new() -> Self {
        Self::default()
    }
}

impl Estimator for TruthEstimator {
    fn on_imu(&mut self, _imu: &ImuSample) -> UpdateOutcome {
        UpdateOutcome::Ignored
    }
    fn on_odometry(&mut self, _odometry: &Odometry) -> UpdateOutcome {
        UpdateOutcome::Ignored
    }
    fn on_baro(&mut self, _baro: &BaroSample) -> UpdateOutcome {
        UpdateOutcome::Ignored
    }
    fn on_mag(&mut self, _mag: &MagSample) -> UpdateOutcome {
        UpdateOutcome::Ignored
    }
    fn on_ground_truth(&mut self, truth: &VehicleState) -> UpdateOutcome {
        if truth.is_finite() {
            self.state = Some(*truth);
            UpdateOutcome::Applied
        } else {
            UpdateOutcome::Singular
        }
    }
    fn on_ground_truth_imu_bias(&mut self, bias: &ImuBias) -> UpdateOutcome {
        if bias.gyro_radps.is_finite() && bias.accel_mps2.is_finite() {
            self.imu_bias = Some(*bias);
            UpdateOutcome::Applied
        } else {
            UpdateOutcome::Singular
        }
    }
    fn state(&self) -> Option<VehicleState> {
        self.state
    }
    fn imu_bias(&self) -> Option<ImuBias> {
        self.state.and(self.imu_bias)
    }
}
