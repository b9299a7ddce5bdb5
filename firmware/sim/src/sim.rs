//! The simulator facade: one fixed physics step per call, truth and sensor samples out.
//!
//! Each [`Simulator::step`], over `h = 1/physics_rate` (whole microseconds):
//!
//! 1. rotor targets from the command (`MotorModel::steady_speed_radps`, zero when disarmed), scaled
//!    by any motor fault ([`crate::faults`]);
//! 2. wind advances one step (plus any gust fault);
//! 3. one RK4 step of the rigid body, the loads at each stage being rotor thrust and torque at the
//!    exact lag solution for that stage's time (the spin-up torque from that stage's `ω̇`), plus drag
//!    on the air-relative velocity, plus the plant's torque disturbance;
//! 4. rotor speeds advance to the end of the step (exact exponential);
//! 5. ground contact is resolved (clamp, impulse, friction, touchdown and crash records);
//! 6. the truth is refreshed: `p̈` = the free acceleration at the new state plus the floor's velocity
//!    change divided by `h`;
//! 7. the battery draws the step's current and takes the rotors' new shaft power
//!    ([`crate::battery`]);
//! 8. every sensor due at the new time samples the truth into its delay line.
//!
//! [`Simulator::poll_sensors`] hands out the samples due, after the active sensor faults changed
//! them; [`Simulator::faults_mut`] injects and clears faults.
//!
//! The plant is `config.vehicle` changed by `config.plant_errors` ([`crate::plant_errors`]): the body
//! has the true mass, the rotors the true thrust scales and lever arms about the true centre of mass.
//! Truth, energy and momentum are those of that plant.
//!
//! Nothing in a step allocates or panics.

use crate::aero::DragModel;
use crate::battery::Battery;
use crate::config::{ConfigError, SimConfig};
use crate::faults::FaultSet;
use crate::ground::{Crash, Ground, Touchdown};
use crate::rigid_body::{
    GRAVITY_MPS2, Loads, MassProperties, RigidBody, RigidBodyState, RkStage, linear_acceleration_mps2,
};
use crate::rotors::{RotorLag, RotorSpeeds, Rotors};
use crate::sensors::{SensorEvents, SensorSuite};
use crate::truth::Truth;
use crate::wind::WindModel;
use cyb_core::time::TimeUs;
use cyb_core::types::{RotorCommands, VehicleState};
use nalgebra::{UnitQuaternion, Vector3};

/// The simulated world: one vehicle, its air, its floor and its sensors.
#[derive(Clone, Debug)]
pub struct Simulator {
    config: SimConfig,
    period_us: u64,
    dt_s: f64,
    time: TimeUs,
    body: RigidBody,
    rotors: Rotors,
    lag: RotorLag,
    /// Steady speeds the rotors lag towards under the last command [rad/s].
    target_radps: RotorSpeeds,
    drag: DragModel,
    wind: WindModel,
    ground: Ground,
    sensors: SensorSuite,
    truth: Truth,
    battery: Battery,
    faults: FaultSet,
    invalid_throttle_count: u64,
}

/// Everything a load evaluation needs, borrowed from the simulator.
struct LoadModel<'a> {
    rotors: &'a Rotors,
    drag: &'a DragModel,
    wind_mps: Vector3<f64>,
    torque_disturbance_nm: Vector3<f64>,
}

impl LoadModel<'_> {
    /// Rotor thrust and torque plus drag and the torque disturbance at `state`, rotor speeds
    /// `speeds` lagging towards `targets`.
    fn loads(&self, state: &RigidBodyState, speeds: &RotorSpeeds, targets: &RotorSpeeds) -> (Loads, f64) {
        let rw = self.rotors.wrench(speeds, targets);
        let air_body_mps = state.attitude.inverse_transform_vector(&(state.velocity_mps - self.wind_mps));
        let force_body_n =
            Vector3::new(0.0, 0.0, rw.thrust_n) + self.drag.force_body_n(&air_body_mps, rw.speed_sum_radps);
        (
            Loads {
                force_world_n: state.attitude * force_body_n,
                torque_body_nm: rw.torque_body_nm + self.torque_disturbance_nm,
            },
            rw.thrust_n,
        )
    }
}

impl Simulator {
    /// A simulator in the initial state of `config`, at time zero.
    pub fn new(config: SimConfig) -> Result<Self, ConfigError> {
        config.validate()?;
        let period_us = config.physics_period_us()?;
        let dt_s = period_us as f64 * 1e-6;
        let init = &config.initial;
        let state = RigidBodyState {
            position_m: init.position_m,
            velocity_mps: init.velocity_mps,
            attitude: UnitQuaternion::from_euler_angles(0.0, 0.0, init.yaw_rad),
            body_rate_radps: init.body_rate_radps,
        };
        let vehicle = &config.vehicle;
        let errors = &config.plant_errors;
        let rotors = Rotors::with_plant_errors(vehicle, errors, init.rotor_speed_radps.max(0.0));
        // A payload adds mass at the centre of mass and no inertia.
        let mass =
            MassProperties { mass_kg: errors.true_mass_kg(vehicle), ..MassProperties::from_vehicle(vehicle) };
        let mut sim = Self {
            period_us,
            dt_s,
            time: TimeUs::ZERO,
            body: RigidBody::new(state, mass),
            rotors,
            lag: RotorLag::new(f64::from(vehicle.motor.time_constant_s), dt_s),
            // The initial speeds are steady: no spin-up torque before the first command.
            target_radps: *rotors.speeds_radps(),
            drag: DragModel::new(vehicle, config.drag_enabled),
            wind: WindModel::new(&config.wind, dt_s, config.seed),
            ground: Ground::new(config.ground, init.position_m.z <= 0.0),
            sensors: SensorSuite::new(&config.sensors, period_us, init.position_m.z, config.seed),
            truth: Truth {
                time: TimeUs::ZERO,
                position_m: state.position_m,
                velocity_mps: state.velocity_mps,
                attitude: state.attitude,
                body_rate_radps: state.body_rate_radps,
                acceleration_mps2: Vector3::zeros(),
                specific_force_body_mps2: Vector3::zeros(),
                rotor_speed_radps: *rotors.speeds_radps(),
                rotor_count: rotors.count(),
                thrust_n: 0.0,
                wind_mps: Vector3::zeros(),
                battery: Default::default(),
            },
            battery: Battery::new(config.battery),
            faults: FaultSet::new(rotors.count(), config.sensors.gnss.origin),
            invalid_throttle_count: 0,
            config,
        };
        sim.refresh_truth(Vector3::zeros());
        Ok(sim)
    }

    /// Advances the world by one physics step under `cmd` (held constant over the step).
    pub fn step(&mut self, cmd: &RotorCommands) {
        let (mut target, invalid) = self.rotors.target_speeds(cmd);
        self.faults.advance(self.time);
        self.faults.apply_to_rotor_targets(self.time, &mut target);
        self.target_radps = target;
        self.invalid_throttle_count = self.invalid_throttle_count.saturating_add(u64::from(invalid));
        let start = *self.rotors.speeds_radps();
        let previous = self.body.state;
        let mid = self.lag.speeds_at(&start, &target, RkStage::Mid);
        let end = self.lag.speeds_at(&start, &target, RkStage::End);

        self.wind.advance();
        let model = LoadModel {
            rotors: &self.rotors,
            drag: &self.drag,
            wind_mps: self.wind_mps(),
            torque_disturbance_nm: self.config.plant_errors.torque_disturbance_nm,
        };
        self.body.step_rk4(self.dt_s, |state, stage| {
            let speeds = match stage {
                RkStage::Start => &start,
                RkStage::Mid => &mid,
                RkStage::End => &end,
            };
            model.loads(state, speeds, &target).0
        });
        self.rotors.set_speeds_radps(&end);

        self.time = TimeUs(self.time.0.saturating_add(self.period_us));
        let contact_dv_mps = self.ground.resolve(&mut self.body.state, &previous, self.time);
        let shaft_power_w = self.rotors.shaft_power_w(self.rotors.speeds_radps(), &self.target_radps);
        self.battery.step(shaft_power_w, self.dt_s);
        self.refresh_truth(contact_dv_mps);
        self.sensors.update(&self.truth);
    }

    /// The air's velocity now: the wind model's plus any gust fault, world [m/s].
    fn wind_mps(&self) -> Vector3<f64> {
        self.wind.velocity_mps() + self.faults.gust_mps(self.time)
    }

    /// Recomputes the truth at the current state; `contact_dv_mps` is the floor's velocity change in
    /// the last step (world).
    fn refresh_truth(&mut self, contact_dv_mps: Vector3<f64>) {
        let model = LoadModel {
            rotors: &self.rotors,
            drag: &self.drag,
            wind_mps: self.wind_mps(),
            torque_disturbance_nm: self.config.plant_errors.torque_disturbance_nm,
        };
        let s = self.body.state;
        let (loads, thrust_n) = model.loads(&s, self.rotors.speeds_radps(), &self.target_radps);
        let mut accel = linear_acceleration_mps2(self.body.mass.mass_kg, &loads.force_world_n);
        if self.ground.in_contact() {
            accel += contact_dv_mps / self.dt_s;
            // The floor cannot pull: a body on it does not accelerate downwards.
            accel.z = accel.z.max(0.0);
        }
        let t = &mut self.truth;
        t.time = self.time;
        t.position_m = s.position_m;
        t.velocity_mps = s.velocity_mps;
        t.attitude = s.attitude;
        t.body_rate_radps = s.body_rate_radps;
        t.acceleration_mps2 = accel;
        t.specific_force_body_mps2 =
            s.attitude.inverse_transform_vector(&(accel + Vector3::new(0.0, 0.0, GRAVITY_MPS2)));
        t.rotor_speed_radps = *self.rotors.speeds_radps();
        t.thrust_n = thrust_n;
        t.wind_mps = model.wind_mps;
        t.battery = *self.battery.state();
    }

    /// Clears `out` and fills it with every sensor sample delivered by the current time.
    pub fn poll_sensors(&mut self, out: &mut SensorEvents) {
        out.clear();
        self.sensors.drain(self.time, out);
        self.faults.apply_to_sensors(self.time, out);
    }

    /// The injected faults.
    pub fn faults(&self) -> &FaultSet {
        &self.faults
    }

    /// The injected faults, to inject or clear one.
    pub fn faults_mut(&mut self) -> &mut FaultSet {
        &mut self.faults
    }

    /// The battery.
    pub fn battery(&self) -> &Battery {
        &self.battery
    }

    /// Current simulated time.
    pub fn time(&self) -> TimeUs {
        self.time
    }

    /// Physics step [µs].
    pub fn physics_period_us(&self) -> u64 {
        self.period_us
    }

    /// The true state in the core's (f32) type; `acceleration_mps2` is the kinematic `p̈`.
    pub fn truth(&self) -> VehicleState {
        self.truth.to_vehicle_state()
    }

    /// The true state in `f64`, with specific force, rotor speeds, thrust and wind.
    pub fn truth_f64(&self) -> &Truth {
        &self.truth
    }

    /// The rigid body (state and the plant's true mass properties), e.g. for energy and momentum
    /// checks.
    pub fn body(&self) -> &RigidBody {
        &self.body
    }

    /// Rotor speeds of the rotors in use [rad/s].
    pub fn rotor_speeds_radps(&self) -> &[f64] {
        let n = self.rotors.count();
        self.rotors.speeds_radps().get(..n).unwrap_or(&[])
    }

    /// Steady speeds the rotors are lagging towards under the last command [rad/s] (the initial
    /// speeds before the first step); slots past the rotor count are zero.
    pub fn rotor_targets_radps(&self) -> &RotorSpeeds {
        &self.target_radps
    }

    /// The rotor model of the plant (thrust per speed, wrench), plant errors included.
    pub fn rotors(&self) -> &Rotors {
        &self.rotors
    }

    /// The first crash, if any (latched).
    pub fn crash(&self) -> Option<Crash> {
        self.ground.crash()
    }

    /// The most recent touchdown, if any.
    pub fn last_touchdown(&self) -> Option<Touchdown> {
        self.ground.last_touchdown()
    }

    /// True while the vehicle rests on the floor.
    pub fn on_ground(&self) -> bool {
        self.ground.in_contact()
    }

    /// The sensor suite (biases, sample and drop counts).
    pub fn sensors(&self) -> &SensorSuite {
        &self.sensors
    }

    /// Throttle values that were not finite and were taken as zero, since start.
    pub fn invalid_throttle_count(&self) -> u64 {
        self.invalid_throttle_count
    }

    /// The configuration this run was built from.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }
}
