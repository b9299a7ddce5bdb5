//! Shared scenario set-up for the integration tests: configurations and commands, no assertions.
#![allow(dead_code)]

use cyb_core::time::TimeUs;
use cyb_core::types::RotorCommands;
use cyb_core::vehicle::VehicleParams;
use cyb_sim::SimConfig;
use nalgebra::Vector3;

/// The command that holds each rotor at the speed making `m·g/4` thrust, with its speed [rad/s].
pub fn hover_command(v: &VehicleParams) -> (RotorCommands, f64) {
    let per_rotor_n = v.weight_n() / v.rotor_count as f32;
    let omega = v.motor.speed_for_thrust_radps(per_rotor_n);
    let u = v.motor.command_for_speed(omega);
    (uniform_command(u, v.rotor_count), f64::from(v.motor.steady_speed_radps(u)))
}

/// Every rotor at throttle `u`, armed.
pub fn uniform_command(u: f32, rotor_count: usize) -> RotorCommands {
    let mut cmd = RotorCommands { time: TimeUs::ZERO, armed: true, ..Default::default() };
    for t in cmd.throttle.iter_mut().take(rotor_count) {
        *t = u;
    }
    cmd
}

/// Motors off.
pub fn disarmed() -> RotorCommands {
    RotorCommands::disarmed(TimeUs::ZERO)
}

/// The default config with the vehicle starting at `position_m`.
pub fn at(position_m: Vector3<f64>) -> SimConfig {
    let mut c = SimConfig::default();
    c.initial.position_m = position_m;
    c
}

/// Bare physics: no drag, no floor, no wind.
pub fn vacuum(position_m: Vector3<f64>) -> SimConfig {
    let mut c = at(position_m);
    c.drag_enabled = false;
    c.ground.enabled = false;
    c
}
