//! The learned outer controller: a policy file's network behind [`OuterController`].
//!
//! Each update computes the features ([`super::features`]) of the estimate against the plan from
//! the sampler's progress, evaluates the policy, adds its prior (the geometric controller's
//! command for a residual policy, [`super::Prior`]), and commands `T = m·y₀`, `ω = (y₁, y₂, y₃)`,
//! clamped to the vehicle's limits (collective thrust `[n·T_min, T_max]`, body rates
//! `±max_body_rate_radps`). The angular-acceleration feed-forward is the prior's (zero without
//! one): the policy outputs none. It samples the reference spatially, as MPCTC (the controller it was
//! trained to imitate) does.
//!
//! Guards, as for the MPC:
//! - a non-finite state or reference is [`ControlFault::NonFiniteInput`];
//! - a vehicle farther from the reference than the training data ever was
//!   ([`PolicyHeader::max_position_error_m`]) is [`ControlFault::OutOfEnvelope`]: the network's
//!   answer there is an extrapolation, so the stack flies the geometric fallback for that step
//!   (and the outer-failure failsafe acts after `FS_OUTER_FAULTS` such steps in a row);
//! - a non-finite output latches [`ControlFault::NonFiniteOutput`] until [`OuterController::reset`].
//!
//! [`PolicyHeader::max_position_error_m`]: super::PolicyHeader::max_position_error_m

use super::features::{features, position_error_m};
use super::policy_file::{NnPolicy, Prior};
use crate::control::outer::{GeometricController, GeometricGains};
use crate::frames::Vec3;
use crate::graph::{ControlFault, OuterController, ReferenceSampling, Trajectory};
use crate::types::{Reference, ThrustRates, VehicleState};
use crate::vehicle::VehicleParams;

/// The `nn` outer loop.
#[derive(Clone, Debug)]
pub struct NnController {
    vehicle: VehicleParams,
    policy: NnPolicy,
    geometric: GeometricController,
    latched: Option<ControlFault>,
}

impl NnController {
    /// A controller flying `policy` on `vehicle`; a residual policy's geometric prior uses `gains`.
    pub fn new(vehicle: VehicleParams, gains: GeometricGains, policy: NnPolicy) -> Self {
        let geometric = GeometricController::new(vehicle, gains);
        Self { vehicle, policy, geometric, latched: None }
    }

    /// A controller flying the policy baked into this build ([`super::baked_policy`]).
    pub fn baked(vehicle: VehicleParams, gains: GeometricGains) -> Result<Self, super::PolicyError> {
        Ok(Self::new(vehicle, gains, super::baked_policy()?))
    }

    /// Replaces the prior's gains (the stack's geometric gains follow the inner loop).
    pub fn set_geometric_gains(&mut self, gains: GeometricGains) {
        self.geometric.set_gains(gains);
    }

    /// The policy flown.
    pub fn policy(&self) -> &NnPolicy {
        &self.policy
    }

    /// Replaces the policy (a file loaded at run time), keeping nothing of the old one's state.
    pub fn set_policy(&mut self, policy: NnPolicy) {
        self.policy = policy;
        self.reset();
    }

    /// The fault latched, if the controller has given up.
    pub fn latched_fault(&self) -> Option<ControlFault> {
        self.latched
    }
}

impl OuterController for NnController {
    fn update(
        &mut self,
        state: &VehicleState,
        reference: &Reference,
        plan: &dyn Trajectory,
    ) -> Result<ThrustRates, ControlFault> {
        if let Some(fault) = self.latched {
            return Err(fault);
        }
        if !state.is_finite() || !reference.is_finite() {
            return Err(ControlFault::NonFiniteInput);
        }
        let x = features(state, reference, plan);
        if position_error_m(&x) > self.policy.header.max_position_error_m {
            return Err(ControlFault::OutOfEnvelope);
        }
        let mut y = self.policy.infer(&x);
        // The angular-acceleration feed-forward is the prior's (the policy does not output one).
        let mut accel = Vec3::zeros();
        if self.policy.header.prior == Prior::Geometric {
            let g = self.geometric.update(state, reference, plan)?;
            let rate = g.body_rate_radps.raw();
            let base = [g.collective_thrust_n / self.vehicle.mass_kg, rate.x, rate.y, rate.z];
            y.iter_mut().zip(base).for_each(|(y, b)| *y += b);
            accel = g.body_accel_radps2;
        }
        if !y.iter().all(|v| v.is_finite()) {
            self.latched = Some(ControlFault::NonFiniteOutput);
            return Err(ControlFault::NonFiniteOutput);
        }
        let v = &self.vehicle;
        let thrust_n = (v.mass_kg * y[0])
            .clamp(v.rotor_count as f32 * v.motor.min_thrust_n(), v.max_collective_thrust_n());
        let rate = Vec3::new(y[1], y[2], y[3]).clamp_abs(&v.max_body_rate_radps);
        Ok(ThrustRates {
            time: reference.time,
            collective_thrust_n: thrust_n,
            body_rate_radps: rate,
            body_accel_radps2: accel,
        })
    }

    fn reset(&mut self) {
        self.latched = None;
        self.geometric.reset();
    }

    fn sampling(&self) -> ReferenceSampling {
        ReferenceSampling::Spatial
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::mlp::Activation;
    use crate::control::outer::nn::policy_file::tests::random_policy;
    use crate::frames::Attitude;
    use crate::time::TimeUs;
    use crate::types::FlatOutput;

    /// A point held at 1 m.
    struct Point;
    impl Trajectory for Point {
        fn duration_s(&self) -> f32 {
            5.0
        }
        fn evaluate(&self, _t: f32) -> FlatOutput {
            FlatOutput::hover(Vec3::new(0.0, 0.0, 1.0), 0.0)
        }
    }

    fn state_at(x_m: f32) -> VehicleState {
        VehicleState {
            time: TimeUs(1000),
            position_m: Vec3::new(x_m, 0.0, 1.0),
            velocity_mps: Vec3::zeros(),
            attitude: Attitude::identity(),
            body_rate_radps: Vec3::zeros(),
            acceleration_mps2: Vec3::zeros(),
        }
    }

    fn reference() -> Reference {
        Reference { time: TimeUs(1000), trajectory_time_s: 1.0, flat: Point.evaluate(1.0) }
    }

    #[test]
    fn the_command_is_the_policy_output_within_the_vehicle_limits() {
        let vehicle = VehicleParams::default();
        let mut p = random_policy(11, Activation::Tanh);
        // Output weights zero: y is the offset exactly.
        p.net.output.weights = [[0.0; super::super::HIDDEN2]; 4];
        p.net.output.bias = [0.0; 4];
        p.output_offset = [9.0, 0.5, -0.25, 0.1];
        let mut c = NnController::new(vehicle, GeometricGains::default(), p.clone());
        let cmd = c.update(&state_at(0.2), &reference(), &Point).expect("in the envelope");
        assert!((cmd.collective_thrust_n - 9.0 * vehicle.mass_kg).abs() < 1e-4);
        assert_eq!(cmd.body_rate_radps, Vec3::new(0.5, -0.25, 0.1));
        // Far beyond the limits: clamped.
        p.output_offset = [1e4, 1e3, -1e3, 1e3];
        c.set_policy(p);
        let cmd = c.update(&state_at(0.2), &reference(), &Point).unwrap();
        assert_eq!(cmd.collective_thrust_n, vehicle.max_collective_thrust_n());
        let max = vehicle.max_body_rate_radps;
        assert_eq!(cmd.body_rate_radps, Vec3::new(max.x, -max.y, max.z));
    }

    #[test]
    fn beyond_the_training_envelope_the_step_fails_without_latching() {
        let p = random_policy(12, Activation::Tanh); // max_position_error_m = 2
        let mut c = NnController::new(VehicleParams::default(), GeometricGains::default(), p);
        assert_eq!(c.update(&state_at(2.5), &reference(), &Point), Err(ControlFault::OutOfEnvelope));
        assert!(c.update(&state_at(1.5), &reference(), &Point).is_ok());
        let mut nan = state_at(0.0);
        nan.velocity_mps = Vec3::new(f32::NAN, 0.0, 0.0);
        assert_eq!(c.update(&nan, &reference(), &Point), Err(ControlFault::NonFiniteInput));
        assert_eq!(c.latched_fault(), None);
    }

    #[test]
    fn a_non_finite_output_latches_until_reset() {
        let mut p = random_policy(13, Activation::Relu);
        p.output_offset[2] = f32::INFINITY;
        p.output_scale[2] = 0.0;
        let mut c = NnController::new(VehicleParams::default(), GeometricGains::default(), p);
        assert_eq!(c.update(&state_at(0.0), &reference(), &Point), Err(ControlFault::NonFiniteOutput));
        assert_eq!(c.update(&state_at(0.0), &reference(), &Point), Err(ControlFault::NonFiniteOutput));
        c.reset();
        assert_eq!(c.latched_fault(), None);
    }

    #[test]
    fn the_baked_policy_loads() {
        let c = NnController::baked(VehicleParams::default(), GeometricGains::default())
            .expect("the baked policy parses");
        assert_eq!(c.policy().header.layer_sizes, super::super::LAYER_SIZES);
        assert_eq!(c.sampling(), ReferenceSampling::Spatial);
    }
}
