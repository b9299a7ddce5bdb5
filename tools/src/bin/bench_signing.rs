//! `cyb-bench-signing`: host cost of checking one MAVLink 2 signature (the vehicle's per-frame
//! work once a key is set) and of signing one frame, as medians over batches.
//!
//! Rows: a HEARTBEAT (9-byte payload, 34 bytes signed), a COMMAND_LONG (33) and a full trajectory
//! segment (our largest message). "verify" is `Verifier::check` on a fresh, valid frame (the
//! timestamp rules, one SHA-256, the stream table); "replay" is the same frame again, refused by
//! the timestamp rule before any hash. Run it in release mode; the machine is shared, so read
//! ratios rather than absolutes.

use clap::Parser;
use cyb_protocol::MavMessage;
use cyb_protocol::dialect::*;
use cyb_protocol::framing::Encoder;
use cyb_protocol::signing::{SecretKey, Signer, SigningClock, Verifier};
use cyb_tools::median;
use std::hint::black_box;
use std::time::Instant;

#[derive(Parser)]
#[command(name = "cyb-bench-signing", about = "Host cost of MAVLink 2 signing and verification (medians)")]
struct Args {
    /// Batches per row.
    #[arg(long, default_value_t = 15)]
    batches: usize,
    /// Frames per batch.
    #[arg(long, default_value_t = 2000)]
    per_batch: usize,
}

const KEY: SecretKey = SecretKey::new([0x3c; 32]);
const T0: u64 = 30_000_000_000_000;

fn rows() -> Vec<(&'static str, MavMessage)> {
    vec![
        (
            "HEARTBEAT",
            MavMessage::HEARTBEAT(HEARTBEAT_DATA {
                custom_mode: 1,
                mavtype: MavType::MAV_TYPE_GCS,
                autopilot: MavAutopilot::MAV_AUTOPILOT_INVALID,
                base_mode: MavModeFlag::empty(),
                system_status: MavState::MAV_STATE_ACTIVE,
                mavlink_version: 3,
            }),
        ),
        (
            "COMMAND_LONG",
            MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
                command: MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
                param1: 1.0,
                param7: 1.5,
                target_system: 1,
                target_component: 1,
                confirmation: 1,
                ..Default::default()
            }),
        ),
        (
            "CYB_TRAJECTORY_SEGMENT",
            MavMessage::CYB_TRAJECTORY_SEGMENT(CYB_TRAJECTORY_SEGMENT_DATA {
                duration: 1.0,
                coeff_x: [1.5; 8],
                coeff_y: [2.5; 8],
                coeff_z: [3.5; 8],
                coeff_yaw: [0.5; 8],
                trajectory_id: 7,
                seq: 3,
                target_system: 1,
                target_component: 1,
            }),
        ),
    ]
}

fn main() {
    let args = Args::parse();
    println!(
        "| message | bytes hashed (after the 32-byte key) | sign [ns] | verify [ns] | replay refused [ns] |"
    );
    println!("|---|---:|---:|---:|---:|");
    for (name, m) in rows() {
        let mut enc = Encoder::new(255, 190);
        let mut signer = Signer::new(Some(KEY), 0);
        // Frames signed ahead, one per verification, so every verify sees a fresh timestamp.
        let frames: Vec<Vec<u8>> = (0..args.per_batch)
            .map(|i| signer.encode(&mut enc, &m, T0 + i as u64).raw_bytes().to_vec())
            .collect();
        let (mut sign, mut verify, mut replay) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..args.batches {
            let t = Instant::now();
            for i in 0..args.per_batch {
                black_box(signer.encode(&mut enc, black_box(&m), T0 + i as u64));
            }
            sign.push(t.elapsed().as_nanos() as f64 / args.per_batch as f64);
            let mut v = Verifier::<8>::default();
            let mut clock = SigningClock::starting_at(T0);
            let t = Instant::now();
            let mut accepted = 0;
            for f in &frames {
                accepted += usize::from(black_box(v.check(&KEY, black_box(f), 255, 190, &mut clock)).is_ok());
            }
            verify.push(t.elapsed().as_nanos() as f64 / args.per_batch as f64);
            assert_eq!(accepted, args.per_batch, "every fresh frame verifies");
            let t = Instant::now();
            let mut refused = 0;
            for f in &frames {
                refused += usize::from(black_box(v.check(&KEY, black_box(f), 255, 190, &mut clock)).is_err());
            }
            replay.push(t.elapsed().as_nanos() as f64 / args.per_batch as f64);
            assert_eq!(refused, args.per_batch, "every replay is refused");
        }
        println!(
            "| {name} | {} | {:.0} | {:.0} | {:.0} |",
            frames[0].len() - 6,
            median(&sign),
            median(&verify),
            median(&replay)
        );
    }
}
