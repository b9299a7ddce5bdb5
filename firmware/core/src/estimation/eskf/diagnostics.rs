//! Telemetry-ready diagnostics: outcome counters per source, health flags, state accessors.

use super::Eskf;
use super::nominal::{ERROR_STATE_DIM, IDX_POSITION, Matrix15};
use super::update::UpdateFailure;
use crate::frames::{Attitude, Body, Vec3, World};
use crate::graph::UpdateOutcome;

/// What became of one measurement, in more detail than [`UpdateOutcome`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fate {
    /// Fused; `nis` is `None` for a sample that only set the baro offset or initialised the filter.
    Applied {
        /// NIS of the fused innovation.
        nis: Option<f32>,
    },
    /// Refused by the gate.
    Rejected {
        /// NIS of the refused innovation.
        nis: f32,
    },
    /// `S` singular or the update not finite.
    Singular,
    /// The measurement was non-finite (reported as `Rejected { nis: ∞ }`).
    NonFinite,
    /// Older than the history (reported as `Ignored`).
    TooOld,
    /// Before initialisation.
    NotInitialised,
    /// The measurement model does not hold in the current state (reported as `Ignored`).
    OutOfEnvelope,
}

impl Fate {
    /// The trait-level outcome.
    pub fn outcome(self) -> UpdateOutcome {
        match self {
            Fate::Applied { .. } => UpdateOutcome::Applied,
            Fate::Rejected { nis } => UpdateOutcome::Rejected { nis },
            Fate::Singular => UpdateOutcome::Singular,
            Fate::NonFinite => UpdateOutcome::Rejected { nis: f32::INFINITY },
            Fate::TooOld => UpdateOutcome::Ignored,
            Fate::NotInitialised => UpdateOutcome::NotInitialised,
            Fate::OutOfEnvelope => UpdateOutcome::Ignored,
        }
    }
}

impl From<Result<Option<f32>, UpdateFailure>> for Fate {
    fn from(r: Result<Option<f32>, UpdateFailure>) -> Self {
        match r {
            Ok(nis) => Fate::Applied { nis },
            Err(UpdateFailure::Rejected { nis }) => Fate::Rejected { nis },
            Err(UpdateFailure::Singular) => Fate::Singular,
            Err(UpdateFailure::NonFinite) => Fate::NonFinite,
            Err(UpdateFailure::OutOfEnvelope) => Fate::OutOfEnvelope,
        }
    }
}

/// Counters of one measurement source.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SourceCounters {
    /// Fused.
    pub applied: u32,
    /// Refused by the gate.
    pub rejected: u32,
    /// Arrived before initialisation.
    pub not_initialised: u32,
    /// Singular `S` or non-finite update.
    pub singular: u32,
    /// Older than the history.
    pub too_old: u32,
    /// Non-finite measurement or σ.
    pub non_finite: u32,
    /// Outside the model's envelope (e.g. magnetometer above its tilt limit).
    pub out_of_envelope: u32,
    /// NIS of the last gated innovation (applied or rejected).
    pub last_nis: Option<f32>,
}

impl SourceCounters {
    /// Counts `fate` and returns its trait-level outcome.
    pub fn record(&mut self, fate: Fate) -> UpdateOutcome {
        let bump = |c: &mut u32| *c = c.saturating_add(1);
        match fate {
            Fate::Applied { nis } => {
                bump(&mut self.applied);
                if nis.is_some() {
                    self.last_nis = nis;
                }
            }
            Fate::Rejected { nis } => {
                bump(&mut self.rejected);
                self.last_nis = Some(nis);
            }
            Fate::Singular => bump(&mut self.singular),
            Fate::NonFinite => bump(&mut self.non_finite),
            Fate::TooOld => bump(&mut self.too_old),
            Fate::NotInitialised => bump(&mut self.not_initialised),
            Fate::OutOfEnvelope => bump(&mut self.out_of_envelope),
        }
        fate.outcome()
    }
}

/// IMU counters.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ImuCounters {
    /// Predict steps run (decimated), not counting replays.
    pub predict_steps: u32,
    /// Predict steps re-run for delayed measurements.
    pub replayed_steps: u32,
    /// Samples refused for a non-positive or too long interval.
    pub dt_faults: u32,
    /// Non-finite samples.
    pub non_finite: u32,
    /// Samples used for alignment before initialisation.
    pub not_initialised: u32,
    /// Still-alignment windows refused because the vehicle moved.
    pub alignment_windows_rejected: u32,
    /// Times the filter went non-finite and fell back to alignment.
    pub divergence_resets: u32,
    /// Logged measurements that the gate refused when a late measurement's replay re-applied them.
    pub replay_refused: u32,
}

/// All counters.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct EskfDiagnostics {
    /// IMU / propagation.
    pub imu: ImuCounters,
    /// MoCap pose updates.
    pub mocap: SourceCounters,
    /// GNSS position / velocity updates.
    pub gnss: SourceCounters,
    /// Barometer updates.
    pub baro: SourceCounters,
    /// Magnetometer heading updates.
    pub mag: SourceCounters,
}

/// The health flags behind [`Eskf::healthy`](crate::graph::Estimator::healthy).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct EskfHealth {
    /// Alignment and a first fix are done.
    pub initialised: bool,
    /// `position_std_m` is below `health.converged_position_std_m`.
    pub converged: bool,
    /// A position fix was applied within `health.fix_timeout_s` of the last IMU sample.
    pub position_fresh: bool,
    /// `sqrt(tr(P_pp)/3)` [m] (infinite before initialisation).
    pub position_std_m: f32,
    /// Age of the last applied position fix at the last IMU sample [s], if any.
    pub fix_age_s: Option<f32>,
}

impl EskfHealth {
    /// All flags set.
    pub fn healthy(&self) -> bool {
        self.initialised && self.converged && self.position_fresh
    }
}

impl Eskf {
    /// Position `p̂`, world ENU [m].
    pub fn position_m(&self) -> Vec3<World> {
        Vec3::from_raw(self.nominal.position_m)
    }
    /// Velocity `v̂`, world ENU [m/s].
    pub fn velocity_mps(&self) -> Vec3<World> {
        Vec3::from_raw(self.nominal.velocity_mps)
    }
    /// Attitude `q̂` (body → world).
    pub fn attitude(&self) -> Attitude {
        Attitude(self.nominal.attitude)
    }
    /// Accelerometer bias `b̂_a`, body [m/s²].
    pub fn accel_bias_mps2(&self) -> Vec3<Body> {
        Vec3::from_raw(self.nominal.accel_bias_mps2)
    }
    /// Gyro bias `b̂_g`, body [rad/s].
    pub fn gyro_bias_radps(&self) -> Vec3<Body> {
        Vec3::from_raw(self.nominal.gyro_bias_radps)
    }
    /// Barometer offset `b` in `h = p_z + b` [m], once set.
    pub fn baro_offset_m(&self) -> Option<f32> {
        self.nominal.baro_offset.map(|b| b.offset_m)
    }
    /// Error-state covariance `P`, order `(δp, δv, δθ, δb_a, δb_g)`, `δθ` in body axes.
    pub fn covariance(&self) -> &Matrix15 {
        &self.covariance
    }
    /// The diagonal of `P` (variances, same order and units squared).
    pub fn covariance_diagonal(&self) -> [f32; ERROR_STATE_DIM] {
        let mut d = [0.0; ERROR_STATE_DIM];
        for (i, v) in d.iter_mut().enumerate() {
            *v = self.covariance[(i, i)];
        }
        d
    }
    /// Every counter.
    pub fn diagnostics(&self) -> &EskfDiagnostics {
        &self.diagnostics
    }
    /// The health flags.
    pub fn health(&self) -> EskfHealth {
        let initialised = self.running;
        let trace = self.covariance.fixed_view::<3, 3>(IDX_POSITION, IDX_POSITION).trace();
        let position_std_m = if initialised { libm::sqrtf(trace.max(0.0) / 3.0) } else { f32::INFINITY };
        let now = self.last_imu.map(|i| i.time);
        let fix_age_s = match (self.last_fix_time, now) {
            (Some(fix), Some(now)) if initialised => Some(now.secs_since(fix)),
            _ => None,
        };
        let h = &self.config.health;
        EskfHealth {
            initialised,
            converged: initialised && position_std_m < h.converged_position_std_m,
            position_fresh: fix_age_s.is_some_and(|a| a <= h.fix_timeout_s),
            position_std_m,
            fix_age_s,
        }
    }
}
