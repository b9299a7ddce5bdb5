//! PID body-rate controller.
//!
//! With the rate error `e = ω_des − ω` (body FLU) and the diagonal inertia `J`:
//!
//! `τ = J (K_p e + K_i ∫e − K_d ω̇_f + ω̇_ff) + ω × J ω`
//!
//! where `ω̇_f` is the derivative of the low-passed measured rate (derivative on measurement, so a step
//! in the command does not kick), `ω̇_ff` the outer loop's angular-acceleration feed-forward, and the
//! integral is clamped to [`PidGains::integral_limit_radps2`] (as an angular acceleration).

use crate::frames::{Body, Vec3};
use crate::graph::{ControlFault, InnerController, InnerInputs, InnerOutput};
use crate::math::LowPass3;
use crate::types::{ThrustRates, VehicleState, Wrench};
use crate::vehicle::VehicleParams;
use nalgebra::Vector3;

/// Gains of the rate controller, per body axis. All are run-time parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidGains {
    /// Proportional gain [1/s] (rad/s² per rad/s of error).
    pub kp_per_s: Vector3<f32>,
    /// Integral gain [1/s²].
    pub ki_per_s2: Vector3<f32>,
    /// Derivative gain [–] (rad/s² per rad/s² of measured rate change).
    pub kd: Vector3<f32>,
    /// Limit on the integral's angular acceleration [rad/s²].
    pub integral_limit_radps2: f32,
    /// Cut-off of the low-pass on the measured rate used by the derivative [Hz].
    pub derivative_cutoff_hz: f32,
    /// Scale of the angular-acceleration feed-forward (1 = as commanded).
    pub feedforward: f32,
}

impl Default for PidGains {
    fn default() -> Self {
        Self {
            kp_per_s: Vector3::new(30.0, 30.0, 16.0),
            ki_per_s2: Vector3::new(40.0, 40.0, 20.0),
            kd: Vector3::new(0.25, 0.25, 0.0),
            integral_limit_radps2: 40.0,
            derivative_cutoff_hz: 60.0,
            feedforward: 1.0,
        }
    }
}

/// The PID rate controller (module docs give the law).
#[derive(Clone, Copy, Debug)]
pub struct PidRateController {
    gains: PidGains,
    inertia_kgm2: Vector3<f32>,
    integral: Vector3<f32>,
    rate_filter: LowPass3,
    last_filtered: Option<Vector3<f32>>,
}

impl PidRateController {
    /// A controller for `vehicle` with `gains`.
    pub fn new(vehicle: &VehicleParams, gains: PidGains) -> Self {
        Self {
            gains,
            inertia_kgm2: vehicle.inertia_kgm2,
            integral: Vector3::zeros(),
            rate_filter: LowPass3::new(gains.derivative_cutoff_hz),
            last_filtered: None,
        }
    }

    /// The gains in use.
    pub fn gains(&self) -> &PidGains {
        &self.gains
    }

    /// Replaces the gains, keeping the integrator; a new derivative cut-off restarts its filter.
    pub fn set_gains(&mut self, gains: PidGains) {
        if gains.derivative_cutoff_hz != self.gains.derivative_cutoff_hz {
            self.rate_filter = LowPass3::new(gains.derivative_cutoff_hz);
            self.last_filtered = None;
        }
        self.gains = gains;
    }
}

impl InnerController for PidRateController {
    fn update(
        &mut self,
        command: &ThrustRates,
        state: &VehicleState,
        _inputs: &InnerInputs,
        dt_s: f32,
    ) -> Result<InnerOutput, ControlFault> {
        if !command.is_finite() || !state.body_rate_radps.is_finite() || !dt_s.is_finite() {
            return Err(ControlFault::NonFiniteInput);
        }
        let g = &self.gains;
        let w = *state.body_rate_radps.raw();
        let e = command.body_rate_radps.raw() - w;
        let dt = dt_s.clamp(0.0, 0.05);

        self.integral += e.component_mul(&g.ki_per_s2) * dt;
        let lim = g.integral_limit_radps2.abs();
        self.integral = self.integral.map(|c| c.max(-lim).min(lim));

        self.rate_filter.update(&w, dt);
        let filtered = self.rate_filter.output();
        let d_meas = match self.last_filtered {
            Some(prev) if dt > 0.0 => (filtered - prev) / dt,
            _ => Vector3::zeros(),
        };
        self.last_filtered = Some(filtered);

        let alpha = e.component_mul(&g.kp_per_s) + self.integral - d_meas.component_mul(&g.kd)
            + command.body_accel_radps2.raw() * g.feedforward;
        let j = self.inertia_kgm2;
        let jw = w.component_mul(&j);
        let torque = alpha.component_mul(&j) + w.cross(&jw);
        let out = Wrench {
            time: command.time,
            collective_thrust_n: command.collective_thrust_n,
            torque_nm: Vec3::<Body>::from_raw(torque),
        };
        if out.is_finite() { Ok(InnerOutput::wrench(out)) } else { Err(ControlFault::NonFiniteOutput) }
    }

    fn reset(&mut self) {
        self.integral = Vector3::zeros();
        self.rate_filter.reset();
        self.last_filtered = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positive_roll_rate_error_gives_positive_roll_torque() {
        let v = VehicleParams::reference();
        let mut c = PidRateController::new(&v, PidGains::default());
        let cmd = ThrustRates { body_rate_radps: Vec3::new(1.0, 0.0, 0.0), ..ThrustRates::default() };
        let out = c.update(&cmd, &VehicleState::default(), &InnerInputs::default(), 1e-3).unwrap();
        assert!(out.spin_up.is_none());
        let out = out.wrench;
        assert!(out.torque_nm.x() > 0.0);
        assert!(out.torque_nm.y().abs() < 1e-9 && out.torque_nm.z().abs() < 1e-9);
    }

    #[test]
    fn nan_command_is_refused() {
        let v = VehicleParams::reference();
        let mut c = PidRateController::new(&v, PidGains::default());
        let cmd = ThrustRates { collective_thrust_n: f32::NAN, ..ThrustRates::default() };
        let r = c.update(&cmd, &VehicleState::default(), &InnerInputs::default(), 1e-3);
        assert_eq!(r, Err(ControlFault::NonFiniteInput));
    }
}
