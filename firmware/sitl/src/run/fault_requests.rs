//! The SITL host's answer to fault injection over MAVLink: CYB_FAULT_INJECT (inject, clear all,
//! list) and the standard MAV_CMD_INJECT_FAILURE, handled before the firmware's endpoint sees them
//! (the firmware on a board refuses CYB_FAULT_INJECT as unsupported). Faults go into the
//! simulator ([`cyb_sim::faults`]); every change is announced by the endpoint as a STATUSTEXT.
//!
//! MAV_CMD_INJECT_FAILURE (PX4's failure injection, `param1` unit, `param2` type, `param3`
//! instance) maps onto the same faults: unit GYRO/ACCEL → IMU, MAG, BARO, GPS → position source,
//! BATTERY, MOTOR (instance 0 = motor 1) and MAVLINK_SIGNAL → link loss; type OK clears every
//! fault, OFF is a dropout (a dead motor), STUCK is stuck. Other units or types are answered
//! UNSUPPORTED.

use cyb_protocol::MavMessage;
use cyb_protocol::dialect::*;
use cyb_sim::{Fault, FaultKind, FaultSpec, SensorId, Simulator};

/// What a request came to, for the caller to send and say.
pub struct Handled {
    /// The reply messages, in order.
    pub replies: Vec<MavMessage>,
    /// Why a request was refused, for a STATUSTEXT.
    pub refusal: Option<String>,
}

/// The dialect's value of `kind`.
fn wire_kind(kind: FaultKind) -> CybFaultKind {
    use CybFaultKind as W;
    match kind {
        FaultKind::SensorDropout => W::CYB_FAULT_KIND_SENSOR_DROPOUT,
        FaultKind::SensorStuck => W::CYB_FAULT_KIND_SENSOR_STUCK,
        FaultKind::SensorBias => W::CYB_FAULT_KIND_SENSOR_BIAS,
        FaultKind::Motor => W::CYB_FAULT_KIND_MOTOR,
        FaultKind::GnssJump => W::CYB_FAULT_KIND_GNSS_JUMP,
        FaultKind::LinkLoss => W::CYB_FAULT_KIND_LINK_LOSS,
        FaultKind::WindGust => W::CYB_FAULT_KIND_WIND_GUST,
    }
}

fn status(
    header: &cyb_protocol::MavHeader,
    result: CybFaultResult,
    fault: Option<&Fault>,
    now_s: f64,
    index: u8,
    count: u8,
) -> MavMessage {
    let (kind, instance, magnitude, start, remaining) = match fault {
        Some(f) => (
            wire_kind(f.kind),
            f.instance,
            f.magnitude as f32,
            f.start.as_secs_f64() as f32,
            f.end.map_or(-1.0, |e| (e.as_secs_f64() - now_s).max(0.0) as f32),
        ),
        None => (CybFaultKind::CYB_FAULT_KIND_SENSOR_DROPOUT, 0, 0.0, 0.0, -1.0),
    };
    MavMessage::CYB_FAULT_STATUS(CYB_FAULT_STATUS_DATA {
        target_system: header.system_id as u8,
        target_component: header.component_id,
        result,
        kind,
        instance,
        magnitude,
        start,
        remaining,
        fault_index: index,
        fault_count: count,
    })
}

/// True when `msg` is a fault request for us (`system_id`): what [`handle`] answers.
pub fn is_request(system_id: u8, msg: &MavMessage) -> bool {
    match msg {
        MavMessage::CYB_FAULT_INJECT(m) => m.target_system == 0 || m.target_system == system_id,
        MavMessage::COMMAND_LONG(c) => {
            c.command == MavCmd::MAV_CMD_INJECT_FAILURE
                && (c.target_system == 0 || c.target_system == system_id)
        }
        _ => false,
    }
}

/// Handles `msg` when it is a fault request for us (`system_id`); `None` when it is not one.
pub fn handle(
    sim: &mut Simulator,
    system_id: u8,
    header: &cyb_protocol::MavHeader,
    msg: &MavMessage,
) -> Option<Handled> {
    let now = sim.time();
    let now_s = now.as_secs_f64();
    let rotors = sim.rotor_speeds_radps().len();
    match msg {
        MavMessage::CYB_FAULT_INJECT(m) if m.target_system == 0 || m.target_system == system_id => {
            let mut refusal = None;
            let count = |sim: &Simulator| sim.faults().held().count().min(255) as u8;
            let replies = match m.action {
                CybFaultAction::CYB_FAULT_ACTION_INJECT => {
                    let fault = FaultSpec::from_wire(m.kind as u8, m.instance, m.magnitude, m.duration)
                        .and_then(|s| s.to_fault(now, rotors))
                        .and_then(|f| sim.faults_mut().inject(now, f).map(|()| f));
                    match fault {
                        Ok(f) => vec![status(
                            header,
                            CybFaultResult::CYB_FAULT_RESULT_ACCEPTED,
                            Some(&f),
                            now_s,
                            0,
                            count(sim),
                        )],
                        Err(e) => {
                            refusal = Some(format!("fault refused: {e}"));
                            let mut reply = status(
                                header,
                                CybFaultResult::CYB_FAULT_RESULT_INVALID,
                                None,
                                now_s,
                                0,
                                count(sim),
                            );
                            if let MavMessage::CYB_FAULT_STATUS(r) = &mut reply {
                                r.kind = m.kind;
                                r.instance = m.instance;
                                r.magnitude = m.magnitude;
                            }
                            vec![reply]
                        }
                    }
                }
                CybFaultAction::CYB_FAULT_ACTION_CLEAR_ALL => {
                    let n = sim.faults_mut().clear_all(now).min(255) as u8;
                    vec![status(header, CybFaultResult::CYB_FAULT_RESULT_CLEARED, None, now_s, 0, n)]
                }
                CybFaultAction::CYB_FAULT_ACTION_LIST => {
                    let held: Vec<Fault> = sim.faults().held().copied().collect();
                    let n = held.len().min(255) as u8;
                    if held.is_empty() {
                        vec![status(header, CybFaultResult::CYB_FAULT_RESULT_LISTED, None, now_s, 0, 0)]
                    } else {
                        held.iter()
                            .enumerate()
                            .map(|(i, f)| {
                                status(
                                    header,
                                    CybFaultResult::CYB_FAULT_RESULT_LISTED,
                                    Some(f),
                                    now_s,
                                    i as u8,
                                    n,
                                )
                            })
                            .collect()
                    }
                }
            };
            Some(Handled { replies, refusal })
        }
        MavMessage::COMMAND_LONG(c)
            if c.command == MavCmd::MAV_CMD_INJECT_FAILURE
                && (c.target_system == 0 || c.target_system == system_id) =>
        {
            let result = inject_failure(sim, c.param1, c.param2, c.param3);
            Some(Handled {
                replies: vec![MavMessage::COMMAND_ACK(COMMAND_ACK_DATA {
                    command: MavCmd::MAV_CMD_INJECT_FAILURE,
                    result,
                    target_system: header.system_id as u8,
                    target_component: header.component_id,
                    ..Default::default()
                })],
                refusal: None,
            })
        }
        _ => None,
    }
}

/// MAV_CMD_INJECT_FAILURE mapped onto the simulator's faults (module docs). The values are
/// common.xml's FAILURE_UNIT and FAILURE_TYPE.
fn inject_failure(sim: &mut Simulator, unit: f32, kind: f32, instance: f32) -> MavResult {
    const OK: u32 = 0;
    const OFF: u32 = 1;
    const STUCK: u32 = 2;
    let now = sim.time();
    let (unit, kind) = (unit as u32, kind as u32);
    if kind == OK {
        sim.faults_mut().clear_all(now);
        return MavResult::MAV_RESULT_ACCEPTED;
    }
    let sensor = match unit {
        0 | 1 => Some(SensorId::Imu), // gyro, accelerometer
        2 => Some(SensorId::Mag),
        3 => Some(SensorId::Baro),
        4 => Some(SensorId::Position), // GPS
        100 => Some(SensorId::Battery),
        _ => None,
    };
    let (fault_kind, instance) = match (unit, kind, sensor) {
        (101, OFF, _) => (FaultKind::Motor, (instance.max(0.0) as u8).saturating_add(1)),
        (105, OFF, _) => (FaultKind::LinkLoss, 0),
        (_, OFF, Some(s)) => (FaultKind::SensorDropout, s as u8),
        (_, STUCK, Some(s)) => (FaultKind::SensorStuck, s as u8),
        _ => return MavResult::MAV_RESULT_UNSUPPORTED,
    };
    let fault = Fault { kind: fault_kind, instance, magnitude: 0.0, start: now, end: None };
    match sim.faults_mut().inject(now, fault) {
        Ok(()) => MavResult::MAV_RESULT_ACCEPTED,
        Err(_) => MavResult::MAV_RESULT_DENIED,
    }
}
