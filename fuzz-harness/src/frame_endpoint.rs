//! Bytes into the vehicle's receiver, messages into the endpoint (crate docs).
//!
//! Invariants checked:
//! - nothing panics (the receiver, the decoder, [`Endpoint::handle`](cyb_endpoint::Endpoint::handle),
//!   [`Vehicle::tick`](cyb_endpoint::Vehicle::tick), [`Endpoint::poll`](cyb_endpoint::Endpoint::poll));
//! - the receiver never refuses bytes once drained: whatever partial frame it holds, a push of a
//!   chunk up to [`MAX_CHUNK_BYTES`] fits, so its queue cannot stay full;
//! - nothing leaves the link stuck: after the input, a ground station that sends HEARTBEAT and a
//!   PARAM_REQUEST_READ gets the PARAM_VALUE within [`RECOVERY_ATTEMPTS`] tries (the first tries may
//!   be swallowed by a partial frame the garbage started, as on a real link).

use crate::rig::{GCS, Rig};
use arbitrary::{Arbitrary, Unstructured};
use cyb_params::ParamId;
use cyb_protocol::dialect::*;
use cyb_protocol::framing::{Encoder, Receiver};
use cyb_protocol::{MavMessage, MavlinkVersion, Message};

/// Longest chunk pushed at once [bytes].
pub const MAX_CHUNK_BYTES: usize = 64;

/// Most ticks one input runs (bounds the time per input).
pub const MAX_TICKS: u32 = 3000;

/// Tries a ground station gets to have its parameter read answered after the input. A frame the
/// garbage started can swallow up to 280 bytes of what follows; one try is some 60 bytes.
pub const RECOVERY_ATTEMPTS: usize = 8;

/// The parameter read at the end of every input.
const PROBE: ParamId = ParamId::CtlOuter;

/// The link: the receiver, the rig behind it and our own encoder for the ground station's frames.
struct Link {
    rx: Receiver,
    rig: Rig,
    gcs: Encoder,
    ticks: u32,
}

impl Link {
    fn new() -> Self {
        Self {
            rx: Receiver::new(),
            rig: Rig::new(),
            gcs: Encoder::new(GCS.system_id as u8, GCS.component_id),
            ticks: 0,
        }
    }

    /// Pushes `bytes` in chunks of at most [`MAX_CHUNK_BYTES`] and hands every message to the
    /// endpoint, draining after each chunk.
    fn push(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(MAX_CHUNK_BYTES) {
            let taken = self.rx.push(chunk);
            assert_eq!(taken, chunk.len(), "a drained receiver refused bytes: its queue stayed full");
            while let Some((header, msg)) = self.rx.next() {
                self.rig.handle(&header, &msg);
            }
        }
    }

    fn tick(&mut self, ticks: u32) {
        let ticks = ticks.min(MAX_TICKS.saturating_sub(self.ticks));
        self.ticks += ticks;
        self.rig.run_ticks(ticks);
    }

    fn send(&mut self, msg: &MavMessage) {
        let frame = self.gcs.encode(msg);
        self.push(frame.raw_bytes());
    }

    /// The ground station's probe: HEARTBEAT, then a read of [`PROBE`] by index; the PARAM_VALUE
    /// must come within [`RECOVERY_ATTEMPTS`] tries.
    fn assert_answers(&mut self) {
        self.rig.take_sent();
        for _ in 0..RECOVERY_ATTEMPTS {
            self.send(&heartbeat());
            self.send(&param_read(PROBE.index() as i16));
            self.tick(1);
            let answered =
                self.rig.take_sent().iter().any(
                    |m| matches!(m, MavMessage::PARAM_VALUE(v) if v.param_index == PROBE.index() as u16),
                );
            if answered {
                return;
            }
        }
        panic!("no PARAM_VALUE after {RECOVERY_ATTEMPTS} HEARTBEAT + PARAM_REQUEST_READ: the link is stuck");
    }
}

fn heartbeat() -> MavMessage {
    MavMessage::HEARTBEAT(HEARTBEAT_DATA {
        custom_mode: 0,
        mavtype: MavType::MAV_TYPE_GCS,
        autopilot: MavAutopilot::MAV_AUTOPILOT_INVALID,
        base_mode: MavModeFlag::empty(),
        system_status: MavState::MAV_STATE_ACTIVE,
        mavlink_version: 3,
    })
}

fn param_read(index: i16) -> MavMessage {
    MavMessage::PARAM_REQUEST_READ(PARAM_REQUEST_READ_DATA {
        param_index: index,
        target_system: 1,
        target_component: 1,
        param_id: "".into(),
    })
}

/// Arbitrary bytes (crate docs). Each control byte `c` is followed by a chunk of `(c & 0x3f) + 1`
/// bytes; `c >> 6` says how far time moves after it: not at all, one tick, 20 ticks or 250 ticks.
pub fn run_bytes(data: &[u8]) {
    let mut link = Link::new();
    let mut rest = data;
    while let Some((&control, tail)) = rest.split_first() {
        let n = (usize::from(control & 0x3f) + 1).min(tail.len());
        let (chunk, tail) = tail.split_at(n);
        link.push(chunk);
        link.tick([0, 1, 20, 250][usize::from(control >> 6)]);
        rest = tail;
    }
    link.assert_answers();
}

/// One step of a structured input.
#[derive(Arbitrary, Debug)]
enum Step {
    /// A command the endpoint runs, with arbitrary parameters.
    Command { which: u8, params: [f32; 7], confirmation: u8 },
    /// A small-integer command parameter set: arm = 1, modes, message ids.
    CommandInt { which: u8, params: [i8; 7] },
    /// A PARAM_SET of a real parameter (by index into the table) to an arbitrary value.
    ParamSet { index: u8, value: f32 },
    /// A PARAM_SET of a real parameter to a value within its range (`fraction` of the way).
    ParamSetInRange { index: u8, fraction: u8 },
    /// PARAM_REQUEST_LIST.
    ParamList,
    /// PARAM_REQUEST_READ by index (any, negative ones by the name of `name`).
    ParamRead { index: i16, name: u8 },
    /// Any message of the dialect: its id from the list of ids, its payload as given.
    Raw { id: u16, payload: Vec<u8> },
    /// A trajectory BEGIN with arbitrary fields.
    Begin { id: u8, count: u8, crc32: u32, flags: u8 },
    /// A hold segment of upload `id`, `seq`, `duration` tenths of a second.
    Segment { id: u8, seq: u8, duration: u8 },
    /// Raw noise on the link.
    Noise(Vec<u8>),
    /// The next message with one bit flipped.
    FlipNext { bit: u16 },
    /// Ticks (up to 255 ms).
    Run(u8),
    /// A clock jump (up to 65 s) then one tick.
    Jump(u16),
}

/// Commands the endpoint handles, and a few it does not (the deprecated ones are still sent by
/// older ground stations).
#[allow(deprecated)]
const COMMANDS: [MavCmd; 16] = [
    MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
    MavCmd::MAV_CMD_NAV_TAKEOFF,
    MavCmd::MAV_CMD_NAV_LAND,
    MavCmd::MAV_CMD_MISSION_START,
    MavCmd::MAV_CMD_DO_PAUSE_CONTINUE,
    MavCmd::MAV_CMD_DO_FLIGHTTERMINATION,
    MavCmd::MAV_CMD_DO_SET_STANDARD_MODE,
    MavCmd::MAV_CMD_DO_SET_MODE,
    MavCmd::MAV_CMD_SET_MESSAGE_INTERVAL,
    MavCmd::MAV_CMD_GET_MESSAGE_INTERVAL,
    MavCmd::MAV_CMD_REQUEST_MESSAGE,
    MavCmd::MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES,
    MavCmd::MAV_CMD_CYB_SELECT_CONTROLLER,
    MavCmd::MAV_CMD_NAV_WAYPOINT,
    MavCmd::MAV_CMD_PREFLIGHT_REBOOT_SHUTDOWN,
    MavCmd::MAV_CMD_DO_REPOSITION,
];

fn command_long(which: u8, p: [f32; 7], confirmation: u8) -> MavMessage {
    crate::rig::command_long(COMMANDS[usize::from(which) % COMMANDS.len()], p, confirmation)
}

fn param_set(id: ParamId, value: f32) -> MavMessage {
    MavMessage::PARAM_SET(PARAM_SET_DATA {
        param_value: value,
        target_system: 1,
        target_component: 1,
        param_id: id.meta().name.into(),
        param_type: MavParamType::MAV_PARAM_TYPE_REAL32,
    })
}

fn param_id(index: u8) -> ParamId {
    ParamId::ALL[usize::from(index) % ParamId::ALL.len()]
}

/// The message a step sends, if it sends one.
fn message(step: &Step) -> Option<MavMessage> {
    Some(match *step {
        Step::Command { which, params, confirmation } => command_long(which, params, confirmation),
        Step::CommandInt { which, params } => command_long(which, params.map(f32::from), 0),
        Step::ParamSet { index, value } => param_set(param_id(index), value),
        Step::ParamSetInRange { index, fraction } => {
            let id = param_id(index);
            let m = id.meta();
            let value = m.min + (m.max - m.min) * f32::from(fraction) / 255.0;
            param_set(id, value)
        }
        Step::ParamList => {
            MavMessage::PARAM_REQUEST_LIST(PARAM_REQUEST_LIST_DATA { target_system: 1, target_component: 1 })
        }
        Step::ParamRead { index, name } => MavMessage::PARAM_REQUEST_READ(PARAM_REQUEST_READ_DATA {
            param_index: index,
            target_system: 1,
            target_component: 1,
            param_id: param_id(name).meta().name.into(),
        }),
        Step::Raw { id, ref payload } => {
            let ids = MavMessage::all_ids();
            let id = ids[usize::from(id) % ids.len()];
            MavMessage::parse(MavlinkVersion::V2, id, payload).ok()?
        }
        Step::Begin { id, count, crc32, flags } => {
            MavMessage::CYB_TRAJECTORY_BEGIN(CYB_TRAJECTORY_BEGIN_DATA {
                target_system: 1,
                target_component: 1,
                trajectory_id: u32::from(id % 4),
                segment_count: u16::from(count),
                crc32,
                flags: CybTrajectoryFlags::from_bits_truncate(flags),
            })
        }
        Step::Segment { id, seq, duration } => {
            let hold = cyb_core::trajectory::PolySegment::hold(
                cyb_core::frames::Vec3::new(0.0, 0.0, 1.0),
                0.0,
                f32::from(duration) / 10.0,
            );
            MavMessage::CYB_TRAJECTORY_SEGMENT(
                cyb_protocol::trajectory_wire::WireSegment::from_segment(&hold).to_message(
                    1,
                    1,
                    u32::from(id % 4),
                    u16::from(seq),
                ),
            )
        }
        Step::Noise(_) | Step::FlipNext { .. } | Step::Run(_) | Step::Jump(_) => return None,
    })
}

/// A structured sequence of steps (crate docs); the same invariants as [`run_bytes`].
pub fn run_messages(data: &[u8]) {
    let mut u = Unstructured::new(data);
    let mut link = Link::new();
    let mut flip: Option<u16> = None;
    while !u.is_empty() {
        let Ok(step) = Step::arbitrary(&mut u) else { break };
        match &step {
            Step::Noise(bytes) => link.push(bytes),
            Step::FlipNext { bit } => flip = Some(*bit),
            Step::Run(ms) => link.tick(u32::from(*ms)),
            Step::Jump(ms) => {
                if link.ticks < MAX_TICKS {
                    link.ticks += 1;
                    link.rig.jump(u64::from(*ms) * 1000);
                }
            }
            _ => {
                let Some(msg) = message(&step) else { continue };
                let mut raw = link.gcs.encode(&msg).raw_bytes().to_vec();
                if let Some(bit) = flip.take() {
                    let bit = usize::from(bit) % (8 * raw.len());
                    raw[bit / 8] ^= 1 << (bit % 8);
                }
                link.push(&raw);
            }
        }
    }
    link.assert_answers();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_clean_link_answers_at_once() {
        let mut link = Link::new();
        link.send(&heartbeat());
        link.send(&param_read(PROBE.index() as i16));
        let sent = link.rig.take_sent();
        assert!(sent.iter().any(|m| matches!(m, MavMessage::PARAM_VALUE(_))), "{sent:?}");
    }

    #[test]
    #[should_panic(expected = "the link is stuck")]
    fn the_probe_fails_on_a_link_that_does_not_answer() {
        // A vehicle with another system id ignores the probe's reads (addressed to system 1).
        let mut link = Link::new();
        link.rig.endpoint = cyb_endpoint::Endpoint::new(cyb_endpoint::EndpointConfig {
            system_id: 2,
            ..cyb_endpoint::EndpointConfig::default()
        });
        link.assert_answers();
    }

    #[test]
    fn a_frame_started_by_garbage_delays_but_does_not_block_the_probe() {
        // A MAVLink 2 start, a 255-byte length and nothing else: it swallows what follows.
        run_bytes(&[0x03, 0xfd, 0xff, 0x00, 0x00]);
    }
}
