//! The 6-DOF rigid body and its RK4 integrator.
//!
//! Frames: position `p` and velocity `v` in the world (ENU, z up) [m, m/s]; attitude `q` rotates body
//! (FLU) vectors into the world; angular rate `ω` in body axes [rad/s]. Equations of motion, with the
//! external loads `F` (world, gravity excluded) and `τ` (body) supplied per evaluation:
//!
//! ```text
//! ṗ = v
//! v̇ = F/m − g·e_z
//! q̇ = ½ · q ⊗ (0, ω)
//! J·ω̇ = τ − ω × (J·ω),   J = diag(Jx, Jy, Jz)
//! ```
//!
//! [`RigidBody::step_rk4`] takes one classic fourth-order Runge–Kutta step. Stage quaternions are
//! kept un-normalised inside the step (so that the method stays fourth order) but handed to the load
//! function normalised; the result is renormalised once at the end of every step.

use cyb_core::vehicle::VehicleParams;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Standard gravity, the core's value widened to `f64` [m/s²].
pub const GRAVITY_MPS2: f64 = cyb_core::vehicle::GRAVITY_MPS2 as f64;

/// Mass and principal inertia of the body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    /// Mass [kg].
    pub mass_kg: f64,
    /// Principal moments of inertia about body x, y, z [kg·m²].
    pub inertia_kgm2: Vector3<f64>,
}

impl MassProperties {
    /// From the core's vehicle description.
    pub fn from_vehicle(v: &VehicleParams) -> Self {
        Self { mass_kg: f64::from(v.mass_kg), inertia_kgm2: v.inertia_kgm2.cast::<f64>() }
    }
}

/// Kinematic state of the rigid body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidBodyState {
    /// Position of the centre of mass, world [m].
    pub position_m: Vector3<f64>,
    /// Velocity of the centre of mass, world [m/s].
    pub velocity_mps: Vector3<f64>,
    /// Attitude, body→world.
    pub attitude: UnitQuaternion<f64>,
    /// Angular rate w.r.t. the world, body axes [rad/s].
    pub body_rate_radps: Vector3<f64>,
}

impl Default for RigidBodyState {
    fn default() -> Self {
        Self {
            position_m: Vector3::zeros(),
            velocity_mps: Vector3::zeros(),
            attitude: UnitQuaternion::identity(),
            body_rate_radps: Vector3::zeros(),
        }
    }
}

/// External loads on the body at one instant, gravity excluded.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Loads {
    /// Total force, world [N].
    pub force_world_n: Vector3<f64>,
    /// Total torque about the centre of mass, body axes [N·m].
    pub torque_body_nm: Vector3<f64>,
}

/// Which RK4 evaluation a load request belongs to, by its time offset within the step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RkStage {
    /// Offset 0 (stage 1).
    Start,
    /// Offset h/2 (stages 2 and 3).
    Mid,
    /// Offset h (stage 4).
    End,
}

/// A stage point: the state with an un-normalised quaternion.
#[derive(Clone, Copy)]
struct Point {
    p: Vector3<f64>,
    v: Vector3<f64>,
    q: Quaternion<f64>,
    w: Vector3<f64>,
}

/// Time derivative of a [`Point`].
#[derive(Clone, Copy)]
struct Slope {
    p: Vector3<f64>,
    v: Vector3<f64>,
    q: Quaternion<f64>,
    w: Vector3<f64>,
}

impl Point {
    fn from_state(s: &RigidBodyState) -> Self {
        Self { p: s.position_m, v: s.velocity_mps, q: *s.attitude.quaternion(), w: s.body_rate_radps }
    }
    fn to_state(self) -> RigidBodyState {
        RigidBodyState {
            position_m: self.p,
            velocity_mps: self.v,
            attitude: UnitQuaternion::new_normalize(self.q),
            body_rate_radps: self.w,
        }
    }
    fn advanced(&self, k: &Slope, h: f64) -> Self {
        Self { p: self.p + k.p * h, v: self.v + k.v * h, q: self.q + k.q * h, w: self.w + k.w * h }
    }
}

/// Angular acceleration from Euler's equation: `ω̇ = J⁻¹·(τ − ω × J·ω)` [rad/s²].
pub fn angular_acceleration_radps2(
    inertia_kgm2: &Vector3<f64>,
    body_rate_radps: &Vector3<f64>,
    torque_body_nm: &Vector3<f64>,
) -> Vector3<f64> {
    let jw = inertia_kgm2.component_mul(body_rate_radps);
    (torque_body_nm - body_rate_radps.cross(&jw)).component_div(inertia_kgm2)
}

/// Linear acceleration of the centre of mass: `F/m − g·e_z`, world [m/s²].
pub fn linear_acceleration_mps2(mass_kg: f64, force_world_n: &Vector3<f64>) -> Vector3<f64> {
    force_world_n / mass_kg - Vector3::new(0.0, 0.0, GRAVITY_MPS2)
}

fn slope(m: &MassProperties, x: &Point, loads: &Loads) -> Slope {
    Slope {
        p: x.v,
        v: linear_acceleration_mps2(m.mass_kg, &loads.force_world_n),
        q: x.q * Quaternion::from_imag(x.w) * 0.5,
        w: angular_acceleration_radps2(&m.inertia_kgm2, &x.w, &loads.torque_body_nm),
    }
}

/// The rigid body: its state and the integrator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidBody {
    /// Current state.
    pub state: RigidBodyState,
    /// Mass and inertia.
    pub mass: MassProperties,
}

impl RigidBody {
    /// A body in `state`.
    pub fn new(state: RigidBodyState, mass: MassProperties) -> Self {
        Self { state, mass }
    }

    /// Advances the state by `dt_s` with one RK4 step. `loads` is called four times, with the stage
    /// state (attitude normalised) and the stage's time offset.
    pub fn step_rk4<F>(&mut self, dt_s: f64, mut loads: F)
    where
        F: FnMut(&RigidBodyState, RkStage) -> Loads,
    {
        let m = self.mass;
        let x0 = Point::from_state(&self.state);
        let h = dt_s;
        let k1 = slope(&m, &x0, &loads(&self.state, RkStage::Start));
        let x1 = x0.advanced(&k1, 0.5 * h);
        let k2 = slope(&m, &x1, &loads(&x1.to_state(), RkStage::Mid));
        let x2 = x0.advanced(&k2, 0.5 * h);
        let k3 = slope(&m, &x2, &loads(&x2.to_state(), RkStage::Mid));
        let x3 = x0.advanced(&k3, h);
        let k4 = slope(&m, &x3, &loads(&x3.to_state(), RkStage::End));
        let s = h / 6.0;
        let x = Point {
            p: x0.p + (k1.p + (k2.p + k3.p) * 2.0 + k4.p) * s,
            v: x0.v + (k1.v + (k2.v + k3.v) * 2.0 + k4.v) * s,
            q: x0.q + (k1.q + (k2.q + k3.q) * 2.0 + k4.q) * s,
            w: x0.w + (k1.w + (k2.w + k3.w) * 2.0 + k4.w) * s,
        };
        self.state = x.to_state();
    }

    /// Kinetic energy, translational plus rotational: `½·m·|v|² + ½·ωᵀ·J·ω` [J].
    pub fn kinetic_energy_j(&self) -> f64 {
        let s = &self.state;
        0.5 * self.mass.mass_kg * s.velocity_mps.norm_squared()
            + 0.5 * s.body_rate_radps.dot(&self.mass.inertia_kgm2.component_mul(&s.body_rate_radps))
    }

    /// Angular momentum about the centre of mass in world axes: `q · (J·ω)` [kg·m²/s].
    pub fn angular_momentum_world(&self) -> Vector3<f64> {
        let s = &self.state;
        s.attitude * self.mass.inertia_kgm2.component_mul(&s.body_rate_radps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn constant_rate_about_one_axis_integrates_to_the_exact_rotation() {
        let mass = MassProperties { mass_kg: 1.0, inertia_kgm2: Vector3::new(1.0, 2.0, 3.0) };
        let mut b = RigidBody::new(
            RigidBodyState { body_rate_radps: Vector3::new(0.0, 0.0, 2.0), ..Default::default() },
            mass,
        );
        for _ in 0..1000 {
            b.step_rk4(1e-3, |_, _| Loads {
                force_world_n: Vector3::new(0.0, 0.0, GRAVITY_MPS2),
                ..Default::default()
            });
        }
        let exact = UnitQuaternion::from_euler_angles(0.0, 0.0, 2.0);
        assert_relative_eq!(b.state.attitude.angle_to(&exact), 0.0, epsilon = 1e-9);
        assert_relative_eq!(b.state.position_m.norm(), 0.0, epsilon = 1e-12);
    }
}
