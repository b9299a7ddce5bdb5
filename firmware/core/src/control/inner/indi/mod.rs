//! Incremental nonlinear dynamic inversion (INDI) of body rates and collective thrust.
//!
//! INDI measures what the airframe does now and asks only for the *change* of actuation that turns
//! the present angular acceleration into the commanded one; everything it does not model (mass,
//! centre of gravity, a weak rotor, a disturbance torque) is already in the measurement.
//!
//! **Signals.** Each tick takes the gyro `ω_g` and the specific force along body z `f_z`, both less
//! the estimator's IMU biases (an accelerometer bias would otherwise pass straight into the thrust
//! increment as `m b_z`), and the rotor speeds `ω_r,i` (eRPM feedback, or the motor model when it
//! is stale; see [`RotorSpeeds`]). All of them pass through one sync filter `H` (second-order Butterworth, the
//! same instance for every channel), so they carry the same delay. With `y[k] = H(x)[k]`:
//!
//! ```text
//! α_f   = (y_ω[k] − y_ω[k−1]) / Δt                (filtered derivative of the gyro)
//! ω̇_r,f = (y_r[k] − y_r[k−1]) / Δt                (rotor acceleration, same derivative)
//! ω_r,f = (y_r[k] + y_r[k−1]) / 2,  f_z,f = (y_f[k] + y_f[k−1]) / 2
//! ```
//!
//! The averages give the values the half-sample delay of the backward difference, so values and
//! derivatives line up exactly. (Channels are aligned as they arrive: telemetry that is older than
//! the IMU sample, such as the SITL's eRPM at 1 ms, keeps that extra lag.)
//!
//! **Torque.** With rotor thrusts `T_i = c_T ω_r,f,i²`, the present torque is modelled by the
//! effectiveness of the vehicle description, G1 (thrust → torque) and G2 (spin-up → yaw):
//!
//! ```text
//! τ_f   = Σ_i [ y_i T_i,  −x_i T_i,  s_i (k_m T_i + I_r ω̇_r,f,i) ]
//! e     = ω_des − ω̂,   ė_f = ω̇_ff − α_f
//! α_cmd = K ⊙ (e + τ_L ė_f) + ω̇_ff
//! τ_cmd = τ_f + J (α_cmd − α_f)
//! ```
//!
//! The rotors deliver the commanded acceleration through their lag, `α ≈ α_cmd / (1 + τ s)`. With
//! the lead `τ_L ė_f` the rate loop (ignoring the sync filter) is
//!
//! ```text
//! τ s² ω + (1 + K τ_L) s ω + K ω = K ω_des        (per axis)
//! ```
//!
//! so `τ_L` adds damping without lowering the bandwidth set by `K`: critically damped at
//! `(1 + K τ_L)² = 4 K τ`. For K = 120/s, τ = 25 ms that is τ_L ≈ 5.6 ms; with the sync filter's
//! delay in `α_f` the measured best trade-off is τ_L = 10 ms (31 ms to 90 % of a roll step, 4 %
//! overshoot; `docs/control.md` has the sweep). τ_L = τ over-damps (74 ms).
//!
//! **Thrust.** The outer loop's collective `T_des` was computed for the nominal mass `m`; the
//! measured specific force tells how much of it the vehicle really gets:
//!
//! ```text
//! T_cmd = T_des + k_T (Σ_i T_i + D_z − m f_z,f)      (clamped to ± max_thrust_correction · m g)
//! ```
//!
//! with `D_z` the modelled drag along body z at the estimated velocity (the outer loop already
//! compensates it). The accelerometer reads `f_z = (T + D_z)/M` for the true mass `M`, so the
//! correction is zero for the nominal vehicle and the thrust lost to a payload or a weak propeller
//! otherwise.
//!
//! **Spin-up** (`IndiConfig::spin_up`, off by default; the `I_r ω̇` term of `τ_f` is used only
//! when it is on). The allocation receives [`SpinUp`]: the present thrusts and, per rotor, the yaw
//! torque a thrust change produces at once while the rotor accelerates,
//! `g2_i = s_i I_r / (2 c_T ω_r,f,i τ)` (from `ω̇ = (ω_cmd − ω)/τ` and `dω/dT = 1/(2 c_T ω)`), so it
//! solves G1 and G2 together.
//!
//! **On the floor** ([`InnerInputs::on_ground`]) the floor's reaction cancels any change of
//! torque or thrust, so the increment would wind up against it; there INDI inverts the command
//! directly with a reduced authority, `τ_cmd = J (k_g α_cmd) + ω × J ω` (`k_g` =
//! `ground_gain`: the floor holds the attitude, so full authority only rocks the vehicle on its
//! feet), `T_cmd = T_des`, without the spin-up model.
//!
//! **Guards.** Non-finite inputs return [`ControlFault::NonFiniteInput`]; a step longer than
//! `overrun_periods` nominal periods restarts the filters and is counted; on the tick after a
//! restart (and the first after [`reset`](InnerController::reset)) there is no derivative yet, so
//! the increment is zero and the modelled torque is held; torque increments beyond
//! `max_torque_increment_nm` are clipped and counted. [`reset`](InnerController::reset) (on arming)
//! also clears the counters.

mod config;
mod rotor_speeds;

pub use config::{IndiConfig, IndiConfigError};
pub use rotor_speeds::{RotorSpeedOrigin, RotorSpeeds};

use crate::allocation::{Effectiveness, RotorThrusts};
use crate::frames::{Body, Vec3};
use crate::graph::{ControlFault, InnerController, InnerInputs, InnerOutput, SpinUp};
use crate::math::Butterworth2;
use crate::types::{MAX_ROTORS, ThrustRates, VehicleState, Wrench};
use crate::vehicle::{GRAVITY_MPS2, VehicleError, VehicleParams};
use nalgebra::Vector3;

/// Sync-filter channels: gyro (3), specific force z (1), rotor speeds.
const CHANNELS: usize = 4 + MAX_ROTORS;
const GYRO: usize = 0;
const ACCEL_Z: usize = 3;
const ROTORS: usize = 4;

/// Why an INDI controller could not be built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IndiError {
    /// A parameter is out of range.
    Config(IndiConfigError),
    /// The vehicle description is out of range.
    Vehicle(VehicleError),
}

impl core::fmt::Display for IndiError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            IndiError::Config(e) => write!(f, "{e}"),
            IndiError::Vehicle(e) => write!(f, "{e}"),
        }
    }
}

/// What INDI saw and did on its latest tick, and its counters (for telemetry).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct IndiStatus {
    /// Filtered angular acceleration `α_f`, body [rad/s²].
    pub angular_accel_radps2: Vector3<f32>,
    /// Commanded angular acceleration `α_cmd`, body [rad/s²].
    pub commanded_accel_radps2: Vector3<f32>,
    /// Modelled present torque `τ_f`, body [N·m].
    pub torque_now_nm: Vector3<f32>,
    /// Synchronised rotor speeds `ω_r,f` [rad/s].
    pub rotor_speed_radps: [f32; MAX_ROTORS],
    /// Thrust correction added to the outer loop's collective [N].
    pub thrust_correction_n: f32,
    /// True when the rotor speeds came from fresh eRPM feedback.
    pub rotor_feedback_fresh: bool,
    /// Ticks run.
    pub ticks: u32,
    /// Ticks whose rotor speeds came from the motor model.
    pub model_ticks: u32,
    /// Steps that overran (filters restarted).
    pub overruns: u32,
    /// Ticks whose torque increment was clipped.
    pub clipped_increments: u32,
    /// Ticks whose thrust correction was clipped.
    pub clipped_thrust: u32,
    /// Ticks refused for non-finite inputs.
    pub non_finite_inputs: u32,
    /// Ticks run on the floor (direct inversion, no increment).
    pub ground_ticks: u32,
}

/// The INDI inner loop (module docs give the law).
#[derive(Clone, Copy, Debug)]
pub struct IndiController {
    config: IndiConfig,
    vehicle: VehicleParams,
    filter: Butterworth2<CHANNELS>,
    previous: Option<[f32; CHANNELS]>,
    effectiveness: Effectiveness,
    rotors: RotorSpeeds,
    status: IndiStatus,
}

impl IndiController {
    /// A controller for `vehicle` with `config`, both validated.
    pub fn new(vehicle: &VehicleParams, config: IndiConfig) -> Result<Self, IndiError> {
        config.validate().map_err(IndiError::Config)?;
        let effectiveness = Effectiveness::new(vehicle).map_err(IndiError::Vehicle)?;
        Ok(Self {
            config,
            vehicle: *vehicle,
            effectiveness,
            filter: Butterworth2::new(config.sync_cutoff_hz, config.sample_rate_hz),
            previous: None,
            rotors: RotorSpeeds::new(vehicle.motor, vehicle.rotor_count),
            status: IndiStatus::default(),
        })
    }

    /// The parameters in use.
    pub fn config(&self) -> &IndiConfig {
        &self.config
    }

    /// Replaces the parameters (validated first; nothing changes on error). A new cut-off restarts
    /// the sync filter.
    pub fn set_config(&mut self, config: IndiConfig) -> Result<(), IndiConfigError> {
        config.validate()?;
        if config.sync_cutoff_hz != self.config.sync_cutoff_hz
            || config.sample_rate_hz != self.config.sample_rate_hz
        {
            self.filter = Butterworth2::new(config.sync_cutoff_hz, config.sample_rate_hz);
            self.previous = None;
        }
        self.config = config;
        Ok(())
    }

    /// The latest tick's signals and the counters.
    pub fn status(&self) -> &IndiStatus {
        &self.status
    }

    /// The sync filter's low-frequency group delay [s].
    pub fn sync_delay_s(&self) -> f32 {
        self.filter.group_delay_s()
    }

    /// `τ = B_τ T + Σ_i s_i I_r ω̇_i e_z`: G1 from the effectiveness, and the spin-up (G2) when on.
    fn modelled_torque_nm(
        &self,
        thrust_n: &[f32; MAX_ROTORS],
        speed_rate_radps2: &[f32; MAX_ROTORS],
    ) -> Vector3<f32> {
        let w = self.effectiveness.wrench(&RotorThrusts::from_column_slice(thrust_n));
        let mut tau = Vector3::new(w[1], w[2], w[3]);
        if self.config.spin_up {
            let i_r = self.vehicle.motor.rotor_inertia_kgm2;
            for (i, r) in self.vehicle.active_rotors().iter().enumerate() {
                tau.z += r.spin.yaw_sign() * i_r * speed_rate_radps2[i];
            }
        }
        tau
    }
}

impl InnerController for IndiController {
    fn update(
        &mut self,
        command: &ThrustRates,
        state: &VehicleState,
        inputs: &InnerInputs,
        dt_s: f32,
    ) -> Result<InnerOutput, ControlFault> {
        let imu = &inputs.imu;
        let finite = command.is_finite()
            && state.body_rate_radps.is_finite()
            && imu.gyro_radps.is_finite()
            && imu.accel_mps2.is_finite()
            && inputs.imu_bias.gyro_radps.is_finite()
            && inputs.imu_bias.accel_mps2.is_finite()
            && dt_s.is_finite()
            && dt_s > 0.0;
        if !finite {
            self.status.non_finite_inputs = self.status.non_finite_inputs.saturating_add(1);
            return Err(ControlFault::NonFiniteInput);
        }
        let cfg = self.config;
        self.status.ticks = self.status.ticks.saturating_add(1);
        if dt_s > cfg.overrun_periods / cfg.sample_rate_hz {
            self.status.overruns = self.status.overruns.saturating_add(1);
            self.filter.reset();
            self.previous = None;
        }

        let speeds = self.rotors.update(
            inputs.rotor_feedback.as_ref(),
            &inputs.last_commands,
            imu.time,
            dt_s,
            cfg.feedback_stale_s,
        );
        self.status.rotor_feedback_fresh = self.rotors.origin() == RotorSpeedOrigin::Feedback;
        self.status.model_ticks = self.rotors.model_ticks();

        let mut x = [0.0; CHANNELS];
        let bias = &inputs.imu_bias;
        x[GYRO..GYRO + 3].copy_from_slice((imu.gyro_radps - bias.gyro_radps).raw().as_slice());
        x[ACCEL_Z] = imu.accel_mps2.z() - bias.accel_mps2.z();
        x[ROTORS..].copy_from_slice(&speeds);
        self.filter.update(&x);
        let y = *self.filter.output();
        let restarted = self.previous.is_none();
        let prev = self.previous.unwrap_or(y);
        self.previous = Some(y);

        let n = self.vehicle.rotor_count;
        let motor = self.vehicle.motor;
        let alpha_f = Vector3::new(y[0] - prev[0], y[1] - prev[1], y[2] - prev[2]) / dt_s;
        let f_z = 0.5 * (y[ACCEL_Z] + prev[ACCEL_Z]);
        let mut thrust_now = [0.0; MAX_ROTORS];
        let mut speed_rate = [0.0; MAX_ROTORS];
        let mut g2 = [0.0; MAX_ROTORS];
        let mut synced = [0.0; MAX_ROTORS];
        for i in 0..n {
            let w = 0.5 * (y[ROTORS + i] + prev[ROTORS + i]);
            synced[i] = w;
            thrust_now[i] = motor.thrust_n(w);
            speed_rate[i] = (y[ROTORS + i] - prev[ROTORS + i]) / dt_s;
            if cfg.spin_up {
                g2[i] = self.effectiveness.spin_up_yaw_nm_per_n(i, w);
            }
        }
        let tau_f = self.modelled_torque_nm(&thrust_now, &speed_rate);

        let rate_error = command.body_rate_radps.raw() - state.body_rate_radps.raw();
        let alpha_ff = command.body_accel_radps2.raw() * cfg.feedforward;
        let lead = (alpha_ff - alpha_f) * cfg.actuator_lead_s;
        let alpha_cmd = (rate_error + lead).component_mul(&cfg.rate_gain_per_s) + alpha_ff;
        let mut increment = (alpha_cmd - alpha_f).component_mul(&self.vehicle.inertia_kgm2);
        let lim = cfg.max_torque_increment_nm;
        if increment.iter().any(|c| c.abs() > lim) {
            self.status.clipped_increments = self.status.clipped_increments.saturating_add(1);
            increment = increment.map(|c| c.clamp(-lim, lim));
        }
        // On the floor its reaction cancels whatever the rotors change, so an increment would
        // integrate against it: invert the command directly (no τ_f, α_f or thrust correction).
        let on_ground = inputs.on_ground;
        if restarted && !on_ground {
            // No derivative yet (first tick, or the filters restarted after an overrun): hold the
            // modelled torque rather than act on an α_f of zero.
            increment = Vector3::zeros();
        }
        if on_ground {
            self.status.ground_ticks = self.status.ground_ticks.saturating_add(1);
            let j = self.vehicle.inertia_kgm2;
            let w = state.body_rate_radps.raw();
            increment = (alpha_cmd * cfg.ground_gain).component_mul(&j) + w.cross(&w.component_mul(&j));
        }
        let tau_cmd = if on_ground { increment } else { tau_f + increment };

        let weight = self.vehicle.mass_kg * GRAVITY_MPS2;
        let thrust_sum: f32 = thrust_now[..n].iter().sum();
        let speeds_sum: f32 = synced[..n].iter().sum();
        // The drag the outer loop already models is not a thrust error.
        let v_body = state.attitude.to_body(&state.velocity_mps);
        let drag_z = self.vehicle.drag_force_body_n(&v_body, speeds_sum).z();
        let gain = if on_ground { 0.0 } else { cfg.thrust_correction };
        let mut correction = gain * (thrust_sum + drag_z - self.vehicle.mass_kg * f_z);
        let clim = cfg.max_thrust_correction * weight;
        if correction.abs() > clim {
            self.status.clipped_thrust = self.status.clipped_thrust.saturating_add(1);
            correction = correction.clamp(-clim, clim);
        }
        let thrust_cmd = (command.collective_thrust_n + correction).max(0.0);

        self.status.angular_accel_radps2 = alpha_f;
        self.status.commanded_accel_radps2 = alpha_cmd;
        self.status.torque_now_nm = tau_f;
        self.status.rotor_speed_radps = synced;
        self.status.thrust_correction_n = correction;

        let wrench = Wrench {
            time: command.time,
            collective_thrust_n: thrust_cmd,
            torque_nm: Vec3::<Body>::from_raw(tau_cmd),
        };
        let spin_up = SpinUp { thrust_now_n: thrust_now, yaw_nm_per_n: g2 };
        if wrench.is_finite() && spin_up.is_finite() {
            Ok(InnerOutput { wrench, spin_up: (cfg.spin_up && !on_ground).then_some(spin_up) })
        } else {
            Err(ControlFault::NonFiniteOutput)
        }
    }

    fn reset(&mut self) {
        self.filter.reset();
        self.previous = None;
        self.rotors.reset();
        self.status = IndiStatus::default();
    }
}

#[cfg(test)]
mod tests;
