//! Simulator configuration and its validation.

use crate::battery::{BatteryConfig, BatteryConfigError};
use crate::ground::GroundConfig;
use crate::plant_errors::{PlantErrors, PlantErrorsError};
use crate::sensors::SensorsConfig;
use crate::wind::WindConfig;
use core::fmt;

use cyb_core::vehicle::{VehicleError, VehicleParams};
use nalgebra::Vector3;

/// Where and how the vehicle starts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitialState {
    /// Position, world ENU [m]; `z = 0` rests on the floor.
    pub position_m: Vector3<f64>,
    /// Heading of body x from east, counter-clockwise [rad]; the vehicle starts level.
    pub yaw_rad: f64,
    /// Velocity, world [m/s].
    pub velocity_mps: Vector3<f64>,
    /// Angular rate, body axes [rad/s].
    pub body_rate_radps: Vector3<f64>,
    /// Speed of every rotor [rad/s] (e.g. the hover speed to start in hover).
    pub rotor_speed_radps: f64,
}

impl Default for InitialState {
    fn default() -> Self {
        Self {
            position_m: Vector3::zeros(),
            yaw_rad: 0.0,
            velocity_mps: Vector3::zeros(),
            body_rate_radps: Vector3::zeros(),
            rotor_speed_radps: 0.0,
        }
    }
}

/// Everything that defines a run. Same config (seed included) → bit-identical run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig {
    /// Physics (integration) rate [Hz]; the step is rounded to whole microseconds. Default 1 kHz.
    pub physics_rate_hz: f64,
    /// The airframe, shared with the core's controllers.
    pub vehicle: VehicleParams,
    /// How the simulated plant differs from `vehicle`, unknown to the controllers (default: none).
    pub plant_errors: PlantErrors,
    /// Rotor and body drag on (off for conservation tests).
    pub drag_enabled: bool,
    /// Wind (default: none).
    pub wind: WindConfig,
    /// Floor at `z = 0`.
    pub ground: GroundConfig,
    /// Sensor suite.
    pub sensors: SensorsConfig,
    /// Initial state (default: resting on the floor at the origin, nose east, rotors stopped).
    pub initial: InitialState,
    /// The battery pack (default: 6S 1300 mAh, full; [`crate::battery`]).
    pub battery: BatteryConfig,
    /// Master seed of every noise stream.
    pub seed: u64,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            physics_rate_hz: 1000.0,
            vehicle: VehicleParams::reference(),
            plant_errors: PlantErrors::NONE,
            drag_enabled: true,
            wind: WindConfig::default(),
            ground: GroundConfig::default(),
            sensors: SensorsConfig::default(),
            initial: InitialState::default(),
            battery: BatteryConfig::default(),
            seed: 1,
        }
    }
}

/// A configuration the simulator refuses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ConfigError {
    /// The physics rate is not finite and positive, or its period rounds below 1 µs.
    PhysicsRate(f64),
    /// The vehicle description is out of range (the core's own validation).
    Vehicle(VehicleError),
    /// An initial value is not finite.
    NonFiniteInitialState,
    /// The initial position is below the floor [m].
    BelowFloor(f64),
    /// An enabled sensor has a rate that is not finite and positive, or a negative latency.
    SensorTiming(&'static str),
    /// A plant error is out of range (its field, value and allowed range).
    PlantErrors(PlantErrorsError),
    /// A battery setting is out of range (its field, value and allowed range).
    Battery(BatteryConfigError),
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConfigError::PhysicsRate(r) => {
                write!(f, "physics rate {r} Hz: need a finite rate in (0, 1e6] Hz")
            }
            ConfigError::Vehicle(e) => write!(f, "{e}"),
            ConfigError::NonFiniteInitialState => write!(f, "initial state has a non-finite value"),
            ConfigError::BelowFloor(z) => write!(f, "initial z = {z} m is below the floor (z = 0)"),
            ConfigError::SensorTiming(s) => {
                write!(f, "{s}: rate must be finite and positive, latency non-negative")
            }
            ConfigError::PlantErrors(e) => write!(f, "{e}"),
            ConfigError::Battery(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ConfigError {}

impl SimConfig {
    /// Physics step [µs], or the error that makes it invalid.
    pub fn physics_period_us(&self) -> Result<u64, ConfigError> {
        let r = self.physics_rate_hz;
        if !(r.is_finite() && r > 0.0 && r <= 1.0e6) {
            return Err(ConfigError::PhysicsRate(r));
        }
        Ok(((1.0e6 / r).round() as u64).max(1))
    }

    /// Checks every field the simulator relies on.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.physics_period_us()?;
        self.vehicle.validate().map_err(ConfigError::Vehicle)?;
        self.plant_errors.validate(&self.vehicle).map_err(ConfigError::PlantErrors)?;
        self.battery.validate().map_err(ConfigError::Battery)?;
        let i = &self.initial;
        let finite = i
            .position_m
            .iter()
            .chain(i.velocity_mps.iter())
            .chain(i.body_rate_radps.iter())
            .all(|x| x.is_finite())
            && i.yaw_rad.is_finite()
            && i.rotor_speed_radps.is_finite();
        if !finite {
            return Err(ConfigError::NonFiniteInitialState);
        }
        if self.ground.enabled && i.position_m.z < 0.0 {
            return Err(ConfigError::BelowFloor(i.position_m.z));
        }
        self.sensors.validate()
    }
}
