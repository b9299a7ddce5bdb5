//! Commands: outer → inner ([`ThrustRates`]), inner → allocation ([`Wrench`]), allocation → motors
//! ([`RotorCommands`]).

use crate::frames::{Body, Vec3};
use crate::time::TimeUs;

/// Largest rotor count the core supports (fixed so that commands need no heap).
pub const MAX_ROTORS: usize = 8;

/// Collective thrust and body rates: what the outer controller commands.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ThrustRates {
    /// Command time.
    pub time: TimeUs,
    /// Collective thrust along body +z [N].
    pub collective_thrust_n: f32,
    /// Desired body rates [rad/s].
    pub body_rate_radps: Vec3<Body>,
    /// Feed-forward body angular acceleration [rad/s²] (zero when the controller has none).
    pub body_accel_radps2: Vec3<Body>,
}

impl ThrustRates {
    /// True when every field is finite.
    pub fn is_finite(&self) -> bool {
        self.collective_thrust_n.is_finite()
            && self.body_rate_radps.is_finite()
            && self.body_accel_radps2.is_finite()
    }
}

/// Collective thrust and body torque: what the inner controller asks the allocation for.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Wrench {
    /// Command time.
    pub time: TimeUs,
    /// Collective thrust along body +z [N].
    pub collective_thrust_n: f32,
    /// Torque about the body axes [N·m].
    pub torque_nm: Vec3<Body>,
}

impl Wrench {
    /// True when every field is finite.
    pub fn is_finite(&self) -> bool {
        self.collective_thrust_n.is_finite() && self.torque_nm.is_finite()
    }
}

/// Normalised motor commands, `0` = stopped, `1` = full throttle, in the rotor order of the vehicle
/// description. Unused slots are zero.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct RotorCommands {
    /// Command time.
    pub time: TimeUs,
    /// Normalised command per rotor, in `[0, 1]`.
    pub throttle: [f32; MAX_ROTORS],
    /// True when the motors are armed; a disarmed command must stop them.
    pub armed: bool,
}

impl RotorCommands {
    /// All motors stopped and disarmed.
    pub fn disarmed(time: TimeUs) -> Self {
        Self { time, throttle: [0.0; MAX_ROTORS], armed: false }
    }
}
