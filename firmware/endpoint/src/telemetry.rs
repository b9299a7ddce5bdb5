//! Telemetry: the message for each stream, built from the vehicle at the moment it is due. Every
//! vector crosses to NED/FRD through [`cyb_protocol::ned`], nowhere else.

use crate::modes;
use crate::vehicle::Vehicle;
use cyb_core::estimation::eskf::Gate;
use cyb_core::scheduler::ActivePlan;
use cyb_core::sensors::battery_gauge;
use cyb_core::supervisor::{FailsafeAction, FlightMode};
use cyb_core::time::TimeUs;
use cyb_core::types::BatterySample;
use cyb_core::variants::{EstimatorKind, EstimatorVariant, InnerKind, OuterKind};
use cyb_protocol::MavMessage;
use cyb_protocol::dialect::*;
use cyb_protocol::ned::{Frd, Ned, quaternion_ned_frd, variance_frd, variance_ned};

/// The trajectory the endpoint loaded last (id and CRC from its upload).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LoadedInfo {
    /// Upload id.
    pub id: u32,
    /// CRC-32 of its segments.
    pub crc32: u32,
}

fn ms(now: TimeUs) -> u32 {
    (now.0 / 1000) as u32
}

/// HEARTBEAT: a quadrotor with a generic autopilot, custom mode = [`modes::custom_mode`].
pub fn heartbeat(v: &Vehicle) -> MavMessage {
    let mode = v.stack().mode();
    let mut base = MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED;
    if mode.is_armed() {
        base |= MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED;
    }
    if mode.is_flying() {
        base |= MavModeFlag::MAV_MODE_FLAG_AUTO_ENABLED | MavModeFlag::MAV_MODE_FLAG_GUIDED_ENABLED;
    }
    // A failsafe in progress: EMERGENCY when it took the vehicle's control away (a descent on
    // attitude alone), CRITICAL while it flies its own landing or hold.
    let failsafe = v.stack().failsafe_action();
    let status = if mode.is_flying() && failsafe >= FailsafeAction::Descend {
        MavState::MAV_STATE_EMERGENCY
    } else if mode.is_flying() && failsafe > FailsafeAction::None {
        MavState::MAV_STATE_CRITICAL
    } else if mode.is_flying() {
        MavState::MAV_STATE_ACTIVE
    } else if v.stack().estimator().as_dyn().healthy() {
        MavState::MAV_STATE_STANDBY
    } else {
        MavState::MAV_STATE_BOOT
    };
    MavMessage::HEARTBEAT(HEARTBEAT_DATA {
        custom_mode: modes::custom_mode(mode),
        mavtype: MavType::MAV_TYPE_QUADROTOR,
        autopilot: MavAutopilot::MAV_AUTOPILOT_GENERIC,
        base_mode: base,
        system_status: status,
        mavlink_version: 3,
    })
}

/// SYS_STATUS: the sensors present and healthy, and the battery's voltage, current and remaining
/// charge ([`cyb_core::sensors::battery_gauge`]); unknown while no fresh battery sample has arrived.
pub fn sys_status(v: &Vehicle, now: TimeUs) -> MavMessage {
    use MavSysStatusSensor as S;
    let present = S::MAV_SYS_STATUS_SENSOR_3D_GYRO
        | S::MAV_SYS_STATUS_SENSOR_3D_ACCEL
        | S::MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE
        | S::MAV_SYS_STATUS_SENSOR_3D_MAG
        | S::MAV_SYS_STATUS_SENSOR_VISION_POSITION
        | S::MAV_SYS_STATUS_SENSOR_ANGULAR_RATE_CONTROL
        | S::MAV_SYS_STATUS_SENSOR_ATTITUDE_STABILIZATION
        | S::MAV_SYS_STATUS_SENSOR_XY_POSITION_CONTROL
        | S::MAV_SYS_STATUS_SENSOR_Z_ALTITUDE_CONTROL
        | S::MAV_SYS_STATUS_SENSOR_MOTOR_OUTPUTS
        | S::MAV_SYS_STATUS_AHRS
        | S::MAV_SYS_STATUS_SENSOR_BATTERY;
    let mut health = present;
    let battery = battery_gauge::fresh(v.stack().battery(), now);
    if battery.is_none() {
        health.remove(S::MAV_SYS_STATUS_SENSOR_BATTERY);
    }
    if !v.stack().estimator().as_dyn().healthy() {
        health.remove(S::MAV_SYS_STATUS_AHRS | S::MAV_SYS_STATUS_SENSOR_VISION_POSITION);
    }
    MavMessage::SYS_STATUS(SYS_STATUS_DATA {
        onboard_control_sensors_present: present,
        onboard_control_sensors_enabled: present,
        onboard_control_sensors_health: health,
        load: 0,
        voltage_battery: battery.map_or(u16::MAX, |b| millivolts(b.voltage_v)),
        current_battery: battery.map_or(-1, |b| centiamperes(b.current_a)),
        drop_rate_comm: 0,
        battery_remaining: battery.map_or(-1, |b| percent_remaining(v, b)),
        ..Default::default()
    })
}

fn millivolts(v: f32) -> u16 {
    // Saturating: NaN becomes 0, anything past 65.534 V the largest valid value.
    (v * 1000.0).clamp(0.0, 65534.0) as u16
}

fn centiamperes(a: f32) -> i16 {
    (a * 100.0).clamp(0.0, f32::from(i16::MAX)) as i16
}

fn percent_remaining(v: &Vehicle, b: &BatterySample) -> i8 {
    let r = battery_gauge::remaining(b, &v.stack().config().battery);
    (r * 100.0 + 0.5) as i8
}

/// BATTERY_STATUS of the one pack: the monitor measures the pack, not its cells, so the pack
/// voltage is in cell 0 and the others are UINT16_MAX (the MAVLink rule). `None` while no fresh
/// sample has arrived.
pub fn battery_status(v: &Vehicle, now: TimeUs) -> Option<MavMessage> {
    let b = battery_gauge::fresh(v.stack().battery(), now)?;
    let mut voltages = [u16::MAX; 10];
    voltages[0] = millivolts(b.voltage_v);
    Some(MavMessage::BATTERY_STATUS(BATTERY_STATUS_DATA {
        id: 0,
        battery_function: MavBatteryFunction::MAV_BATTERY_FUNCTION_ALL,
        mavtype: MavBatteryType::MAV_BATTERY_TYPE_LIPO,
        temperature: i16::MAX,
        voltages,
        current_battery: centiamperes(b.current_a),
        current_consumed: b.consumed_mah.clamp(0.0, i32::MAX as f32) as i32,
        energy_consumed: -1,
        battery_remaining: percent_remaining(v, b),
        time_remaining: 0,
        charge_state: MavBatteryChargeState::MAV_BATTERY_CHARGE_STATE_OK,
        ..Default::default()
    }))
}

/// EXTENDED_SYS_STATE: on the ground, taking off, in the air or landing.
pub fn extended_sys_state(v: &Vehicle) -> MavMessage {
    let landed_state = match v.stack().mode() {
        FlightMode::Disarmed | FlightMode::Idle => MavLandedState::MAV_LANDED_STATE_ON_GROUND,
        FlightMode::Takeoff => MavLandedState::MAV_LANDED_STATE_TAKEOFF,
        FlightMode::Land => MavLandedState::MAV_LANDED_STATE_LANDING,
        FlightMode::Hold | FlightMode::Trajectory => MavLandedState::MAV_LANDED_STATE_IN_AIR,
    };
    MavMessage::EXTENDED_SYS_STATE(EXTENDED_SYS_STATE_DATA {
        vtol_state: MavVtolState::MAV_VTOL_STATE_UNDEFINED,
        landed_state,
    })
}

/// ATTITUDE_QUATERNION (FRD→NED) with body rates FRD.
pub fn attitude_quaternion(v: &Vehicle, now: TimeUs) -> Option<MavMessage> {
    let s = v.stack().state()?;
    let q = quaternion_ned_frd(&s.attitude);
    let w = Frd::from_body(&s.body_rate_radps).0;
    Some(MavMessage::ATTITUDE_QUATERNION(ATTITUDE_QUATERNION_DATA {
        time_boot_ms: ms(now),
        q1: q[0],
        q2: q[1],
        q3: q[2],
        q4: q[3],
        rollspeed: w[0],
        pitchspeed: w[1],
        yawspeed: w[2],
        repr_offset_q: [0.0; 4],
    }))
}

/// LOCAL_POSITION_NED.
pub fn local_position_ned(v: &Vehicle, now: TimeUs) -> Option<MavMessage> {
    let s = v.stack().state()?;
    let p = Ned::from_world(&s.position_m).0;
    let vel = Ned::from_world(&s.velocity_mps).0;
    Some(MavMessage::LOCAL_POSITION_NED(LOCAL_POSITION_NED_DATA {
        time_boot_ms: ms(now),
        x: p[0],
        y: p[1],
        z: p[2],
        vx: vel[0],
        vy: vel[1],
        vz: vel[2],
    }))
}

/// The upper-right triangle (row-major, 21 entries) of a 6×6 matrix with diagonal `d` and no
/// cross terms, as ODOMETRY carries covariances.
fn triangle_of_diagonal(d: [f32; 6]) -> [f32; 21] {
    let mut out = [0.0; 21];
    let mut k = 0;
    for (r, dr) in d.iter().enumerate() {
        for c in r..6 {
            out[k] = if c == r { *dr } else { 0.0 };
            k += 1;
        }
    }
    out
}

/// POSITION_TARGET_LOCAL_NED: the reference the outer loop flies (position, velocity,
/// acceleration and yaw, NED), so a ground station can draw it beside the estimate. `None` while
/// no plan is flown.
pub fn position_target(v: &Vehicle, now: TimeUs) -> Option<MavMessage> {
    let st = v.stack();
    if !st.mode().is_flying() {
        return None;
    }
    let r = &st.reference().flat;
    let p = Ned::from_world(&r.position_m).0;
    let vel = Ned::from_world(&r.velocity_mps).0;
    let a = Ned::from_world(&r.acceleration_mps2).0;
    Some(MavMessage::POSITION_TARGET_LOCAL_NED(POSITION_TARGET_LOCAL_NED_DATA {
        time_boot_ms: ms(now),
        x: p[0],
        y: p[1],
        z: p[2],
        vx: vel[0],
        vy: vel[1],
        vz: vel[2],
        afx: a[0],
        afy: a[1],
        afz: a[2],
        yaw: cyb_protocol::ned::yaw_ned(r.yaw_rad),
        // Yaw rate from north, clockwise, is minus the ENU one.
        yaw_rate: -r.yaw_rate_radps,
        type_mask: PositionTargetTypemask::empty(),
        coordinate_frame: MavFrame::MAV_FRAME_LOCAL_NED,
    }))
}

/// ODOMETRY: position and velocity in local NED, the body frame FRD, covariances from the ESKF
/// (diagonal; NaN first element when there is none, as the standard says).
pub fn odometry(v: &Vehicle) -> Option<MavMessage> {
    let s = v.stack().state()?;
    let p = Ned::from_world(&s.position_m).0;
    let vel_body = s.attitude.to_body(&s.velocity_mps);
    let vb = Frd::from_body(&vel_body).0;
    let w = Frd::from_body(&s.body_rate_radps).0;
    let (pose_covariance, velocity_covariance) = match v.stack().estimator() {
        EstimatorVariant::Eskf(e) => {
            let d = e.covariance_diagonal();
            let pos = variance_ned([d[0], d[1], d[2]]);
            let att = variance_frd([d[6], d[7], d[8]]);
            // Velocity variance rotated into the body: the diagonal of R^T P_v R.
            let r = s.attitude.matrix();
            let pv = nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(d[3], d[4], d[5]));
            let pb = r.transpose() * pv * r;
            let vel = variance_frd([pb[(0, 0)], pb[(1, 1)], pb[(2, 2)]]);
            (
                triangle_of_diagonal([pos[0], pos[1], pos[2], att[0], att[1], att[2]]),
                triangle_of_diagonal([vel[0], vel[1], vel[2], f32::NAN, f32::NAN, f32::NAN]),
            )
        }
        _ => {
            let mut unknown = [0.0; 21];
            unknown[0] = f32::NAN;
            (unknown, unknown)
        }
    };
    Some(MavMessage::ODOMETRY(ODOMETRY_DATA {
        time_usec: s.time.0,
        x: p[0],
        y: p[1],
        z: p[2],
        q: quaternion_ned_frd(&s.attitude),
        vx: vb[0],
        vy: vb[1],
        vz: vb[2],
        rollspeed: w[0],
        pitchspeed: w[1],
        yawspeed: w[2],
        pose_covariance,
        velocity_covariance,
        frame_id: MavFrame::MAV_FRAME_LOCAL_NED,
        child_frame_id: MavFrame::MAV_FRAME_BODY_FRD,
        reset_counter: 0,
        estimator_type: MavEstimatorType::MAV_ESTIMATOR_TYPE_NAIVE,
        quality: if v.stack().estimator().as_dyn().healthy() { 100 } else { 0 },
    }))
}

/// HIGHRES_IMU: the last IMU sample, FRD (specific force and rates).
pub fn highres_imu(v: &Vehicle) -> MavMessage {
    let imu = v.stack().last_imu();
    let a = Frd::from_body(&imu.accel_mps2).0;
    let g = Frd::from_body(&imu.gyro_radps).0;
    MavMessage::HIGHRES_IMU(HIGHRES_IMU_DATA {
        time_usec: imu.time.0,
        xacc: a[0],
        yacc: a[1],
        zacc: a[2],
        xgyro: g[0],
        ygyro: g[1],
        zgyro: g[2],
        fields_updated: HighresImuUpdatedFlags::HIGHRES_IMU_UPDATED_XACC
            | HighresImuUpdatedFlags::HIGHRES_IMU_UPDATED_YACC
            | HighresImuUpdatedFlags::HIGHRES_IMU_UPDATED_ZACC
            | HighresImuUpdatedFlags::HIGHRES_IMU_UPDATED_XGYRO
            | HighresImuUpdatedFlags::HIGHRES_IMU_UPDATED_YGYRO
            | HighresImuUpdatedFlags::HIGHRES_IMU_UPDATED_ZGYRO,
        ..Default::default()
    })
}

/// ESC_STATUS: rotor speeds from the eRPM feedback [rpm] (rotors 1–4).
pub fn esc_status(v: &Vehicle, now: TimeUs) -> MavMessage {
    let mut rpm = [0i32; 4];
    if let Some(fb) = v.stack().rotor_feedback() {
        for (r, w) in rpm.iter_mut().zip(fb.speed_radps.iter()) {
            *r = libm::roundf(*w * 60.0 / (2.0 * core::f32::consts::PI)) as i32;
        }
    }
    MavMessage::ESC_STATUS(ESC_STATUS_DATA {
        time_usec: now.0,
        rpm,
        voltage: [0.0; 4],
        current: [0.0; 4],
        index: 0,
    })
}

/// ACTUATOR_OUTPUT_STATUS: the rotor commands, 0..1.
pub fn actuator_output_status(v: &Vehicle, now: TimeUs) -> MavMessage {
    let c = v.stack().commands();
    let n = v.stack().vehicle().rotor_count.min(32);
    let mut actuator = [0.0; 32];
    actuator[..n].copy_from_slice(&c.throttle[..n]);
    MavMessage::ACTUATOR_OUTPUT_STATUS(ACTUATOR_OUTPUT_STATUS_DATA {
        time_usec: now.0,
        active: if n == 32 { u32::MAX } else { (1u32 << n) - 1 },
        actuator,
    })
}

/// The wire value of an outer kind.
pub fn outer_wire(k: OuterKind) -> CybOuterController {
    match k {
        OuterKind::Geometric => CybOuterController::CYB_OUTER_CONTROLLER_GEOMETRIC,
        OuterKind::Mpctc => CybOuterController::CYB_OUTER_CONTROLLER_MPCTC,
        OuterKind::Nmpc => CybOuterController::CYB_OUTER_CONTROLLER_NMPC,
        OuterKind::Nn => CybOuterController::CYB_OUTER_CONTROLLER_NN,
    }
}

/// The wire value of an inner kind.
pub fn inner_wire(k: InnerKind) -> CybInnerController {
    match k {
        InnerKind::Pid => CybInnerController::CYB_INNER_CONTROLLER_PID,
        InnerKind::Indi => CybInnerController::CYB_INNER_CONTROLLER_INDI,
    }
}

fn estimator_wire(k: EstimatorKind) -> CybEstimator {
    match k {
        EstimatorKind::Truth => CybEstimator::CYB_ESTIMATOR_TRUTH,
        EstimatorKind::Eskf => CybEstimator::CYB_ESTIMATOR_ESKF,
    }
}

/// CYB_CONTROLLER_STATUS. The solver fields come from the outer loop's diagnostics when it has a
/// solver (the MPCs: the last solve's iterations, KKT residual and cost, and the solve time it
/// assumes, `MPC_SOLVE_US`); without one they are 0 and NaN.
pub fn controller_status(v: &Vehicle, now: TimeUs, fallback: CybFallbackReason) -> MavMessage {
    let st = v.stack();
    let sel = st.selection();
    let (_, t, duration) = st.plan_progress();
    let err = st.state().map_or(f32::NAN, |s| (s.position_m - st.reference().flat.position_m).norm());
    let tr = st.thrust_rates();
    let (solve_time_us, iterations, kkt, cost) = st
        .outer_diagnostics()
        .map_or((0, 0, f32::NAN, f32::NAN), |d| (d.solve_time_us, d.iterations, d.kkt, d.cost));
    MavMessage::CYB_CONTROLLER_STATUS(CYB_CONTROLLER_STATUS_DATA {
        time_boot_ms: ms(now),
        outer: outer_wire(sel.outer),
        inner: inner_wire(sel.inner),
        fallback,
        fallback_count: st.counters().outer_fallbacks,
        solve_time_us,
        iterations,
        kkt,
        cost,
        trajectory_time: t,
        progress: if duration > 0.0 { (t / duration).clamp(0.0, 1.0) } else { 0.0 },
        tracking_error: err,
        thrust: tr.collective_thrust_n,
        rates: Frd::from_body(&tr.body_rate_radps).0,
        saturated_allocations: st.counters().saturated_allocations,
    })
}

/// CYB_ESTIMATOR_STATUS.
pub fn estimator_status(v: &Vehicle, now: TimeUs) -> MavMessage {
    let st = v.stack();
    let est = st.estimator();
    let mut m = CYB_ESTIMATOR_STATUS_DATA {
        time_boot_ms: ms(now),
        estimator: estimator_wire(est.kind()),
        healthy: u8::from(est.as_dyn().healthy()),
        std_dev: [f32::NAN; 15],
        test_ratio: [f32::NAN; 4],
        ..Default::default()
    };
    let mut health = CybSourceHealth::empty();
    if now.secs_since(st.last_imu().time) < 0.05 {
        health |= CybSourceHealth::CYB_SOURCE_HEALTH_IMU;
    }
    if st.rotor_feedback().is_some_and(|f| now.secs_since(f.time) < 0.05) {
        health |= CybSourceHealth::CYB_SOURCE_HEALTH_ROTOR_SPEED;
    }
    if let Some(b) = est.as_dyn().imu_bias() {
        m.gyro_bias = Frd::from_body(&b.gyro_radps).0;
        m.accel_bias = Frd::from_body(&b.accel_mps2).0;
    }
    if let EstimatorVariant::Eskf(e) = est {
        let d = e.covariance_diagonal();
        let sd = |i: usize| libm::sqrtf(d[i].max(0.0));
        let pos = variance_ned([d[0], d[1], d[2]]).map(|x| libm::sqrtf(x.max(0.0)));
        let vel = variance_ned([d[3], d[4], d[5]]).map(|x| libm::sqrtf(x.max(0.0)));
        let mut s = [0.0; 15];
        s[..3].copy_from_slice(&pos);
        s[3..6].copy_from_slice(&vel);
        // Body-frame error states: FLU → FRD keeps variances.
        for (i, x) in s.iter_mut().enumerate().skip(6) {
            *x = sd(i);
        }
        m.std_dev = s;
        let diag = e.diagnostics();
        let gates = &e.config().gates;
        let ratio =
            |nis: Option<f32>, gate: Gate, dof: usize| nis.map_or(f32::NAN, |n| n / gate.threshold(dof));
        m.test_ratio = [
            ratio(diag.mocap.last_nis, gates.mocap, 6),
            ratio(diag.gnss.last_nis, gates.gnss, 6),
            ratio(diag.baro.last_nis, gates.baro, 1),
            ratio(diag.mag.last_nis, gates.mag, 1),
        ];
        m.position_applied = diag.mocap.applied.saturating_add(diag.gnss.applied);
        m.position_rejected = diag.mocap.rejected.saturating_add(diag.gnss.rejected);
        m.baro_rejected = diag.baro.rejected;
        m.mag_rejected = diag.mag.rejected;
        let h = e.health();
        if h.position_fresh {
            health |= CybSourceHealth::CYB_SOURCE_HEALTH_POSITION;
        }
        if diag.baro.applied > 0 {
            health |= CybSourceHealth::CYB_SOURCE_HEALTH_BARO;
        }
        if diag.mag.applied > 0 {
            health |= CybSourceHealth::CYB_SOURCE_HEALTH_MAG;
        }
    } else if est.as_dyn().healthy() {
        health |= CybSourceHealth::CYB_SOURCE_HEALTH_POSITION;
    }
    m.source_health = health;
    MavMessage::CYB_ESTIMATOR_STATUS(m)
}

/// CYB_TRAJECTORY_PROGRESS.
pub fn trajectory_progress(v: &Vehicle, now: TimeUs, loaded: LoadedInfo) -> MavMessage {
    let st = v.stack();
    let (active, t, duration) = st.plan_progress();
    let traj = st.trajectory();
    let flying_it = st.mode() == FlightMode::Trajectory && active == ActivePlan::Loaded;
    let state = match (traj.is_some(), flying_it, st.trajectory_finished()) {
        (false, _, _) => CybTrajectoryState::CYB_TRAJECTORY_STATE_NONE,
        (true, true, _) => CybTrajectoryState::CYB_TRAJECTORY_STATE_ACTIVE,
        (true, false, true) => CybTrajectoryState::CYB_TRAJECTORY_STATE_FINISHED,
        (true, false, false) => CybTrajectoryState::CYB_TRAJECTORY_STATE_LOADED,
    };
    let (time, dur, segment) = match traj {
        Some(tr) if flying_it => {
            let seg =
                (0..tr.len()).rev().find(|&i| tr.segment_start_s(i).is_some_and(|s| s <= t)).unwrap_or(0);
            (t, duration, seg as u16)
        }
        Some(tr) => (0.0, cyb_core::graph::Trajectory::duration_s(tr), 0),
        None => (0.0, 0.0, 0),
    };
    MavMessage::CYB_TRAJECTORY_PROGRESS(CYB_TRAJECTORY_PROGRESS_DATA {
        time_boot_ms: ms(now),
        trajectory_id: loaded.id,
        state,
        segment_count: traj.map_or(0, |t| t.len() as u16),
        segment,
        time,
        duration: dur,
        crc32: loaded.crc32,
    })
}

/// CYB_CONTROLLER_VARIANTS.
pub fn controller_variants(v: &Vehicle) -> MavMessage {
    let bits = |compiled: &mut dyn Iterator<Item = usize>| compiled.fold(0u8, |b, i| b | (1 << i));
    let sel = v.stack().selection();
    let outer = bits(&mut OuterKind::ALL.iter().enumerate().filter(|(_, k)| k.is_compiled()).map(|(i, _)| i));
    let inner = bits(&mut InnerKind::ALL.iter().enumerate().filter(|(_, k)| k.is_compiled()).map(|(i, _)| i));
    let est =
        bits(&mut EstimatorKind::ALL.iter().enumerate().filter(|(_, k)| k.is_compiled()).map(|(i, _)| i));
    MavMessage::CYB_CONTROLLER_VARIANTS(CYB_CONTROLLER_VARIANTS_DATA {
        outer_compiled: outer,
        inner_compiled: inner,
        estimator_compiled: est,
        outer: outer_wire(sel.outer),
        inner: inner_wire(sel.inner),
        estimator: estimator_wire(sel.estimator),
    })
}

/// AUTOPILOT_VERSION with our capabilities.
pub fn autopilot_version() -> MavMessage {
    use MavProtocolCapability as C;
    let mut custom = [0u8; 8];
    let sha = option_env!("CYB_GIT_SHA").unwrap_or("dev").as_bytes();
    let n = sha.len().min(8);
    custom[..n].copy_from_slice(&sha[..n]);
    MavMessage::AUTOPILOT_VERSION(AUTOPILOT_VERSION_DATA {
        capabilities: C::MAV_PROTOCOL_CAPABILITY_MAVLINK2
            | C::MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST
            | C::MAV_PROTOCOL_CAPABILITY_COMMAND_INT
            | C::MAV_PROTOCOL_CAPABILITY_FLIGHT_TERMINATION,
        flight_sw_version: crate::FLIGHT_SW_VERSION,
        flight_custom_version: custom,
        vendor_id: 0,
        product_id: 0,
        uid: 0x4359_4246_4c49_4754, // "CYBFLIGT"
        ..Default::default()
    })
}
