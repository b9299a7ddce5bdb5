//! Geometric SE(3) tracking with differential-flatness feed-forward: the baseline outer loop and the
//! safe fallback.
//!
//! Frames: world ENU, body FLU. With `e_p = p − p_ref`, `e_v = v − v_ref`:
//!
//! 1. desired thrust acceleration
//!    `f_des = a_ref − K_p e_p − K_v e_v − K_i ∫e_p + g e_z − a_drag(v_ref)`,
//!    where `a_drag` is the vehicle's modelled rotor and body drag (so the feed-forward cancels it);
//!    the tilt of `f_des` is limited to [`GeometricGains::max_tilt_rad`] (π by default: Split-S
//!    manoeuvres fly inverted);
//! 2. collective thrust `T = m (f_des · z_b + c τ_m j_ref · f̂_ff)`: projected on the current body
//!    z axis, plus the motor-lag lead [`GeometricGains::thrust_lag_compensation`] (`c`, off in the
//!    standard gains), where `f_ff = a_ref + g e_z` and `τ_m` is the motor time constant;
//! 3. desired attitude `R_des` from `z_des = f_des/‖f_des‖` and the reference yaw (tilt_yaw map);
//! 4. body rates `ω = ω_ff + 2 K_R ⊙ sign(q_e,w) q_e,xyz` with the attitude error
//!    `q_e = q⁻¹ ⊗ q_des` (body frame), and `ω_ff` the flatness rates rotated into the current body.

use super::GeometricGains;
use crate::control::flatness::{MIN_THRUST_ACCEL_MPS2, attitude_from_thrust_axis, flat_to_attitude};
use crate::frames::{Body, Vec3, World};
use crate::graph::{ControlFault, OuterController, Trajectory};
use crate::types::{Reference, ThrustRates, VehicleState};
use crate::vehicle::{GRAVITY_MPS2, VehicleParams};
use nalgebra::Vector3;

/// The geometric tracking controller (see the module docs for the law).
#[derive(Clone, Copy, Debug)]
pub struct GeometricController {
    gains: GeometricGains,
    vehicle: VehicleParams,
    integral_m_s: Vec3<World>,
    last_time: Option<crate::time::TimeUs>,
}

impl GeometricController {
    /// A controller for `vehicle` with `gains`.
    pub fn new(vehicle: VehicleParams, gains: GeometricGains) -> Self {
        Self { gains, vehicle, integral_m_s: Vec3::zeros(), last_time: None }
    }

    /// The gains in use.
    pub fn gains(&self) -> &GeometricGains {
        &self.gains
    }

    /// Replaces the gains (integrator kept).
    pub fn set_gains(&mut self, gains: GeometricGains) {
        self.gains = gains;
    }

    /// Modelled drag acceleration at world velocity `v` for attitude `state` and collective thrust
    /// `thrust_n` [m/s²] (negative along the motion).
    fn drag_accel(&self, v: &Vec3<World>, state: &VehicleState, thrust_n: f32) -> Vec3<World> {
        let veh = &self.vehicle;
        let v_b = state.attitude.to_body(v);
        let n = veh.rotor_count.max(1) as f32;
        let omega_sum = n * veh.motor.speed_for_thrust_radps(thrust_n / n);
        let [kx, ky] = veh.rotor_drag_coeff;
        let speed = v_b.norm();
        let f_b = Vec3::<Body>::new(
            -kx * v_b.x() * omega_sum - veh.body_drag_coeff.x * v_b.x() * speed,
            -ky * v_b.y() * omega_sum - veh.body_drag_coeff.y * v_b.y() * speed,
            -veh.body_drag_coeff.z * v_b.z() * speed,
        );
        state.attitude.to_world(&f_b) * (1.0 / veh.mass_kg)
    }

    /// Limits the tilt of `f` (its angle from world up) to `max_tilt`, keeping its azimuth and
    /// norm, and its norm to at least [`MIN_THRUST_ACCEL_MPS2`]. `max_tilt ≥ π` allows any
    /// direction, inverted flight included.
    fn limit_tilt(f: Vec3<World>, max_tilt: f32) -> Vec3<World> {
        let norm = f.norm();
        let Some(dir) = f.try_normalize(1e-6) else {
            return Vec3::new(0.0, 0.0, MIN_THRUST_ACCEL_MPS2);
        };
        let norm = norm.max(MIN_THRUST_ACCEL_MPS2);
        let tilt = libm::acosf(dir.z().clamp(-1.0, 1.0));
        if tilt <= max_tilt {
            return dir * norm;
        }
        let horizontal = libm::sqrtf(dir.x() * dir.x() + dir.y() * dir.y());
        let (hx, hy) =
            if horizontal > 1e-6 { (dir.x() / horizontal, dir.y() / horizontal) } else { (1.0, 0.0) };
        let (s, c) = (libm::sinf(max_tilt), libm::cosf(max_tilt));
        Vec3::new(hx * s, hy * s, c) * norm
    }
}

impl OuterController for GeometricController {
    fn update(
        &mut self,
        state: &VehicleState,
        reference: &Reference,
        _plan: &dyn Trajectory,
    ) -> Result<ThrustRates, ControlFault> {
        if !state.is_finite() || !reference.flat.is_finite() {
            return Err(ControlFault::NonFiniteInput);
        }
        let g = &self.gains;
        let r = &reference.flat;
        let dt = match self.last_time {
            Some(t) => state.time.secs_since(t).min(0.05),
            None => 0.0,
        };
        self.last_time = Some(state.time);

        let e_p = state.position_m - r.position_m;
        let e_v = state.velocity_mps - r.velocity_mps;
        // Integrate, then clamp the integral's acceleration contribution (anti-windup).
        self.integral_m_s += e_p * dt;
        let lim = g.integral_limit_mps2;
        let i_acc = self.integral_m_s.component_mul(&g.ki_per_s3);
        let clamped = i_acc.clamp_abs(&Vector3::new(lim, lim, lim));
        for axis in 0..3 {
            let k = g.ki_per_s3[axis];
            if k > 0.0 && clamped.raw()[axis] != i_acc.raw()[axis] {
                let mut raw = self.integral_m_s.into_raw();
                raw[axis] = clamped.raw()[axis] / k;
                self.integral_m_s = Vec3::from_raw(raw);
            }
        }

        let hover_thrust = self.vehicle.weight_n();
        let f_ff = r.acceleration_mps2 + Vec3::new(0.0, 0.0, GRAVITY_MPS2);
        let thrust_ff_n = self.vehicle.mass_kg * f_ff.norm();
        let drag = self.drag_accel(&r.velocity_mps, state, thrust_ff_n.max(hover_thrust * 0.2));
        let f_des = f_ff - e_p.component_mul(&g.kp_per_s2) - e_v.component_mul(&g.kv_per_s) - clamped
            + drag * (-g.drag_compensation);
        let f_des = Self::limit_tilt(f_des, g.max_tilt_rad);

        let z_b = state.attitude.thrust_axis_world();
        let max_t = self.vehicle.max_collective_thrust_n();
        // d‖f_ff‖/dt = j_ref · f̂_ff: the feed-forward collective's rate, led by the motor lag.
        let lead_mps2 = match f_ff.try_normalize(1e-3) {
            Some(f_hat) => {
                g.thrust_lag_compensation * self.vehicle.motor.time_constant_s * r.jerk_mps3.dot(&f_hat)
            }
            None => 0.0,
        };
        let thrust_n = (self.vehicle.mass_kg * (f_des.dot(&z_b) + lead_mps2)).clamp(0.0, max_t);

        let z_des = f_des.try_normalize(1e-3).ok_or(ControlFault::NonFiniteOutput)?;
        let q_des = attitude_from_thrust_axis(&z_des, r.yaw_rad).ok_or(ControlFault::NonFiniteOutput)?;

        // Feed-forward rates and angular acceleration of the reference, expressed in the current body.
        let (rate_ff, accel_ff) = match flat_to_attitude(r) {
            Some(fs) => {
                let rel = state.attitude.0.inverse() * fs.attitude.0;
                (
                    Vec3::<Body>::from_raw(rel * fs.body_rate_radps.raw()),
                    Vec3::<Body>::from_raw(rel * fs.body_accel_radps2.raw()),
                )
            }
            None => (Vec3::zeros(), Vec3::zeros()),
        };

        let q_e = state.attitude.0.inverse() * q_des.0;
        let sign = if q_e.w >= 0.0 { 1.0 } else { -1.0 };
        let e_att = Vector3::new(q_e.i, q_e.j, q_e.k) * (2.0 * sign);
        let rate = (rate_ff + Vec3::<Body>::from_raw(e_att.component_mul(&g.k_att_per_s)))
            .clamp_abs(&self.vehicle.max_body_rate_radps);

        let out = ThrustRates {
            time: state.time,
            collective_thrust_n: thrust_n,
            body_rate_radps: rate,
            body_accel_radps2: accel_ff,
        };
        if out.is_finite() { Ok(out) } else { Err(ControlFault::NonFiniteOutput) }
    }

    fn reset(&mut self) {
        self.integral_m_s = Vec3::zeros();
        self.last_time = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::PiecewisePolynomial;

    /// The geometric law never looks ahead; any plan will do.
    static NO_PLAN: PiecewisePolynomial = PiecewisePolynomial::new();
    use crate::frames::Attitude;
    use crate::types::FlatOutput;
    use approx::assert_relative_eq;

    fn hover_state() -> VehicleState {
        VehicleState { position_m: Vec3::new(0.0, 0.0, 1.0), ..VehicleState::default() }
    }

    #[test]
    fn hover_on_reference_commands_weight_and_no_rates() {
        let mut c = GeometricController::new(VehicleParams::reference(), GeometricGains::default());
        let r = Reference { flat: FlatOutput::hover(Vec3::new(0.0, 0.0, 1.0), 0.0), ..Reference::default() };
        let out = c.update(&hover_state(), &r, &NO_PLAN).unwrap();
        assert_relative_eq!(out.collective_thrust_n, 0.6 * GRAVITY_MPS2, epsilon = 1e-4);
        assert!(out.body_rate_radps.norm() < 1e-5);
    }

    #[test]
    fn position_error_east_tilts_towards_the_west() {
        // Vehicle 1 m east of the reference: it must pitch its thrust axis west, i.e. a negative
        // body-y rate for a nose-east vehicle (FLU: pitching nose up tilts thrust backwards).
        let mut c = GeometricController::new(VehicleParams::reference(), GeometricGains::default());
        let mut s = hover_state();
        s.position_m = Vec3::new(1.0, 0.0, 1.0);
        let r = Reference { flat: FlatOutput::hover(Vec3::new(0.0, 0.0, 1.0), 0.0), ..Reference::default() };
        let out = c.update(&s, &r, &NO_PLAN).unwrap();
        assert!(out.body_rate_radps.y() < -0.1, "{:?}", out.body_rate_radps);
        assert!(out.body_rate_radps.x().abs() < 1e-4);
    }

    #[test]
    fn lag_compensation_leads_the_collective_by_the_motor_time_constant() {
        // At hover with an upward jerk of 10 m/s³ the feed-forward collective grows at m·10 N/s;
        // the lead adds m·τ_m·10 N, and nothing when it is off.
        let vehicle = VehicleParams::reference();
        let mut flat = FlatOutput::hover(Vec3::new(0.0, 0.0, 1.0), 0.0);
        flat.jerk_mps3 = Vec3::new(0.0, 0.0, 10.0);
        let r = Reference { flat, ..Reference::default() };
        let off =
            GeometricController::new(vehicle, GeometricGains::default()).update(&hover_state(), &r, &NO_PLAN);
        let gains = GeometricGains { thrust_lag_compensation: 1.0, ..GeometricGains::default() };
        let on = GeometricController::new(vehicle, gains).update(&hover_state(), &r, &NO_PLAN);
        let lead = on.unwrap().collective_thrust_n - off.unwrap().collective_thrust_n;
        assert_relative_eq!(lead, vehicle.mass_kg * vehicle.motor.time_constant_s * 10.0, epsilon = 1e-4);
        // A horizontal jerk at hover turns the thrust but does not change its size: no lead.
        flat.jerk_mps3 = Vec3::new(10.0, -5.0, 0.0);
        let r = Reference { flat, ..Reference::default() };
        let off =
            GeometricController::new(vehicle, GeometricGains::default()).update(&hover_state(), &r, &NO_PLAN);
        let on = GeometricController::new(vehicle, gains).update(&hover_state(), &r, &NO_PLAN);
        let lead = on.unwrap().collective_thrust_n - off.unwrap().collective_thrust_n;
        assert!(lead.abs() < 1e-5, "{lead}");
    }

    #[test]
    fn matched_gains_follow_the_inner_loop() {
        use crate::variants::InnerKind;
        assert_eq!(GeometricGains::matched_to(InnerKind::Indi), GeometricGains::agile());
        assert_eq!(GeometricGains::matched_to(InnerKind::Pid), GeometricGains::default());
    }

    #[test]
    fn non_finite_state_is_a_fault_not_a_command() {
        let mut c = GeometricController::new(VehicleParams::reference(), GeometricGains::default());
        let mut s = hover_state();
        s.attitude = Attitude(nalgebra::UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
            f32::NAN,
            0.0,
            0.0,
            0.0,
        )));
        assert_eq!(c.update(&s, &Reference::default(), &NO_PLAN), Err(ControlFault::NonFiniteInput));
    }
}
