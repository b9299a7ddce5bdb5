//! Corrupted bytes never become a wrong value: real MAVLink 2 frames of our dialect, cut into a
//! stream, bit-flipped by the proxy's [`BitFlips`] and partly dropped in chunks as the stream
//! proxy does, then parsed by the [`Receiver`] the ground station and the vehicle use. Every frame
//! the receiver hands out must be byte for byte one that was sent.
//!
//! How much the CRC leaves: MAVLink 2's CRC-16/MCRF4XX (polynomial `x¹⁶ + x¹² + x⁵ + 1`, which has
//! `x + 1` as a factor) over the header, the payload and the message's CRC_EXTRA detects every
//! error of 1 or 2 bits and every odd number of bits in a frame, and every burst of up to 16 bits.
//! What passes with probability about 2⁻¹⁶ is the rest: 4 or more flips in one frame (at
//! `p = 10⁻³` per byte and 40 bytes, `C(40, 4) p⁴ ≈ 10⁻⁷` of frames), and misframing — a flipped
//! length byte, or a resync on a `0xFD` inside a payload or a cut stream — where the CRC is
//! checked over the wrong bytes (about `p` per frame for the length byte). So per frame about
//! `10⁻³ × 1.5·10⁻⁵ ≈ 2·10⁻⁸` at 10⁻³ per byte, one wrong frame in some 10 h of a 1 kHz stream of
//! frames; the protocols then check names, ids and CRC-32s on top (a trajectory's CRC-32 covers
//! every segment). The measurement below (printed with `--nocapture`) counts frames corrupted and
//! frames rejected.

use cyb_protocol::MavMessage;
use cyb_protocol::dialect::{
    COMMAND_ACK_DATA, COMMAND_LONG_DATA, HEARTBEAT_DATA, MavAutopilot, MavCmd, MavModeFlag, MavParamType,
    MavResult, MavState, MavType, PARAM_VALUE_DATA,
};
use cyb_protocol::framing::{Encoder, Receiver};
use cyb_tools::lossy::bit_flip::BitFlips;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::collections::HashSet;

/// A varied, realistic mix of what the link carries.
fn message(k: usize, rng: &mut Pcg64) -> MavMessage {
    match k % 4 {
        0 => MavMessage::HEARTBEAT(HEARTBEAT_DATA {
            custom_mode: rng.random(),
            mavtype: MavType::MAV_TYPE_QUADROTOR,
            autopilot: MavAutopilot::MAV_AUTOPILOT_GENERIC,
            base_mode: MavModeFlag::empty(),
            system_status: MavState::MAV_STATE_STANDBY,
            mavlink_version: 3,
        }),
        1 => MavMessage::COMMAND_ACK(COMMAND_ACK_DATA {
            command: MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
            result: MavResult::MAV_RESULT_ACCEPTED,
            ..Default::default()
        }),
        2 => MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
            param1: rng.random(),
            param7: rng.random(),
            command: MavCmd::MAV_CMD_NAV_TAKEOFF,
            target_system: 1,
            target_component: 1,
            ..Default::default()
        }),
        _ => {
            let mut name = [0_u8; 16];
            for c in name.iter_mut().take(12) {
                *c = rng.random_range(b'A'..=b'Z');
            }
            MavMessage::PARAM_VALUE(PARAM_VALUE_DATA {
                param_value: rng.random::<f32>() * 100.0,
                param_count: 113,
                param_index: rng.random_range(0..113),
                param_id: name.into(),
                param_type: MavParamType::MAV_PARAM_TYPE_REAL32,
            })
        }
    }
}

struct Tally {
    frames: usize,
    corrupted: usize,
    decoded: usize,
    wrong: usize,
}

/// Sends `frames` frames through flips at `p` per byte and drops of `drop_p` of 64-byte chunks.
fn run(frames: usize, p: f64, drop_p: f64, seed: u64) -> Tally {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut encoder = Encoder::new(1, 1);
    let mut flips = BitFlips::seeded(p, seed ^ 0x5eed);
    let mut sent = HashSet::new();
    let mut stream = Vec::new();
    let mut corrupted = 0;
    for k in 0..frames {
        let raw = encoder.encode(&message(k, &mut rng));
        let mut bytes = raw.raw_bytes().to_vec();
        sent.insert(bytes.clone());
        if flips.corrupt(&mut bytes).any() {
            corrupted += 1;
        }
        stream.extend_from_slice(&bytes);
    }
    let mut receiver = Receiver::new();
    let (mut decoded, mut wrong) = (0, 0);
    for chunk in stream.chunks(64) {
        if rng.random::<f64>() < drop_p {
            continue;
        }
        receiver.feed_frames(chunk, |frame| {
            decoded += 1;
            if !sent.contains(frame.raw_bytes()) {
                wrong += 1;
            }
        });
    }
    Tally { frames, corrupted, decoded, wrong }
}

fn report(name: &str, t: &Tally) {
    println!(
        "{name}: {} frames sent, {} corrupted, {} decoded, {} decoded but not sent",
        t.frames, t.corrupted, t.decoded, t.wrong
    );
}

#[test]
fn flipped_bits_at_one_in_a_thousand_bytes_never_pass_as_a_frame() {
    let t = run(100_000, 1e-3, 0.0, 1);
    report("1e-3 per byte", &t);
    // About 3 % of the frames carry a flip.
    assert!(t.corrupted > 2_000, "{}", t.corrupted);
    assert_eq!(t.wrong, 0);
    // No corrupted frame is decoded, and nearly every intact one is (a flipped length or start
    // byte can make the receiver skip a few intact frames while it resynchronises).
    let intact = t.frames - t.corrupted;
    assert!(t.decoded <= intact, "{} > {intact}", t.decoded);
    assert!(t.decoded as f64 > 0.99 * intact as f64, "{} of {intact}", t.decoded);
}

#[test]
fn heavy_flips_and_a_cut_stream_never_pass_as_a_frame() {
    // 1 % per byte (a quarter of the frames corrupted) and 30 % of 64-byte chunks lost: far worse
    // than the links we test, to give the CRC many chances to be fooled.
    let t = run(100_000, 1e-2, 0.3, 2);
    report("1e-2 per byte, 30 % of chunks dropped", &t);
    assert!(t.corrupted > 20_000, "{}", t.corrupted);
    assert!(t.decoded > 20_000, "the receiver resynchronises: {}", t.decoded);
    assert_eq!(t.wrong, 0);
}
