//! Rotors: command → speed lag, thrust, and the wrench they put on the body.
//!
//! Frames: rotor hubs at `r_i` in body FLU [m], relative to the body origin of the vehicle
//! description; the true centre of mass at `c` (zero unless a [`PlantErrors`] offset is set); thrust
//! along body +z. The model is the core's ([`cyb_core::vehicle`], evaluated here in `f64`), with the
//! plant's thrust scales `k_i` (1 unless set):
//!
//! ```text
//! ω_ss,i = MotorModel::steady_speed_radps(u_i)   if armed, else 0
//! ω̇_i    = (ω_ss,i − ω_i) / τ
//! T_i    = k_i · c_T · ω_i²                    (body +z)
//! τ      = Σ (r_i − c) × (0, 0, T_i)  +  Σ s_i · (k_m · T_i + I_r · ω̇_i) · e_z,   s_i = Spin::yaw_sign()
//! ```
//!
//! The reaction torque about z is the propeller's drag torque `k_m·T_i` plus the torque `I_r·ω̇_i`
//! that accelerates the rotor's own inertia: a rotor spinning up pushes the body the other way. It
//! vanishes in steady state (`ω = ω_ss`). The rotors' gyroscopic coupling with the body rate
//! (`ω_body × I_r·ω_i·e_z`) is not modelled.
//!
//! **Integration.** The command is held constant over a physics step (zero-order hold), so the lag
//! has the exact solution `ω(t₀+t) = ω_ss + (ω(t₀) − ω_ss)·e^{−t/τ}`. The rigid-body RK4 asks for the
//! rotor speeds at the stage offsets 0, h/2 and h ([`RkStage`]); [`RotorLag`] returns the exact speeds
//! there, and the state advances to the `t = h` value. The rotor speeds are therefore not part of the
//! RK4 state: they are integrated exactly, and the thrust and spin-up torque seen by every RK4 stage
//! are the ones at that stage's time (`ω̇` from the stage's speed and the step's target).

use crate::plant_errors::PlantErrors;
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
    /// `k_i · c_T` per rotor [N·s²/rad²].
    thrust_coeff_n_s2: [f64; MAX_ROTORS],
    torque_per_thrust_m: f64,
    rotor_inertia_kgm2: f64,
    time_constant_s: f64,
    /// `r_i − c`: hub relative to the true centre of mass, body FLU [m].
    lever_arm_m: [Vector3<f64>; MAX_ROTORS],
    yaw_sign: [f64; MAX_ROTORS],
    speed_radps: RotorSpeeds,
}

impl Rotors {
    /// The nominal rotors of `vehicle`, all spinning at `initial_speed_radps`.
    pub fn new(vehicle: &VehicleParams, initial_speed_radps: f64) -> Self {
        Self::with_plant_errors(vehicle, &PlantErrors::NONE, initial_speed_radps)
    }

    /// The rotors of `vehicle` as the plant has them (thrust scales, centre-of-mass offset), all
    /// spinning at `initial_speed_radps`. `errors` is assumed validated ([`PlantErrors::validate`]).
    pub fn with_plant_errors(
        vehicle: &VehicleParams,
        errors: &PlantErrors,
        initial_speed_radps: f64,
    ) -> Self {
        let count = vehicle.rotor_count.min(MAX_ROTORS);
        let c_t = f64::from(vehicle.motor.thrust_coeff_n_s2);
        let mut thrust_coeff_n_s2 = [0.0; MAX_ROTORS];
        let mut lever_arm_m = [Vector3::zeros(); MAX_ROTORS];
        let mut yaw_sign = [0.0; MAX_ROTORS];
        let mut speed_radps = [0.0; MAX_ROTORS];
        for (i, r) in vehicle.active_rotors().iter().enumerate() {
            thrust_coeff_n_s2[i] = errors.rotor_thrust_scale[i] * c_t;
            lever_arm_m[i] = r.position_m.raw().cast::<f64>() - errors.cog_offset_m;
            yaw_sign[i] = f64::from(r.spin.yaw_sign());
            speed_radps[i] = initial_speed_radps;
        }
        Self {
            motor: vehicle.motor,
            count,
            thrust_coeff_n_s2,
            torque_per_thrust_m: f64::from(vehicle.motor.torque_per_thrust_m),
            rotor_inertia_kgm2: f64::from(vehicle.motor.rotor_inertia_kgm2),
            time_constant_s: f64::from(vehicle.motor.time_constant_s),
            lever_arm_m,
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

    /// Thrust of rotor `index` at `omega_radps`: `k_i·c_T·ω²` [N]; zero for a rotor not in use.
    pub fn thrust_n(&self, index: usize, omega_radps: f64) -> f64 {
        self.thrust_coeff_n_s2.get(index).map_or(0.0, |c| c * omega_radps * omega_radps)
    }

    /// Speed derivative of the first-order lag, `ω̇ = (ω_ss − ω)/τ` [rad/s²].
    pub fn speed_rate_radps2(&self, omega_radps: f64, target_radps: f64) -> f64 {
        (target_radps - omega_radps) / self.time_constant_s
    }

    /// Mechanical power the motors put into their shafts at `speeds`, lagging towards `targets`
    /// [W]: `Σ max(0, (k_m·T_i + I_r·ω̇_i)·ω_i)`, the propeller's drag torque plus the torque that
    /// accelerates the rotor, times its speed. A rotor slowing down returns nothing (no
    /// regenerative braking).
    pub fn shaft_power_w(&self, speeds: &RotorSpeeds, targets: &RotorSpeeds) -> f64 {
        speeds
            .iter()
            .zip(targets)
            .take(self.count)
            .enumerate()
            .map(|(i, (omega, target))| {
                let torque_nm = self.torque_per_thrust_m * self.thrust_n(i, *omega)
                    + self.rotor_inertia_kgm2 * self.speed_rate_radps2(*omega, *target);
                (torque_nm * omega).max(0.0)
            })
            .sum()
    }

    /// The wrench of all rotors at `speeds`, each lagging towards its steady speed in `targets`
    /// (which sets `ω̇_i` and so the spin-up torque; `targets == speeds` is steady state).
    pub fn wrench(&self, speeds: &RotorSpeeds, targets: &RotorSpeeds) -> RotorWrench {
        let mut w = RotorWrench::default();
        let rotors = self.lever_arm_m.iter().zip(&self.yaw_sign).zip(speeds.iter().zip(targets));
        for (i, ((r, s), (omega, target))) in rotors.take(self.count).enumerate() {
            let t = self.thrust_n(i, *omega);
            let spin_up_nm = self.rotor_inertia_kgm2 * self.speed_rate_radps2(*omega, *target);
            w.thrust_n += t;
            // r × (0, 0, T) = (r_y·T, −r_x·T, 0), plus the reaction torque about z.
            w.torque_body_nm +=
                Vector3::new(r.y * t, -r.x * t, s * (self.torque_per_thrust_m * t + spin_up_nm));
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
    use cyb_core::vehicle::Spin;

    #[test]
    fn thrust_agrees_with_the_core_model() {
        let v = VehicleParams::reference();
        let r = Rotors::new(&v, 0.0);
        for omega in [0.0f32, 150.0, 1200.0, 3360.0] {
            assert_relative_eq!(
                r.thrust_n(0, f64::from(omega)),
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
        let w = r.wrench(&s, &s);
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

    /// Throttles of a hover-like command with the CW rotors (`Spin::Cw`) raised by `du`.
    fn cw_step(v: &VehicleParams, u: f32, du: f32) -> RotorCommands {
        let mut cmd = RotorCommands { time: TimeUs(0), armed: true, ..Default::default() };
        for (t, rotor) in cmd.throttle.iter_mut().zip(v.active_rotors()) {
            *t = if rotor.spin == Spin::Cw { u + du } else { u };
        }
        cmd
    }

    #[test]
    fn a_cw_spin_up_pushes_the_body_plus_z_by_rotor_inertia_times_speed_rate() {
        let v = VehicleParams::reference();
        let omega0 = f64::from(v.motor.steady_speed_radps(0.4));
        let r = Rotors::new(&v, omega0);
        let speeds = *r.speeds_radps();
        let (target, _) = r.target_speeds(&cw_step(&v, 0.4, 0.2));
        let drag_only = r.wrench(&speeds, &speeds);
        let stepped = r.wrench(&speeds, &target);
        // At the instant of the step the speeds (so thrust and drag torque) have not moved yet.
        assert_eq!(stepped.thrust_n, drag_only.thrust_n);
        assert_relative_eq!(drag_only.torque_body_nm.z, 0.0, epsilon = 1e-12);
        let tau_s = f64::from(v.motor.time_constant_s);
        let i_r = f64::from(v.motor.rotor_inertia_kgm2);
        let expected_nm: f64 = v
            .active_rotors()
            .iter()
            .zip(&target)
            .filter(|(rotor, _)| rotor.spin == Spin::Cw)
            .map(|(_, w_ss)| i_r * (w_ss - omega0) / tau_s)
            .sum();
        assert!(expected_nm > 1e-3, "the step must be substantial: {expected_nm} N·m");
        let extra = stepped.torque_body_nm - drag_only.torque_body_nm;
        assert_relative_eq!(extra.z, expected_nm, max_relative = 1e-12);
        assert_relative_eq!(extra.x, 0.0, epsilon = 1e-15);
        assert_relative_eq!(extra.y, 0.0, epsilon = 1e-15);
    }

    #[test]
    fn the_spin_up_torque_vanishes_at_steady_state() {
        let mut v = VehicleParams::reference();
        let (target, _) = Rotors::new(&v, 0.0).target_speeds(&cw_step(&v, 0.4, 0.2));
        let mut r = Rotors::new(&v, 0.0);
        r.set_speeds_radps(&target);
        let with_inertia = r.wrench(&target, &target);
        v.motor.rotor_inertia_kgm2 = 0.0;
        let mut r0 = Rotors::new(&v, 0.0);
        r0.set_speeds_radps(&target);
        assert_eq!(with_inertia, r0.wrench(&target, &target));
        // CW rotors faster: the drag torque alone is +z.
        assert!(with_inertia.torque_body_nm.z > 0.0);
    }

    #[test]
    fn thrust_scale_scales_one_rotor_s_thrust_and_drag_torque() {
        let v = VehicleParams::reference();
        let mut errors = PlantErrors::NONE;
        errors.rotor_thrust_scale[1] = 0.85;
        let nominal = Rotors::new(&v, 0.0);
        let weak = Rotors::with_plant_errors(&v, &errors, 0.0);
        let one = |i: usize| {
            let mut s = [0.0; MAX_ROTORS];
            s[i] = 2000.0;
            s
        };
        let (n1, w1) = (nominal.wrench(&one(1), &one(1)), weak.wrench(&one(1), &one(1)));
        assert_relative_eq!(w1.thrust_n, 0.85 * n1.thrust_n, max_relative = 1e-12);
        assert_relative_eq!(w1.torque_body_nm, n1.torque_body_nm * 0.85, max_relative = 1e-12);
        // Its speed (and so rotor drag) is unchanged; the other rotors are untouched.
        assert_eq!(w1.speed_sum_radps, n1.speed_sum_radps);
        assert_eq!(weak.wrench(&one(0), &one(0)), nominal.wrench(&one(0), &one(0)));
    }

    #[test]
    fn a_cog_offset_adds_the_torque_of_the_thrust_about_the_true_centre_of_mass() {
        let v = VehicleParams::reference();
        let c = Vector3::new(0.01, -0.004, 0.02);
        let errors = PlantErrors { cog_offset_m: c, ..PlantErrors::NONE };
        let shifted = Rotors::with_plant_errors(&v, &errors, 0.0);
        let nominal = Rotors::new(&v, 0.0);
        let s = [1900.0, 2100.0, 2000.0, 1800.0, 0.0, 0.0, 0.0, 0.0];
        let (w, n) = (shifted.wrench(&s, &s), nominal.wrench(&s, &s));
        // Σ (r_i − c) × T_i·e_z = Σ r_i × T_i·e_z − c × (0, 0, ΣT).
        let expected = n.torque_body_nm - c.cross(&Vector3::new(0.0, 0.0, n.thrust_n));
        assert_relative_eq!(w.torque_body_nm, expected, epsilon = 1e-12);
        assert_eq!(w.thrust_n, n.thrust_n);
    }
}
