//! The error-state Kalman filter (ESKF): IMU propagation, MoCap / GNSS / baro / magnetometer
//! updates, χ² gating and latency compensation.
//!
//! ## Frames and states
//!
//! World ENU, body FLU, `q` body → world (crate conventions). Nominal state
//! `(p, v, q, b_a, b_g)` and 15-dimensional error state `(δp, δv, δθ, δb_a, δb_g)`
//! ([`nominal`]). **Attitude error convention: local (right) perturbation**
//! `q_true = q̂ ⊗ Exp(δθ)`, `δθ` in body axes; [`Eskf::covariance`] is expressed in it (for NEES,
//! take `δθ = Log(q̂⁻¹ ⊗ q_true)`).
//!
//! ## Data flow
//!
//! - [`Estimator::on_imu`]: before initialisation the sample feeds the static alignment
//!   ([`init`]); afterwards `predict_decimation` samples are averaged into one predict step
//!   ([`propagation`]) and recorded in the [`history`]. Intervals `≤ 0` or `> max_imu_dt_s` are dt
//!   faults (`Ignored`, counted; a long gap re-synchronises the clock without propagating).
//! - Updates ([`mocap`], [`gnss`], [`baro`], [`mag`]) all go through the generic Joseph-form,
//!   χ²-gated [`update::fuse`]. A measurement stamped before the current state time is fused at
//!   its own time through the history when `latency_compensation` is on; older than the history it
//!   is `Ignored` and counted as `too_old`.
//! - The barometer offset is a scalar tracked beside the 15 states, not an error state ([`baro`]).
//!
//! ## Outcomes
//!
//! `Applied`, `Rejected { nis }` (gate), `Singular` (`S` not positive definite, or a non-finite
//! result), `NotInitialised`, `Ignored` (too old, dt fault). A non-finite measurement is
//! `Rejected { nis: ∞ }` and counted as `non_finite`. Nothing is changed by a refused update, except
//! the barometer offset, which tracks every sample.
//!
//! ## Observability (static vehicle)
//!
//! With MoCap pose: position, velocity, attitude and the gyro bias (through the attitude rows) are
//! observable; of the accelerometer bias only the components that the attitude pins
//! (`δv̇ = −R[ā]×δθ − R δb_a`: at rest with attitude measured, all three `b_a` axes show up as a
//! velocity / position drift). Without attitude measurements (GNSS only, at rest) horizontal `b_a`
//! and tilt are indistinguishable: only `b_a,z` and yaw-free quantities converge until the vehicle
//! accelerates.

mod baro;
mod config;
mod diagnostics;
mod gating;
mod gnss;
mod history;
mod init;
mod mag;
mod measurement_log;
mod mocap;
mod nominal;
mod propagation;
mod update;

pub use config::{
    AlignmentConfig, BaroConfig, EskfConfig, GateConfig, HealthConfig, InitialUncertainty, MagConfig,
    OdometryNoiseFloor, ProcessNoise,
};
pub use diagnostics::{EskfDiagnostics, EskfHealth, Fate, ImuCounters, SourceCounters};
pub use gating::{CHI2_99, CHI2_999, Gate};
pub use history::{CHECKPOINT_STRIDE, HISTORY_STEPS};
pub use nominal::{
    ERROR_STATE_DIM, IDX_ACCEL_BIAS, IDX_ATTITUDE, IDX_GYRO_BIAS, IDX_POSITION, IDX_VELOCITY, Matrix15,
};

use crate::graph::{Estimator, UpdateOutcome};
use crate::time::TimeUs;
use crate::types::{BaroSample, ImuBias, ImuSample, MagSample, Odometry, OdometrySource, VehicleState};
use history::History;
use init::Alignment;
use measurement_log::{Measurement, MeasurementLog};
use nominal::NominalState;
use propagation::{ImuAccumulator, PredictInput, predict, world_acceleration_mps2};
use update::{UpdateFailure, fuse};

/// The ESKF (module docs). About 56 kB, most of it the [`history`] and the measurement log.
#[derive(Clone, Debug)]
pub struct Eskf {
    config: EskfConfig,
    alignment: Alignment,
    running: bool,
    nominal: NominalState,
    covariance: Matrix15,
    /// Time the nominal state is valid at (last predict step, or initialisation).
    state_time: TimeUs,
    history: History,
    measurements: MeasurementLog,
    accumulator: ImuAccumulator,
    last_imu: Option<ImuSample>,
    last_mag: Option<MagSample>,
    last_fix_time: Option<TimeUs>,
    diagnostics: EskfDiagnostics,
}

impl Eskf {
    /// An uninitialised filter.
    pub fn new(config: EskfConfig) -> Self {
        let x = NominalState::zero();
        let p = Matrix15::identity();
        Self {
            config,
            alignment: Alignment::default(),
            running: false,
            nominal: x,
            covariance: p,
            state_time: TimeUs::ZERO,
            history: History::new(TimeUs::ZERO, x, p),
            measurements: MeasurementLog::default(),
            accumulator: ImuAccumulator::default(),
            last_imu: None,
            last_mag: None,
            last_fix_time: None,
            diagnostics: EskfDiagnostics::default(),
        }
    }

    /// The configuration in use.
    pub fn config(&self) -> &EskfConfig {
        &self.config
    }

    /// Back to alignment (counters are kept).
    pub fn reset(&mut self) {
        self.running = false;
        self.alignment = Alignment::default();
        self.accumulator.clear();
        self.last_fix_time = None;
    }

    fn predict_step(&mut self, u: &PredictInput) {
        let (x, p) = predict(&self.nominal, &self.covariance, u, &self.config.process_noise);
        if !x.is_finite() || !p.iter().all(|c| c.is_finite()) {
            self.diagnostics.imu.divergence_resets = self.diagnostics.imu.divergence_resets.saturating_add(1);
            self.reset();
            return;
        }
        self.nominal = x;
        self.covariance = p;
        self.state_time = u.time;
        self.history.push(u, &x, &p);
        self.diagnostics.imu.predict_steps = self.diagnostics.imu.predict_steps.saturating_add(1);
    }

    /// Applies one measurement to a working copy of `(x̂, P)`: the NIS when a gated update fused it
    /// (`None`: fused without a gate, e.g. the first barometer sample setting its offset).
    fn apply(
        &self,
        m: &Measurement,
        x: &mut NominalState,
        p: &mut Matrix15,
    ) -> Result<Option<f32>, UpdateFailure> {
        let gates = self.config.gates;
        let floor = self.config.odometry_floor;
        match m {
            Measurement::Odometry(odo) => match odo.source {
                OdometrySource::MoCap => match mocap::linearise(x, odo, &floor)? {
                    mocap::MoCapUpdate::Pose(l) => fuse(x, p, &l, gates.mocap.threshold(6)).map(Some),
                    mocap::MoCapUpdate::Position(l) => fuse(x, p, &l, gates.mocap.threshold(3)).map(Some),
                },
                OdometrySource::Gnss => match gnss::linearise(x, odo, &floor)? {
                    gnss::GnssUpdate::PositionVelocity(l) => {
                        fuse(x, p, &l, gates.gnss.threshold(6)).map(Some)
                    }
                    gnss::GnssUpdate::Position(l) => fuse(x, p, &l, gates.gnss.threshold(3)).map(Some),
                },
            },
            Measurement::Baro(b) => {
                let cfg = self.config.baro;
                match x.baro_offset {
                    None => {
                        baro::track_offset(x, b.altitude_m, b.time.0, &cfg);
                        Ok(None)
                    }
                    Some(off) => {
                        let l = baro::linearise(x, b.altitude_m, off.offset_m, &cfg);
                        let r = fuse(x, p, &l, gates.baro.threshold(1));
                        baro::track_offset(x, b.altitude_m, b.time.0, &cfg);
                        r.map(Some)
                    }
                }
            }
            Measurement::Mag(mag) => {
                let field = mag.field_gauss.into_raw();
                fuse(x, p, &mag::linearise(x, &field, &self.config.mag)?, gates.mag.threshold(1)).map(Some)
            }
        }
    }

    /// Re-applies the measurements logged at step `s` (as live fusion did: kept when they change
    /// the state, even if refused, like a barometer sample that only moves its offset); returns how
    /// many the gate now refuses.
    fn reapply_logged(&self, s: u64, x: &mut NominalState, p: &mut Matrix15) -> u32 {
        let mut refused = 0;
        for m in self.measurements.at_step(s) {
            let (mut xw, mut pw) = (*x, *p);
            let r = self.apply(m, &mut xw, &mut pw);
            if r.is_err() {
                refused += 1;
            }
            if r.is_ok() || xw != *x {
                (*x, *p) = (xw, pw);
            }
        }
        refused
    }

    /// The oldest measurement age the filter fuses without compensation [µs] (the history horizon).
    fn max_uncompensated_age_us(&self) -> u64 {
        (HISTORY_STEPS as u64) * (self.config.predict_decimation.max(1) as u64) * 1000
    }

    /// Fuses `m` at its sample time: at the current state when it is not older than the state, else
    /// through the history, replaying the stored IMU inputs *and* the measurements logged since
    /// (module docs of [`measurement_log`]).
    fn fuse_measurement(&mut self, m: Measurement) -> Fate {
        if !self.running {
            return Fate::NotInitialised;
        }
        let time = m.time();
        let compensate = self.config.latency_compensation;
        if !(compensate && time < self.state_time) {
            if !compensate && self.state_time.0.saturating_sub(time.0) > self.max_uncompensated_age_us() {
                return Fate::TooOld;
            }
            let (mut x, mut p) = (self.nominal, self.covariance);
            let r = self.apply(&m, &mut x, &mut p);
            if r.is_ok() || x != self.nominal {
                self.nominal = x;
                self.covariance = p;
                let newest = self.history.newest_step();
                self.history.checkpoint_if_due(newest, self.state_time, &x, &p);
                if compensate {
                    self.measurements.push(newest, m);
                }
            }
            return r.into();
        }
        let Some(c) = self.history.checkpoint_before(time).copied() else {
            return Fate::TooOld;
        };
        if !self.measurements.complete_after(c.step) {
            return Fate::TooOld;
        }
        let noise = self.config.process_noise;
        let newest = self.history.newest_step();
        let (mut x, mut p, mut s) = (c.nominal, c.covariance, c.step);
        let (mut replayed, mut refused) = (0u32, 0u32);
        // Up to the measurement's step. Checkpoints rewritten here get the values they had: the
        // replay is deterministic and the measurement is not in yet.
        while s < newest {
            let Some(u) = self.history.input(s + 1).copied() else { return Fate::TooOld };
            if u.time > time {
                break;
            }
            (x, p) = predict(&x, &p, &u, &noise);
            s += 1;
            replayed += 1;
            refused += self.reapply_logged(s, &mut x, &mut p);
            self.history.checkpoint_if_due(s, u.time, &x, &p);
        }
        let before = x;
        let r = self.apply(&m, &mut x, &mut p);
        if r.is_err() && x == before {
            return r.into();
        }
        if !x.is_finite() || !p.iter().all(|c| c.is_finite()) {
            return Fate::Singular;
        }
        let step_of_m = s;
        let s_time = if s == c.step { c.time } else { self.history.input(s).map_or(c.time, |u| u.time) };
        self.history.checkpoint_if_due(s, s_time, &x, &p);
        // On to now.
        while s < newest {
            let Some(u) = self.history.input(s + 1).copied() else { return Fate::TooOld };
            (x, p) = predict(&x, &p, &u, &noise);
            s += 1;
            replayed += 1;
            refused += self.reapply_logged(s, &mut x, &mut p);
            self.history.checkpoint_if_due(s, u.time, &x, &p);
        }
        let imu = &mut self.diagnostics.imu;
        imu.replayed_steps = imu.replayed_steps.saturating_add(replayed);
        imu.replay_refused = imu.replay_refused.saturating_add(refused);
        if !x.is_finite() || !p.iter().all(|c| c.is_finite()) {
            // The rewritten checkpoints now hold this replay; nothing in the history can be trusted.
            imu.divergence_resets = imu.divergence_resets.saturating_add(1);
            self.reset();
            return Fate::Singular;
        }
        self.nominal = x;
        self.covariance = p;
        self.measurements.push(step_of_m, m);
        r.into()
    }

    fn initialise(&mut self, fix: &Odometry) -> Fate {
        let Some(aligned) = self.alignment.result() else { return Fate::NotInitialised };
        if !fix.position_m.is_finite() {
            return Fate::NonFinite;
        }
        let now = self.last_imu.map_or(fix.time, |i| i.time);
        let (x, p) = init::initial_state(&aligned, fix, self.last_mag.as_ref(), now, &self.config);
        if !x.is_finite() || !p.iter().all(|c| c.is_finite()) {
            return Fate::NonFinite;
        }
        self.nominal = x;
        self.covariance = p;
        self.state_time = now;
        self.history.reset(now, x, p);
        self.measurements.clear();
        self.accumulator.clear();
        self.running = true;
        self.last_fix_time = Some(fix.time);
        Fate::Applied { nis: None }
    }

    fn odometry_fate(&mut self, odo: &Odometry) -> Fate {
        if !self.running {
            return self.initialise(odo);
        }
        let fate = self.fuse_measurement(Measurement::Odometry(*odo));
        if matches!(fate, Fate::Applied { .. }) {
            self.last_fix_time = Some(self.last_fix_time.map_or(odo.time, |t| t.max(odo.time)));
        }
        fate
    }
}

impl Estimator for Eskf {
    fn on_imu(&mut self, imu: &ImuSample) -> UpdateOutcome {
        let d = &mut self.diagnostics.imu;
        if !(imu.gyro_radps.is_finite() && imu.accel_mps2.is_finite()) {
            d.non_finite = d.non_finite.saturating_add(1);
            return Fate::NonFinite.outcome();
        }
        if !self.running {
            self.alignment.push(imu, &self.config.alignment);
            d.alignment_windows_rejected = self.alignment.windows_rejected();
            d.not_initialised = d.not_initialised.saturating_add(1);
            self.last_imu = Some(*imu);
            return UpdateOutcome::NotInitialised;
        }
        let Some(prev) = self.last_imu else {
            self.last_imu = Some(*imu);
            return UpdateOutcome::Applied;
        };
        let dt_s = (imu.time - prev.time).as_secs_f32();
        if dt_s <= 0.0 || dt_s > self.config.max_imu_dt_s || !dt_s.is_finite() {
            d.dt_faults = d.dt_faults.saturating_add(1);
            if dt_s > 0.0 {
                self.last_imu = Some(*imu);
                self.accumulator.clear();
            }
            return UpdateOutcome::Ignored;
        }
        self.last_imu = Some(*imu);
        // Trapezoidal input: the mean of the samples at both ends of the interval (second-order in dt;
        // the end sample alone lags the true mean rate by half a step).
        let g = (imu.gyro_radps.into_raw() + prev.gyro_radps.into_raw()) * 0.5;
        let a = (imu.accel_mps2.into_raw() + prev.accel_mps2.into_raw()) * 0.5;
        if let Some(u) = self.accumulator.push(imu.time, dt_s, &g, &a, self.config.predict_decimation) {
            self.predict_step(&u);
        }
        UpdateOutcome::Applied
    }

    fn on_odometry(&mut self, odometry: &Odometry) -> UpdateOutcome {
        let fate = self.odometry_fate(odometry);
        let counters = match odometry.source {
            OdometrySource::MoCap => &mut self.diagnostics.mocap,
            OdometrySource::Gnss => &mut self.diagnostics.gnss,
        };
        counters.record(fate)
    }

    fn on_baro(&mut self, b: &BaroSample) -> UpdateOutcome {
        let fate = match baro::check(b.altitude_m) {
            Err(e) => Err(e).into(),
            Ok(()) => self.fuse_measurement(Measurement::Baro(*b)),
        };
        let fate = if self.running || matches!(fate, Fate::NonFinite) { fate } else { Fate::NotInitialised };
        self.diagnostics.baro.record(fate)
    }

    fn on_mag(&mut self, m: &MagSample) -> UpdateOutcome {
        let fate = if !m.field_gauss.is_finite() {
            Fate::NonFinite
        } else if !self.running {
            self.last_mag = Some(*m);
            Fate::NotInitialised
        } else {
            self.fuse_measurement(Measurement::Mag(*m))
        };
        self.diagnostics.mag.record(fate)
    }

    fn state(&self) -> Option<VehicleState> {
        if !self.running {
            return None;
        }
        let imu = self.last_imu?;
        let x = &self.nominal;
        Some(VehicleState {
            time: imu.time,
            position_m: self.position_m(),
            velocity_mps: self.velocity_mps(),
            attitude: self.attitude(),
            body_rate_radps: imu.gyro_radps - self.gyro_bias_radps(),
            acceleration_mps2: crate::frames::Vec3::from_raw(world_acceleration_mps2(
                x,
                &imu.accel_mps2.into_raw(),
            )),
        })
    }

    fn imu_bias(&self) -> Option<ImuBias> {
        self.running
            .then(|| ImuBias { gyro_radps: self.gyro_bias_radps(), accel_mps2: self.accel_bias_mps2() })
    }

    fn healthy(&self) -> bool {
        self.health().healthy()
    }

    fn position_health(&self) -> crate::graph::PositionHealth {
        let h = self.health();
        crate::graph::PositionHealth { fix_age_s: h.fix_age_s, std_m: h.position_std_m }
    }
}

#[cfg(test)]
mod tests;
