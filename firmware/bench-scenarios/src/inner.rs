//! The inner-loop rows' inputs: a gentle 1 kHz hover manoeuvre for the controllers, and two request
//! sequences for the allocation alone.

use core::f32::consts::TAU;
use cyb_core::frames::{Attitude, Body, Vec3};
use cyb_core::graph::InnerInputs;
use cyb_core::time::TimeUs;
use cyb_core::types::{
    ImuBias, ImuSample, MAX_ROTORS, RotorCommands, RotorFeedback, ThrustRates, VehicleState, Wrench,
};
use cyb_core::vehicle::{GRAVITY_MPS2, VehicleParams};
use libm::{cosf, sinf};

/// Inner-loop step [s].
pub const DT_S: f32 = 1e-3;

/// What an inner loop reads on one 1 kHz step.
#[derive(Clone, Copy, Debug)]
pub struct Tick {
    /// The outer loop's command.
    pub command: ThrustRates,
    /// The estimate.
    pub state: VehicleState,
    /// IMU, rotor feedback and the previous commands.
    pub inputs: InnerInputs,
}

/// Step `k` of the hover manoeuvre: rates and rotor speeds oscillate a little around hover, the
/// rate command leads the measured rate by 20 ms (so the rate error is never zero), the IMU time
/// advances 1 ms per step and the rotor feedback is stamped fresh.
pub fn flight(v: &VehicleParams, k: u64) -> Tick {
    let t_s = k as f32 * 1e-3;
    let time = TimeUs(k * 1000);
    let rate = |t_s: f32| {
        Vec3::new(0.3 * sinf(TAU * 1.3 * t_s), 0.2 * cosf(TAU * 0.9 * t_s), 0.1 * sinf(TAU * 0.5 * t_s))
    };
    let gyro_radps = rate(t_s);
    let hover_radps = v.motor.speed_for_thrust_radps(v.weight_n() / v.rotor_count as f32);
    let hover_throttle = v.motor.command_for_speed(hover_radps);
    let mut speed_radps = [0.0; MAX_ROTORS];
    let mut throttle = [0.0; MAX_ROTORS];
    for i in 0..v.rotor_count {
        let phase = TAU * (2.0 * t_s + i as f32 / v.rotor_count as f32);
        speed_radps[i] = hover_radps + 40.0 * sinf(phase);
        throttle[i] = hover_throttle + 0.01 * sinf(phase);
    }
    Tick {
        command: ThrustRates {
            time,
            collective_thrust_n: v.weight_n() + 0.5 * sinf(TAU * 0.7 * t_s),
            body_rate_radps: rate(t_s + 0.02),
            body_accel_radps2: Vec3::zeros(),
        },
        state: VehicleState {
            time,
            position_m: Vec3::new(0.0, 0.0, 1.0),
            attitude: Attitude::identity(),
            body_rate_radps: gyro_radps,
            ..VehicleState::default()
        },
        inputs: InnerInputs {
            imu: ImuSample {
                time,
                gyro_radps,
                accel_mps2: Vec3::new(0.0, 0.0, GRAVITY_MPS2 + 0.3 * sinf(TAU * 0.7 * t_s)),
            },
            imu_bias: ImuBias::default(),
            rotor_feedback: Some(RotorFeedback { time, speed_radps }),
            last_commands: RotorCommands { time: TimeUs(k.saturating_sub(1) * 1000), throttle, armed: true },
            on_ground: false,
        },
    }
}

fn wrench(k: u64, collective_thrust_n: f32, torque_nm: Vec3<Body>) -> Wrench {
    Wrench { time: TimeUs(k * 1000), collective_thrust_n, torque_nm }
}

/// A request well inside the rotors' reach: hover thrust with small torques.
pub fn unsaturated(v: &VehicleParams, k: u64) -> Wrench {
    let t_s = k as f32 * 1e-3;
    let (s, c) = (sinf(TAU * t_s), cosf(TAU * 0.7 * t_s));
    wrench(k, v.weight_n() + 0.5 * s, Vec3::new(0.02 * c, -0.02 * s, 0.01 * (s + c)))
}

/// Roll and yaw beyond reach at high thrust (of 48 N), swept slowly so the warm start matters.
pub fn saturated(k: u64) -> Wrench {
    let t_s = k as f32 * 1e-3;
    let (s, c) = (sinf(TAU * t_s), cosf(TAU * 0.7 * t_s));
    wrench(k, 36.0 + 6.0 * s, Vec3::new(0.9 * c, 0.5 * s, 0.4 * (s + c)))
}
