//! Aerodynamic drag on the airframe, from the core's coefficients ([`VehicleParams`]).
//!
//! Frames: the air-relative velocity in body FLU, `v_a = qᵀ·(v − w)` with `v` the vehicle's and `w` the
//! wind's world velocity [m/s]. Both forces act at the centre of mass (no torque), in body axes [N]:
//!
//! ```text
//! rotor drag  F_rd = −(k_rd,x·v_a,x, k_rd,y·v_a,y, 0) · Σ ω_i
//! body drag   F_bd = −c_bd ⊙ v_a · |v_a|
//! ```

use cyb_core::vehicle::VehicleParams;
use nalgebra::Vector3;

/// Linear rotor drag plus quadratic body drag.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DragModel {
    enabled: bool,
    rotor_drag_coeff: [f64; 2],
    body_drag_coeff: Vector3<f64>,
}

impl DragModel {
    /// The drag of `vehicle`; with `enabled = false` every force is zero.
    pub fn new(vehicle: &VehicleParams, enabled: bool) -> Self {
        Self {
            enabled,
            rotor_drag_coeff: vehicle.rotor_drag_coeff.map(f64::from),
            body_drag_coeff: vehicle.body_drag_coeff.cast::<f64>(),
        }
    }

    /// True when drag is simulated.
    pub fn enabled(&self) -> bool {
        self.enabled
    }

    /// Total drag force in body axes [N], for the body-frame air velocity and the rotor-speed sum.
    pub fn force_body_n(
        &self,
        air_velocity_body_mps: &Vector3<f64>,
        rotor_speed_sum_radps: f64,
    ) -> Vector3<f64> {
        if !self.enabled {
            return Vector3::zeros();
        }
        let v = air_velocity_body_mps;
        let rotor = Vector3::new(
            -self.rotor_drag_coeff[0] * v.x * rotor_speed_sum_radps,
            -self.rotor_drag_coeff[1] * v.y * rotor_speed_sum_radps,
            0.0,
        );
        let body = -self.body_drag_coeff.component_mul(v) * v.norm();
        rotor + body
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drag_opposes_the_air_velocity_and_does_no_positive_work() {
        let d = DragModel::new(&VehicleParams::reference(), true);
        for v in [Vector3::new(3.0, -1.0, 0.5), Vector3::new(-10.0, 4.0, -2.0)] {
            let f = d.force_body_n(&v, 4000.0);
            assert!(f.dot(&v) < 0.0);
        }
        assert_eq!(d.force_body_n(&Vector3::zeros(), 4000.0), Vector3::zeros());
        let off = DragModel::new(&VehicleParams::reference(), false);
        assert_eq!(off.force_body_n(&Vector3::new(5.0, 5.0, 5.0), 4000.0), Vector3::zeros());
    }

    #[test]
    fn rotor_drag_is_linear_in_speed_and_rotor_sum() {
        let d = DragModel::new(&VehicleParams::reference(), true);
        // Small speed: body drag (quadratic) negligible against rotor drag.
        let f1 = d.force_body_n(&Vector3::new(1e-3, 0.0, 0.0), 4000.0);
        let f2 = d.force_body_n(&Vector3::new(2e-3, 0.0, 0.0), 4000.0);
        assert!((f2.x / f1.x - 2.0).abs() < 1e-3);
        let f3 = d.force_body_n(&Vector3::new(1e-3, 0.0, 0.0), 8000.0);
        assert!((f3.x / f1.x - 2.0).abs() < 1e-3);
    }
}
