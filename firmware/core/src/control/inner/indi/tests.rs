use super::*;
use crate::time::TimeUs;
use crate::types::{ImuBias, ImuSample, RotorCommands, RotorFeedback};
use core::f32::consts::PI;

fn vehicle() -> VehicleParams {
    VehicleParams::reference()
}

fn hover_speed(v: &VehicleParams) -> f32 {
    v.motor.speed_for_thrust_radps(v.weight_n() / 4.0)
}

fn inputs(t_us: u64, gyro: Vector3<f32>, accel_z: f32, speeds: [f32; MAX_ROTORS]) -> InnerInputs {
    InnerInputs {
        imu: ImuSample {
            time: TimeUs(t_us),
            gyro_radps: Vec3::from_raw(gyro),
            accel_mps2: Vec3::new(0.0, 0.0, accel_z),
        },
        imu_bias: ImuBias::default(),
        rotor_feedback: Some(RotorFeedback { time: TimeUs(t_us), speed_radps: speeds }),
        last_commands: RotorCommands::default(),
        on_ground: false,
    }
}

fn hover_command(v: &VehicleParams) -> ThrustRates {
    ThrustRates { collective_thrust_n: v.weight_n(), ..ThrustRates::default() }
}

fn speeds(w: f32, n: usize) -> [f32; MAX_ROTORS] {
    let mut s = [0.0; MAX_ROTORS];
    s[..n].iter_mut().for_each(|x| *x = w);
    s
}

/// In steady hover at the nominal mass INDI changes nothing: no correction, no torque.
#[test]
fn steady_hover_asks_for_the_nominal_wrench() {
    let v = vehicle();
    let mut c = IndiController::new(&v, IndiConfig { spin_up: true, ..IndiConfig::default() }).unwrap();
    let w = hover_speed(&v);
    let mut out = InnerOutput::default();
    for k in 0..200 {
        let i = inputs(k * 1000, Vector3::zeros(), GRAVITY_MPS2, speeds(w, 4));
        out = c.update(&hover_command(&v), &VehicleState::default(), &i, 1e-3).unwrap();
    }
    assert!(
        (out.wrench.collective_thrust_n - v.weight_n()).abs() < 1e-3,
        "{}",
        out.wrench.collective_thrust_n
    );
    assert!(out.wrench.torque_nm.raw().norm() < 1e-5, "{}", out.wrench.torque_nm.raw());
    let su = out.spin_up.expect("spin-up model switched on");
    assert!((su.thrust_now_n[0] - v.weight_n() / 4.0).abs() < 1e-3);
    // CW rotors (0, 3) spin up with +z reaction, CCW (1, 2) with −z.
    assert!(su.yaw_nm_per_n[0] > 0.0 && su.yaw_nm_per_n[3] > 0.0);
    assert!(su.yaw_nm_per_n[1] < 0.0 && su.yaw_nm_per_n[2] < 0.0);
    let expected =
        v.motor.rotor_inertia_kgm2 / (2.0 * v.motor.thrust_coeff_n_s2 * w * v.motor.time_constant_s);
    assert!((su.yaw_nm_per_n[0] - expected).abs() < 1e-6 * expected.max(1.0));
}

/// A payload: the rotors give `M g` while the accelerometer reads `g`; INDI adds `(M − m) g`.
#[test]
fn thrust_correction_recovers_an_unknown_payload() {
    let v = vehicle();
    let payload_kg = 0.18;
    let mut c = IndiController::new(&v, IndiConfig::default()).unwrap();
    let true_weight = (v.mass_kg + payload_kg) * GRAVITY_MPS2;
    let w = v.motor.speed_for_thrust_radps(true_weight / 4.0);
    let mut out = InnerOutput::default();
    for k in 0..200 {
        let i = inputs(k * 1000, Vector3::zeros(), GRAVITY_MPS2, speeds(w, 4));
        out = c.update(&hover_command(&v), &VehicleState::default(), &i, 1e-3).unwrap();
    }
    let expected = true_weight;
    assert!(
        (out.wrench.collective_thrust_n - expected).abs() < 1e-2,
        "{} vs {expected}",
        out.wrench.collective_thrust_n
    );
    assert!((c.status().thrust_correction_n - payload_kg * GRAVITY_MPS2).abs() < 1e-2);
}

/// The estimator's IMU biases are taken out before the increment. An accelerometer bias with the
/// bias passed in asks for the same wrench as no bias; without it, the bias reads as thrust the
/// vehicle already has. A constant gyro bias would cancel in the derivative anyway, so the gyro
/// bias here steps (as an estimate does when it converges): passed in with the step, the
/// angular acceleration stays clean; unknown, the step is a spurious acceleration.
#[test]
fn imu_biases_are_removed_before_the_increment() {
    let v = vehicle();
    let w = hover_speed(&v);
    let accel_bias = Vec3::<Body>::new(0.0, 0.0, 0.3);
    let gyro_step = Vec3::<Body>::new(0.05, 0.0, 0.0);
    // Returns the final wrench and the largest |α_f| seen.
    let run = |biased: bool, told: bool| {
        let mut c = IndiController::new(&v, IndiConfig::default()).unwrap();
        let mut out = InnerOutput::default();
        let mut max_alpha: f32 = 0.0;
        for k in 0..300 {
            let mut i = inputs(k * 1000, Vector3::zeros(), GRAVITY_MPS2, speeds(w, 4));
            if biased {
                let bias = ImuBias {
                    gyro_radps: if k >= 150 { gyro_step } else { Vec3::zeros() },
                    accel_mps2: accel_bias,
                };
                i.imu.gyro_radps += bias.gyro_radps;
                i.imu.accel_mps2 += bias.accel_mps2;
                if told {
                    i.imu_bias = bias;
                }
            }
            out = c.update(&hover_command(&v), &VehicleState::default(), &i, 1e-3).unwrap();
            max_alpha = max_alpha.max(c.status().angular_accel_radps2.norm());
        }
        (out.wrench, max_alpha)
    };
    let (clean, clean_alpha) = run(false, false);
    let (corrected, corrected_alpha) = run(true, true);
    assert!((corrected.collective_thrust_n - clean.collective_thrust_n).abs() < 1e-4);
    assert!((corrected.torque_nm.raw() - clean.torque_nm.raw()).norm() < 1e-5);
    assert!(corrected_alpha <= clean_alpha + 1e-4, "{corrected_alpha} vs {clean_alpha}");
    let (raw, raw_alpha) = run(true, false);
    // Unknown, the 0.3 m/s² reads as thrust the vehicle has: the command drops by m·0.3 ...
    let drop = clean.collective_thrust_n - raw.collective_thrust_n;
    assert!((drop - v.mass_kg * 0.3).abs() < 0.02, "thrust drop {drop} N");
    // ... and the 0.05 rad/s step shows as a burst of angular acceleration.
    assert!(raw_alpha > 1.0, "α_f peak {raw_alpha} rad/s² on an unknown gyro step");
}

/// A measured angular acceleration that the rotors do not explain (a disturbance) is cancelled:
/// the torque asked for is the modelled torque minus `J·α_f`.
#[test]
fn an_unexplained_angular_acceleration_is_cancelled() {
    let v = vehicle();
    let mut c = IndiController::new(&v, IndiConfig::default()).unwrap();
    let w = hover_speed(&v);
    let alpha = Vector3::new(15.0, -10.0, 5.0); // a constant disturbance's acceleration [rad/s²]
    let mut out = InnerOutput::default();
    for k in 0..400u64 {
        let t = k as f32 * 1e-3;
        let i = inputs(k * 1000, alpha * t, GRAVITY_MPS2, speeds(w, 4));
        // The estimate's rate follows the gyro; command the same rate so the rate error is zero.
        let state = VehicleState { body_rate_radps: Vec3::from_raw(alpha * t), ..VehicleState::default() };
        let cmd = ThrustRates { body_rate_radps: Vec3::from_raw(alpha * t), ..hover_command(&v) };
        out = c.update(&cmd, &state, &i, 1e-3).unwrap();
    }
    // α_cmd = K ⊙ τ_L (0 − α) with zero rate error, so τ = τ_f + J (α_cmd − α) and τ_f = 0.
    let cfg = IndiConfig::default();
    let alpha_cmd = -(alpha * cfg.actuator_lead_s).component_mul(&cfg.rate_gain_per_s);
    let expected = (alpha_cmd - alpha).component_mul(&v.inertia_kgm2);
    let got = *out.wrench.torque_nm.raw();
    assert!((got - expected).norm() < 1e-3 * expected.norm() + 1e-6, "{got} vs {expected}");
    assert!((c.status().angular_accel_radps2 - alpha).norm() < 0.05);
}

/// The sync filter delays the derivative path and the value path alike: a sinusoidal gyro rate
/// and a rotor speed in phase with its derivative come out of the filter with the same phase.
#[test]
fn filter_group_delays_match() {
    let v = vehicle();
    let cfg = IndiConfig::default();
    let mut c = IndiController::new(&v, cfg).unwrap();
    let (f_hz, amp) = (4.0f32, 0.5f32);
    let w0 = hover_speed(&v);
    let wf = 2.0 * PI * f_hz;
    // Least-squares phase of each signal against cos/sin at f.
    let (mut ac, mut as_, mut rc, mut rs) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for k in 0..4000u64 {
        let t = k as f32 * 1e-3;
        let gyro = Vector3::new(amp * libm::sinf(wf * t), 0.0, 0.0); // α = amp·wf·cos
        let rotor = w0 + 50.0 * libm::cosf(wf * t); // in phase with α
        let i = inputs(k * 1000, gyro, GRAVITY_MPS2, speeds(rotor, 4));
        c.update(&hover_command(&v), &VehicleState::default(), &i, 1e-3).unwrap();
        if k >= 1000 {
            let (sn, cs) = ((wf * t) as f64).sin_cos();
            let a = c.status().angular_accel_radps2.x as f64;
            ac += a * cs;
            as_ += a * sn;
            let r = (c.status().rotor_speed_radps[0] - w0) as f64;
            rc += r * cs;
            rs += r * sn;
        }
    }
    let phase_alpha = as_.atan2(ac);
    let phase_rotor = rs.atan2(rc);
    let delay_alpha_s = phase_alpha / wf as f64;
    let delay_rotor_s = phase_rotor / wf as f64;
    assert!(delay_alpha_s > 0.0 && delay_rotor_s > 0.0, "{delay_alpha_s} {delay_rotor_s}");
    assert!(
        (delay_alpha_s - delay_rotor_s).abs() < 5e-5,
        "derivative path {:.3} ms, value path {:.3} ms",
        delay_alpha_s * 1e3,
        delay_rotor_s * 1e3
    );
    // And both are the filter's group delay plus half a sample.
    let expected = c.sync_delay_s() as f64 + 0.5e-3;
    assert!((delay_alpha_s - expected).abs() < 3e-4, "{delay_alpha_s} vs {expected}");
}

#[test]
fn stale_feedback_falls_back_to_the_motor_model() {
    let v = vehicle();
    let mut c = IndiController::new(&v, IndiConfig::default()).unwrap();
    let w = hover_speed(&v);
    let mut i = inputs(0, Vector3::zeros(), GRAVITY_MPS2, speeds(w, 4));
    c.update(&hover_command(&v), &VehicleState::default(), &i, 1e-3).unwrap();
    assert!(c.status().rotor_feedback_fresh);
    i.imu.time = TimeUs(100_000); // the feedback is now 100 ms old
    c.update(&hover_command(&v), &VehicleState::default(), &i, 1e-3).unwrap();
    assert!(!c.status().rotor_feedback_fresh);
    assert_eq!(c.status().model_ticks, 1);
}

#[test]
fn non_finite_inputs_and_overruns_are_reported() {
    let v = vehicle();
    let mut c = IndiController::new(&v, IndiConfig::default()).unwrap();
    let mut i = inputs(0, Vector3::zeros(), GRAVITY_MPS2, speeds(hover_speed(&v), 4));
    i.imu.gyro_radps = Vec3::new(f32::NAN, 0.0, 0.0);
    assert_eq!(
        c.update(&hover_command(&v), &VehicleState::default(), &i, 1e-3),
        Err(ControlFault::NonFiniteInput)
    );
    assert_eq!(c.status().non_finite_inputs, 1);
    i.imu.gyro_radps = Vec3::zeros();
    c.update(&hover_command(&v), &VehicleState::default(), &i, 1e-3).unwrap();
    let turn = ThrustRates { body_rate_radps: Vec3::new(1.0, 0.0, 0.0), ..hover_command(&v) };
    let out = c.update(&turn, &VehicleState::default(), &i, 0.02).unwrap();
    assert_eq!(c.status().overruns, 1);
    assert!(out.wrench.is_finite());
    // No derivative on the restart tick: the modelled (hover, zero) torque is held, not J·K·e.
    assert!(out.wrench.torque_nm.raw().norm() < 1e-6, "{}", out.wrench.torque_nm.raw());
    c.reset();
    assert_eq!(*c.status(), IndiStatus::default(), "reset clears the counters");
}

#[test]
fn invalid_parameters_name_the_field() {
    let v = vehicle();
    let bad = IndiConfig { sync_cutoff_hz: 800.0, ..IndiConfig::default() };
    match IndiController::new(&v, bad) {
        Err(IndiError::Config(e)) => assert_eq!(e.field, "sync_cutoff_hz"),
        other => panic!("expected a parameter error, got {other:?}"),
    }
    let mut c = IndiController::new(&v, IndiConfig::default()).unwrap();
    let bad = IndiConfig { thrust_correction: 1.5, ..IndiConfig::default() };
    assert_eq!(c.set_config(bad).unwrap_err().field, "thrust_correction");
    assert_eq!(c.config().thrust_correction, 1.0, "nothing applied on error");
}
