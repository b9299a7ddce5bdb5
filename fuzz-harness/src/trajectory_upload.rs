//! The trajectory upload state machine, through the real endpoint (crate docs).
//!
//! The input is a sequence of [`Op`]s: BEGINs of planned uploads (right or wrong CRC, too many or
//! no segments, any flags), segments in any order, duplicated, corrupted, out of range or from
//! another sender, cancels, commands that arm and fly (so uploads meet a busy vehicle), ticks and
//! clock jumps. After every op:
//! - the loaded trajectory is either the one loaded before the op or, when the op produced an
//!   ACCEPTED ack, exactly the complete upload that ack names (looked up by its CRC among what the
//!   harness planned): never a mix, never a prefix, never a corrupted copy;
//! - every ACCEPTED ack names an upload the harness planned with its true CRC, and the trajectory
//!   loaded after it is that upload.

use crate::rig::{GCS, Rig};
use arbitrary::{Arbitrary, Unstructured};
use cyb_core::frames::Vec3;
use cyb_core::trajectory::{PiecewisePolynomial, PolySegment};
use cyb_protocol::dialect::*;
use cyb_protocol::trajectory_wire::{WireSegment, crc32_of};
use cyb_protocol::{MavHeader, MavMessage};
use std::collections::HashMap;

/// Another ground station, whose segments must never land in our upload.
const OTHER: MavHeader = MavHeader { system_id: 254, component_id: 190, sequence: 0 };

/// Most ticks one input runs (bounds the time per input).
const MAX_TICKS: u32 = 4000;

/// One input event.
#[derive(Arbitrary, Debug)]
enum Op {
    /// BEGIN of upload `id` with `count` segments drawn from `shape`; `true_crc` false sends a wrong
    /// CRC; `flags` as given (cancel, start on accept).
    Begin { id: u8, count: u8, shape: u8, true_crc: bool, flags: u8, other: bool },
    /// Segment `seq` of upload `id` as planned (a hold segment when `seq` is past its end), with
    /// byte `corrupt` of the payload flipped when given.
    Segment { id: u8, seq: u8, corrupt: Option<u8>, other: bool },
    /// The segment the vehicle asked for last, as planned.
    Requested,
    /// Every segment of upload `id` from `from` on, in order.
    Rest { id: u8, from: u8 },
    /// A BEGIN with the cancel flag for upload `id`.
    Cancel { id: u8 },
    /// A command: arm, takeoff, start, land, disarm, hold.
    Command(u8),
    /// Ticks, up to 255 ms.
    Run(u8),
    /// A clock jump of up to 65 s, then one tick.
    Jump(u16),
}

/// The segments of a planned upload: `count` hold segments at one point (so they join), with
/// durations from `shape`; with `shape`'s top bit set, each at a different point (so they do not).
fn plan(count: u8, shape: u8) -> Vec<WireSegment> {
    (0..count)
        .map(|i| {
            let x = if shape & 0x80 != 0 { f32::from(i) } else { 0.0 };
            let duration_s = 0.2 + f32::from((shape & 0x7f).wrapping_add(i) % 7) * 0.3;
            WireSegment::from_segment(&PolySegment::hold(Vec3::new(x, 0.0, 1.0), 0.0, duration_s))
        })
        .collect()
}

fn begin(id: u32, count: u16, crc32: u32, flags: u8) -> MavMessage {
    MavMessage::CYB_TRAJECTORY_BEGIN(CYB_TRAJECTORY_BEGIN_DATA {
        target_system: 1,
        target_component: 1,
        trajectory_id: id,
        segment_count: count,
        crc32,
        flags: CybTrajectoryFlags::from_bits_truncate(flags),
    })
}

const COMMANDS: [(MavCmd, [f32; 7]); 6] = [
    (MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
    (MavCmd::MAV_CMD_NAV_TAKEOFF, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]),
    (MavCmd::MAV_CMD_MISSION_START, [0.0; 7]),
    (MavCmd::MAV_CMD_NAV_LAND, [0.0; 7]),
    (MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, [0.0, 21196.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
    (MavCmd::MAV_CMD_DO_PAUSE_CONTINUE, [0.0; 7]),
];

/// The harness's side: what it planned, and what the vehicle asked for.
struct Gcs {
    rig: Rig,
    /// The planned segments of each upload id (the last BEGIN's plan).
    plans: HashMap<u32, Vec<WireSegment>>,
    /// Every plan sent with its true CRC, by that CRC.
    by_crc: HashMap<u32, PiecewisePolynomial>,
    /// The last segment request: (id, seq).
    requested: Option<(u32, u16)>,
    ticks: u32,
    /// ACCEPTED acks seen.
    accepted: usize,
}

impl Gcs {
    fn new() -> Self {
        Self {
            rig: Rig::new(),
            plans: HashMap::new(),
            by_crc: HashMap::new(),
            requested: None,
            ticks: 0,
            accepted: 0,
        }
    }

    fn send(&mut self, header: &MavHeader, msg: &MavMessage) {
        self.rig.handle(header, msg);
    }

    fn segment(&self, id: u32, seq: u16) -> WireSegment {
        self.plans
            .get(&id)
            .and_then(|p| p.get(usize::from(seq)))
            .copied()
            .unwrap_or_else(|| plan(1, seq as u8)[0])
    }

    fn send_segment(&mut self, header: &MavHeader, id: u32, seq: u16, corrupt: Option<u8>) {
        let mut m = self.segment(id, seq).to_message(1, 1, id, seq);
        if let Some(byte) = corrupt {
            flip(&mut m, byte);
        }
        self.send(header, &MavMessage::CYB_TRAJECTORY_SEGMENT(m));
    }

    fn tick(&mut self, ticks: u32) {
        let ticks = ticks.min(MAX_TICKS.saturating_sub(self.ticks));
        self.ticks += ticks;
        self.rig.run_ticks(ticks);
    }

    fn apply(&mut self, op: &Op) {
        match *op {
            Op::Begin { id, count, shape, true_crc, flags, other } => {
                let id = u32::from(id % 4);
                let segments = plan(count, shape);
                let crc = crc32_of(segments.iter().copied());
                if true_crc && !segments.is_empty() {
                    let poly: Vec<PolySegment> = segments.iter().map(WireSegment::to_segment).collect();
                    if let Ok(p) = PiecewisePolynomial::from_segments(&poly) {
                        self.by_crc.insert(crc, p);
                    }
                }
                let crc = if true_crc { crc } else { crc ^ 0x5a5a_0001 };
                let cancel = CybTrajectoryFlags::CYB_TRAJECTORY_FLAGS_CANCEL.bits();
                if !other && flags & cancel == 0 {
                    self.plans.insert(id, segments);
                }
                let header = if other { OTHER } else { GCS };
                self.send(&header, &begin(id, u16::from(count), crc, flags));
            }
            Op::Segment { id, seq, corrupt, other } => {
                let header = if other { OTHER } else { GCS };
                self.send_segment(&header, u32::from(id % 4), u16::from(seq), corrupt);
            }
            Op::Requested => {
                if let Some((id, seq)) = self.requested {
                    self.send_segment(&GCS, id, seq, None);
                }
            }
            Op::Rest { id, from } => {
                let id = u32::from(id % 4);
                let n = self.plans.get(&id).map_or(0, Vec::len);
                for seq in usize::from(from)..n {
                    self.send_segment(&GCS, id, seq as u16, None);
                }
            }
            Op::Cancel { id } => {
                let cancel = CybTrajectoryFlags::CYB_TRAJECTORY_FLAGS_CANCEL.bits();
                self.send(&GCS, &begin(u32::from(id % 4), 0, 0, cancel));
            }
            Op::Command(which) => {
                let (command, p) = COMMANDS[usize::from(which) % COMMANDS.len()];
                self.send(&GCS, &crate::rig::command_long(command, p, 0));
            }
            Op::Run(ms) => self.tick(u32::from(ms)),
            Op::Jump(ms) => {
                if self.ticks < MAX_TICKS {
                    self.ticks += 1;
                    self.rig.jump(u64::from(ms) * 1000);
                }
            }
        }
    }

    /// The invariants after an op that loaded `before` → now (module docs).
    fn check(&mut self, before: &Option<PiecewisePolynomial>, op: &Op) {
        let sent = self.rig.take_sent();
        let mut accepted = Vec::new();
        for m in &sent {
            match m {
                MavMessage::CYB_TRAJECTORY_REQUEST_SEGMENT(r) if r.target_system == GCS.system_id as u8 => {
                    self.requested = Some((r.trajectory_id, r.seq));
                }
                MavMessage::CYB_TRAJECTORY_ACK(a)
                    if a.result == CybTrajectoryResult::CYB_TRAJECTORY_RESULT_ACCEPTED =>
                {
                    accepted.push(a.crc32);
                }
                _ => {}
            }
        }
        self.accepted += accepted.len();
        let now = self.rig.vehicle.stack().trajectory();
        for crc in &accepted {
            let Some(planned) = self.by_crc.get(crc) else {
                panic!(
                    "ACCEPTED with CRC {crc:#010x}, which no upload sent with its true CRC has; after {op:?}"
                );
            };
            assert_eq!(
                now,
                Some(planned),
                "ACCEPTED {crc:#010x} but another trajectory is loaded; after {op:?}"
            );
        }
        if now != before.as_ref() {
            let Some(now) = now else { panic!("the loaded trajectory was dropped by {op:?}") };
            assert!(
                accepted.iter().any(|crc| self.by_crc.get(crc) == Some(now)),
                "the loaded trajectory changed without an ACCEPTED ack naming it: {op:?}\n{now:?}"
            );
        }
    }
}

/// Flips one byte (`byte` modulo the payload's floats) of a segment's duration or coefficients.
fn flip(m: &mut CYB_TRAJECTORY_SEGMENT_DATA, byte: u8) {
    let i = usize::from(byte) % (33 * 4);
    let (word, shift) = (i / 4, (i % 4) * 8);
    let target = match word {
        0 => &mut m.duration,
        w @ 1..=8 => &mut m.coeff_x[w - 1],
        w @ 9..=16 => &mut m.coeff_y[w - 9],
        w @ 17..=24 => &mut m.coeff_z[w - 17],
        w => &mut m.coeff_yaw[(w - 25) % 8],
    };
    *target = f32::from_bits(target.to_bits() ^ (0xff << shift));
}

/// The ops in `data`, then a second of ticks so any check in progress ends (module docs).
pub fn run(data: &[u8]) {
    run_counting(data);
}

/// [`run`], returning how many ACCEPTED acks the vehicle sent (how often the invariant's
/// interesting half was exercised).
pub fn run_counting(data: &[u8]) -> usize {
    let mut u = Unstructured::new(data);
    let mut gcs = Gcs::new();
    while !u.is_empty() {
        let Ok(op) = Op::arbitrary(&mut u) else { break };
        let before = gcs.rig.vehicle.stack().trajectory().cloned();
        gcs.apply(&op);
        gcs.check(&before, &op);
    }
    let before = gcs.rig.vehicle.stack().trajectory().cloned();
    gcs.ticks = 0;
    gcs.tick(1000);
    gcs.check(&before, &Op::Run(0));
    gcs.accepted
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A clean upload of three segments is loaded, exactly.
    #[test]
    fn a_clean_upload_loads_exactly_what_was_planned() {
        let mut gcs = Gcs::new();
        for op in [
            Op::Begin { id: 1, count: 3, shape: 2, true_crc: true, flags: 0, other: false },
            Op::Rest { id: 1, from: 0 },
            Op::Run(200),
            Op::Run(200),
        ] {
            let before = gcs.rig.vehicle.stack().trajectory().cloned();
            gcs.apply(&op);
            gcs.check(&before, &op);
        }
        let expected = gcs.by_crc.values().next().cloned();
        assert!(expected.is_some());
        assert_eq!(gcs.rig.vehicle.stack().trajectory(), expected.as_ref());
    }

    /// A wrong CRC is never loaded.
    #[test]
    fn a_wrong_crc_loads_nothing() {
        let mut gcs = Gcs::new();
        for op in [
            Op::Begin { id: 1, count: 3, shape: 2, true_crc: false, flags: 0, other: false },
            Op::Rest { id: 1, from: 0 },
            Op::Run(200),
        ] {
            let before = gcs.rig.vehicle.stack().trajectory().cloned();
            gcs.apply(&op);
            gcs.check(&before, &op);
        }
        assert_eq!(gcs.rig.vehicle.stack().trajectory(), None);
    }
}
