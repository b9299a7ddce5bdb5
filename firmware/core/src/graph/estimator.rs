//! The estimator contract.

use crate::types::{BaroSample, ImuBias, ImuSample, MagSample, Odometry, VehicleState};

/// What happened to one measurement. Every update returns one; the scheduler counts them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum UpdateOutcome {
    /// Fused into the estimate.
    Applied,
    /// Refused by the innovation gate; `nis` is its normalised innovation squared.
    Rejected {
        /// Normalised innovation squared of the refused measurement.
        nis: f32,
    },
    /// The filter is not initialised yet, so the measurement was not used.
    NotInitialised,
    /// The innovation covariance was singular or non-finite.
    Singular,
    /// This estimator does not use this kind of measurement.
    Ignored,
}

/// How well the estimator knows where the vehicle is (what the position failsafes watch).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionHealth {
    /// Age of the last fused position fix [s], `None` before the first.
    pub fix_age_s: Option<f32>,
    /// Position σ, `sqrt(tr(P_pp)/3)` [m] (infinite without an estimate).
    pub std_m: f32,
}

/// A state estimator: sensor samples in, [`VehicleState`] out.
pub trait Estimator {
    /// An IMU sample (the propagation input).
    fn on_imu(&mut self, imu: &ImuSample) -> UpdateOutcome;
    /// An external position fix (MoCap or GNSS).
    fn on_odometry(&mut self, odometry: &Odometry) -> UpdateOutcome;
    /// A barometer sample.
    fn on_baro(&mut self, baro: &BaroSample) -> UpdateOutcome;
    /// A magnetometer sample.
    fn on_mag(&mut self, mag: &MagSample) -> UpdateOutcome;
    /// The simulator's true state. Only the diagnostic `truth` estimator uses it; the default ignores it.
    fn on_ground_truth(&mut self, _truth: &VehicleState) -> UpdateOutcome {
        UpdateOutcome::Ignored
    }
    /// The simulated IMU's true biases, for the diagnostic `truth` estimator to report as its
    /// [`Estimator::imu_bias`]; the default ignores them.
    fn on_ground_truth_imu_bias(&mut self, _bias: &ImuBias) -> UpdateOutcome {
        UpdateOutcome::Ignored
    }
    /// The current estimate, or `None` before initialisation.
    fn state(&self) -> Option<VehicleState>;
    /// The IMU biases the estimate was corrected with, or `None` when this estimator does not
    /// estimate them (the default) or has no estimate yet.
    fn imu_bias(&self) -> Option<ImuBias> {
        None
    }
    /// True when the estimate is good enough to fly on.
    fn healthy(&self) -> bool {
        self.state().is_some()
    }
    /// The position fix age and σ. The default, for estimators that are handed the true state,
    /// is a fix as fresh as the state and no uncertainty.
    fn position_health(&self) -> PositionHealth {
        match self.state() {
            Some(_) => PositionHealth { fix_age_s: Some(0.0), std_m: 0.0 },
            None => PositionHealth { fix_age_s: None, std_m: f32::INFINITY },
        }
    }
}
