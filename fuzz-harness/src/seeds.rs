//! The seed inputs of the committed corpus that are not files of the repository: MAVLink byte
//! streams and structured inputs, built with our own encoder (`docs/fuzzing.md` says how to write
//! them out).

use crate::rig::{GCS, command_long};
use cyb_params::ParamId;
use cyb_protocol::MavMessage;
use cyb_protocol::dialect::*;
use cyb_protocol::framing::Encoder;

fn command(command: MavCmd, p: [f32; 7]) -> MavMessage {
    command_long(command, p, 0)
}

/// A ground station's session: heartbeat, parameter list and read and set, arm, takeoff, an
/// upload of one hold segment, start, land.
fn session() -> Vec<MavMessage> {
    let hold = cyb_core::trajectory::PolySegment::hold(cyb_core::frames::Vec3::new(0.0, 0.0, 1.0), 0.0, 1.0);
    let wire = cyb_protocol::trajectory_wire::WireSegment::from_segment(&hold);
    vec![
        MavMessage::HEARTBEAT(HEARTBEAT_DATA {
            custom_mode: 0,
            mavtype: MavType::MAV_TYPE_GCS,
            autopilot: MavAutopilot::MAV_AUTOPILOT_INVALID,
            base_mode: MavModeFlag::empty(),
            system_status: MavState::MAV_STATE_ACTIVE,
            mavlink_version: 3,
        }),
        MavMessage::PARAM_REQUEST_LIST(PARAM_REQUEST_LIST_DATA { target_system: 1, target_component: 1 }),
        MavMessage::PARAM_REQUEST_READ(PARAM_REQUEST_READ_DATA {
            param_index: -1,
            target_system: 1,
            target_component: 1,
            param_id: ParamId::CtlOuter.meta().name.into(),
        }),
        MavMessage::PARAM_SET(PARAM_SET_DATA {
            param_value: 120.0,
            target_system: 1,
            target_component: 1,
            param_id: ParamId::IndiRateKx.meta().name.into(),
            param_type: MavParamType::MAV_PARAM_TYPE_REAL32,
        }),
        command(MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
        command(MavCmd::MAV_CMD_NAV_TAKEOFF, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]),
        MavMessage::CYB_TRAJECTORY_BEGIN(CYB_TRAJECTORY_BEGIN_DATA {
            target_system: 1,
            target_component: 1,
            trajectory_id: 1,
            segment_count: 1,
            crc32: cyb_protocol::trajectory_wire::crc32_of([wire]),
            flags: CybTrajectoryFlags::empty(),
        }),
        MavMessage::CYB_TRAJECTORY_SEGMENT(wire.to_message(1, 1, 1, 0)),
        command(MavCmd::MAV_CMD_MISSION_START, [0.0; 7]),
        command(MavCmd::MAV_CMD_NAV_LAND, [0.0; 7]),
        MavMessage::TIMESYNC(TIMESYNC_DATA { tc1: 0, ts1: 5, target_system: 1, target_component: 1 }),
    ]
}

/// `frame_endpoint` seeds, each with its name: the session as one stream cut in chunks of
/// several sizes, with time advancing after each chunk (the target's control bytes).
pub fn frame_endpoint() -> Vec<(&'static str, Vec<u8>)> {
    let mut encoder = Encoder::new(GCS.system_id as u8, GCS.component_id);
    let stream: Vec<u8> = session().iter().flat_map(|m| encoder.encode(m).raw_bytes().to_vec()).collect();
    let mut seeds = Vec::new();
    for (name, chunk, time) in
        [("session_chunks_64", 64, 2u8), ("session_chunks_7", 7, 1), ("session_chunks_33", 33, 3)]
    {
        let mut input = Vec::new();
        for c in stream.chunks(chunk) {
            input.push((time << 6) | (c.len() as u8 - 1));
            input.extend_from_slice(c);
        }
        seeds.push((name, input));
    }
    seeds
}
