//! Rotors: command → speed lag, thrust, and the wrench they put on the body.
//!
//! Frames: rotor hubs at `r_i` in body FLU [m]; thrust along body +z. The model is the core's
//! ([`cyb_core::vehicle`], evaluated here in `f64`):
//!
//! ```text
//! ω_ss,i = MotorModel::steady_speed_radps(u_i)   if armed, else 0
//! ω̇_i    = (ω_ss,i − ω_i) / τ
//! T_i    = c_T · ω_i²                          (body +z)
//! τ      = Σ r_i × (0, 0, T_i)  +  Σ s_i · k_m · T_i · e_z,   s_i = Spin::yaw_sign()
//! ```
//!
//! **Integration.** The command is held constant over a physics step (zero-order hold), so the lag
//! has the exact solution `ω(t₀+t) = ω_ss + (ω(t₀) − ω_ss)·e^{−t/τ}`. The rigid-body RK4 asks for the
//! rotor speeds at the stage offsets 0, h/2 and h ([`RkStage`]); [`RotorLag`] returns the exact speeds
//! there, and the state advances to the `t = h` value. The rotor speeds are therefore not part of the
//! RK4 state: they are integrated exactly, and the thrust seen by every RK4 stage is the one at that
//! stage's time.

use crate::rigid_body::RkStage;
use cyb_core::types::{MAX_ROTORS, RotorCommands};
use cyb_core::vehicle::{MotorModel, VehicleParams};
use nalgebra::Vector3;

/// Rotor speeds [rad/s], in rotor order; slots past the rotor count are zero.
pub type RotorSpeeds = [f64; MAX_ROTORS];

/// Force and torque of all rotors together.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct RotorWrench {
    /// Collective thrust along body +z [N].
    pub thrust_n: f64,
    /// Torque about the centre of mass, body axes [N·m].
    pub torque_body_nm: Vector3<f64>,
    /// Sum of the rotor speeds `Σ ω_i` [rad/s] (for rotor drag).
    pub speed_sum_radps: f64,
}

/// The exact first-order lag over one physics step and its half.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotorLag {
    /// `e^{−(h/2)/τ}`.
    decay_half: f64,
    /// `e^{−h/τ}`.
    decay_full: f64,
}

impl RotorLag {
    /// The lag of time constant `time_constant_s` over steps of `dt_s`.
    pub fn new(time_constant_s: f64, dt_s: f64) -> Self {
        let decay_full = (-dt_s / time_constant_s).exp();
        Self { decay_half: (-0.5 * dt_s / time_constant_s).exp(), decay_full }
    }

    /// Speeds at the stage offset, from `start` towards `target`.
    pub fn speeds_at(&self, start: &RotorSpeeds, target: &RotorSpeeds, stage: RkStage) -> RotorSpeeds {
        let decay = match stage {
            RkStage::Start => return *start,
            RkStage::Mid => self.decay_half,
            RkStage::End => self.decay_full,
        };
        let mut out = [0.0; MAX_ROTORS];
        for ((o, s), t) in out.iter_mut().zip(start).zip(target) {
            *o = t + (s - t) * decay;
        }
        out
    }
}

/// The rotor set of one vehicle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotors {
    motor: MotorModel,
    count: usize,
    thrust_coeff_n_s2: f64,
    torque_per_thrust_m: f64,
    position_m: [Vector3<f64>; MAX_ROTORS],
    yaw_sign: [f64; MAX_ROTORS],
    speed_radps: RotorSpeeds,
}

impl Rotors {
    /// The rotors of `vehicle`, all spinning at `initial_speed_radps`.
    pub fn new(vehicle: &VehicleParams, initial_speed_radps: f64) -> Self {
        let count = vehicle.rotor_count.min(MAX_ROTORS);
        let mut position_m = [Vector3::zeros(); MAX_ROTORS];
        let mut yaw_sign = [0.0; MAX_ROTORS];
        let mut speed_radps = [0.0; MAX_ROTORS];
        for (i, r) in vehicle.active_rotors().iter().enumerate() {
            position_m[i] = r.position_m.raw().cast::<f64>();
            yaw_sign[i] = f64::from(r.spin.yaw_sign());
            speed_radps[i] = initial_speed_radps;
        }
        Self {
            motor: vehicle.motor,
            count,
            thrust_coeff_n_s2: f64::from(vehicle.motor.thrust_coeff_n_s2),
            torque_per_thrust_m: f64::from(vehicle.motor.torque_per_thrust_m),
            position_m,
            yaw_sign,
            speed_radps,
        }
    }

    /// Number of rotors in use.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Current speeds [rad/s].
    pub fn speeds_radps(&self) -> &RotorSpeeds {
        &self.speed_radps
    }

    /// Sets the current speeds (slots past the rotor count are forced to zero).
    pub fn set_speeds_radps(&mut self, speeds: &RotorSpeeds) {
        for (i, (o, s)) in self.speed_radps.iter_mut().zip(speeds).enumerate() {
            *o = if i < self.count { s.max(0.0) } else { 0.0 };
        }
    }

    /// Steady-state target speeds for `cmd`, and how many throttles were not finite. A disarmed
    /// command targets zero; a non-finite throttle is taken as `0` (idle while armed).
    pub fn target_speeds(&self, cmd: &RotorCommands) -> (RotorSpeeds, u32) {
        let mut target = [0.0; MAX_ROTORS];
        let mut invalid = 0;
        for (t, u) in target.iter_mut().zip(&cmd.throttle).take(self.count) {
            let u = if u.is_finite() {
                *u
            } else {
                invalid += 1;
                0.0
            };
            if cmd.armed {
                *t = f64::from(self.motor.steady_speed_radps(u));
            }
        }
        (target, invalid)
    }

    /// Thrust of one rotor at `omega_radps`: `c_T·ω²` [N].
    pub fn thrust_n(&self, omega_radps: f64) -> f64 {
        self.thrust_coeff_n_s2 * omega_radps * omega_radps
    }

    /// The wrench of all rotors at `speeds`.
    pub fn wrench(&self, speeds: &RotorSpeeds) -> RotorWrench {
        let mut w = RotorWrench::default();
        let rotors = self.position_m.iter().zip(&self.yaw_sign).zip(speeds).take(self.count);
        for ((r, s), omega) in rotors {
            let t = self.thrust_n(*omega);
            w.thrust_n += t;
            // r × (0, 0, T) = (r_y·T, −r_x·T, 0), plus the reaction torque about z.
            w.torque_body_nm += Vector3::new(r.y * t, -r.x * t, s * self.torque_per_thrust_m * t);
            w.speed_sum_radps += omega;
        }
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use cyb_core::time::TimeUs;

    #[test]
    fn thrust_agrees_with_the_core_model() {
        let v = VehicleParams::reference();
        let r = Rotors::new(&v, 0.0);
        for omega in [0.0f32, 150.0, 1200.0, 3360.0] {
            assert_relative_eq!(
                r.thrust_n(f64::from(omega)),
                f64::from(v.motor.thrust_n(omega)),
                max_relative = 1e-6
            );
        }
    }

    #[test]
    fn left_rotors_faster_roll_right_side_down_positive_x_torque() {
        // FLU: more thrust on the left (+y) rotors gives a positive torque about body x.
        let v = VehicleParams::reference();
        let r = Rotors::new(&v, 0.0);
        let mut s = [1000.0; MAX_ROTORS];
        for (i, rotor) in v.active_rotors().iter().enumerate() {
            if rotor.position_m.y() > 0.0 {
                s[i] = 1100.0;
            }
        }
        let w = r.wrench(&s);
        assert!(w.torque_body_nm.x > 0.0);
        assert_relative_eq!(w.torque_body_nm.y, 0.0, epsilon = 1e-12);
        assert_relative_eq!(w.torque_body_nm.z, 0.0, epsilon = 1e-12);
    }

    #[test]
    fn disarmed_targets_zero_and_nan_is_counted() {
        let v = VehicleParams::reference();
        let r = Rotors::new(&v, 0.0);
        let mut cmd = RotorCommands::disarmed(TimeUs(0));
        cmd.throttle[0] = 0.5;
        assert_eq!(r.target_speeds(&cmd).0, [0.0; MAX_ROTORS]);
        cmd.armed = true;
        cmd.throttle[1] = f32::NAN;
        let (t, invalid) = r.target_speeds(&cmd);
        assert_eq!(invalid, 1);
        assert_relative_eq!(t[1], f64::from(v.motor.omega_idle_radps));
        assert!(t[0] > t[1]);
        assert_eq!(t[4], 0.0);
    }
}
