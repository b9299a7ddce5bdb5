//! Outer commands that need no position: the last-resort levelling hover, and the failsafe descent
//! on attitude and vertical speed alone.
//!
//! Both level the vehicle keeping its heading: with `q_e = q̂⁻¹ ⊗ q_level` (sign fixed so that
//! `w ≥ 0`), the body rates are `ω = 2 k (q_e,x, q_e,y, 0)`, clamped to the vehicle's limits.
//! The descent also controls the vertical speed, which the estimator keeps observable without
//! position fixes (barometer, accelerometer):
//!
//! ```text
//! T = m (g + k_v (v_z,ref − v̂_z)) / max(cos θ, 0.5),   clamped to [0.3, 1.5] m g
//! ```

use crate::frames::{Attitude, Vec3};
use crate::time::TimeUs;
use crate::types::{ThrustRates, VehicleState};
use crate::vehicle::VehicleParams;

/// Gain of the levelling [1/s].
const LEVEL_GAIN_PER_S: f32 = 6.0;

/// Gain of the descent's vertical-speed loop [1/s].
const DESCENT_GAIN_PER_S: f32 = 2.5;

/// Body rates that level the vehicle, keeping its heading (module docs).
fn level_rates(vehicle: &VehicleParams, state: &VehicleState) -> Vec3<crate::frames::Body> {
    let level = Attitude::from_euler_rad(0.0, 0.0, state.attitude.yaw_rad());
    let q_e = state.attitude.0.inverse() * level.0;
    let sign = if q_e.w >= 0.0 { 1.0 } else { -1.0 };
    let rate = Vec3::new(q_e.i, q_e.j, 0.0) * (2.0 * sign * LEVEL_GAIN_PER_S);
    if rate.is_finite() { rate.clamp_abs(&vehicle.max_body_rate_radps) } else { Vec3::zeros() }
}

/// The last-resort outer command: level at hover thrust. When the state itself is unusable it
/// holds zero rates.
pub(crate) fn level_hover(vehicle: &VehicleParams, state: &VehicleState, now: TimeUs) -> ThrustRates {
    ThrustRates {
        time: now,
        collective_thrust_n: vehicle.weight_n(),
        body_rate_radps: level_rates(vehicle, state),
        body_accel_radps2: Vec3::zeros(),
    }
}

/// Descends level at `speed_mps` on attitude and vertical speed alone (module docs).
pub(crate) fn level_descent(
    vehicle: &VehicleParams,
    state: &VehicleState,
    speed_mps: f32,
    now: TimeUs,
) -> ThrustRates {
    let g = crate::vehicle::GRAVITY_MPS2;
    let vz = state.velocity_mps.z();
    let accel = g + DESCENT_GAIN_PER_S * (-speed_mps.abs() - if vz.is_finite() { vz } else { 0.0 });
    let cos_tilt = libm::cosf(state.attitude.tilt_rad()).max(0.5);
    let thrust =
        (vehicle.mass_kg * accel / cos_tilt).clamp(0.3 * vehicle.weight_n(), 1.5 * vehicle.weight_n());
    ThrustRates {
        time: now,
        collective_thrust_n: if thrust.is_finite() { thrust } else { vehicle.weight_n() },
        body_rate_radps: level_rates(vehicle, state),
        body_accel_radps2: Vec3::zeros(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state(vz: f32, roll_rad: f32) -> VehicleState {
        VehicleState {
            velocity_mps: Vec3::new(3.0, 0.0, vz),
            attitude: Attitude::from_euler_rad(roll_rad, 0.0, 0.5),
            ..VehicleState::default()
        }
    }

    #[test]
    fn the_descent_pushes_the_vertical_speed_to_its_target_and_levels() {
        let v = VehicleParams::reference();
        let w = v.weight_n();
        let at_target = level_descent(&v, &state(-0.7, 0.0), 0.7, TimeUs(0));
        assert!((at_target.collective_thrust_n - w).abs() < 1e-3 * w, "{at_target:?}");
        let too_fast = level_descent(&v, &state(-2.0, 0.0), 0.7, TimeUs(0));
        assert!(too_fast.collective_thrust_n > 1.2 * w);
        let climbing = level_descent(&v, &state(1.0, 0.0), 0.7, TimeUs(0));
        assert!(climbing.collective_thrust_n < 0.7 * w);
        let rolled = level_descent(&v, &state(-0.7, 0.4), 0.7, TimeUs(0));
        assert!(rolled.body_rate_radps.x() < -0.5, "rolls back to level: {rolled:?}");
        assert!(rolled.collective_thrust_n > w, "tilted, more thrust holds the same vertical speed");
        let nan = level_descent(&v, &state(f32::NAN, 0.0), 0.7, TimeUs(0));
        assert!(nan.collective_thrust_n.is_finite() && nan.body_rate_radps.is_finite());
    }
}
