//! Golden frames: every custom message, encoded by pymavlink (`tests/golden/make_golden.py`), must
//! decode to the expected values and re-encode to the same bytes with our generated bindings.

use cyb_protocol::MavMessage;
use cyb_protocol::dialect::*;
use cyb_protocol::framing::Receiver;
use mavlink_core::{MAVLinkV2MessageRaw, MavHeader};

fn coeff(base: f32) -> [f32; 8] {
    core::array::from_fn(|k| base + 0.125 * k as f32)
}

fn expected() -> Vec<MavMessage> {
    vec![
        MavMessage::CYB_TRAJECTORY_BEGIN(CYB_TRAJECTORY_BEGIN_DATA {
            target_system: 1,
            target_component: 1,
            trajectory_id: 0xA1B2_C3D4,
            segment_count: 17,
            crc32: 0xDEAD_BEEF,
            flags: CybTrajectoryFlags::CYB_TRAJECTORY_FLAGS_START_ON_ACCEPT,
        }),
        MavMessage::CYB_TRAJECTORY_REQUEST_SEGMENT(CYB_TRAJECTORY_REQUEST_SEGMENT_DATA {
            target_system: 255,
            target_component: 190,
            trajectory_id: 0xA1B2_C3D4,
            seq: 16,
        }),
        MavMessage::CYB_TRAJECTORY_SEGMENT(CYB_TRAJECTORY_SEGMENT_DATA {
            target_system: 1,
            target_component: 1,
            trajectory_id: 0xA1B2_C3D4,
            seq: 16,
            duration: 1.5,
            coeff_x: coeff(1.0),
            coeff_y: coeff(-2.0),
            coeff_z: coeff(0.5),
            coeff_yaw: coeff(1.5),
        }),
        MavMessage::CYB_TRAJECTORY_ACK(CYB_TRAJECTORY_ACK_DATA {
            target_system: 255,
            target_component: 190,
            trajectory_id: 0xA1B2_C3D4,
            result: CybTrajectoryResult::CYB_TRAJECTORY_RESULT_INFEASIBLE,
            failed_segment: 12,
            crc32: 0x0102_0304,
        }),
        MavMessage::CYB_CONTROLLER_STATUS(CYB_CONTROLLER_STATUS_DATA {
            time_boot_ms: 123_456,
            outer: CybOuterController::CYB_OUTER_CONTROLLER_GEOMETRIC,
            inner: CybInnerController::CYB_INNER_CONTROLLER_INDI,
            fallback: CybFallbackReason::CYB_FALLBACK_REASON_DIVERGED,
            fallback_count: 42,
            solve_time_us: 850,
            iterations: 1,
            kkt: 0.000_976_562_5,
            cost: 12.5,
            trajectory_time: 3.25,
            progress: 0.5,
            tracking_error: 0.0625,
            thrust: 5.875,
            rates: [0.125, -0.25, 0.375],
            saturated_allocations: 9,
        }),
        MavMessage::CYB_ESTIMATOR_STATUS(CYB_ESTIMATOR_STATUS_DATA {
            time_boot_ms: 654_321,
            estimator: CybEstimator::CYB_ESTIMATOR_ESKF,
            healthy: 1,
            source_health: CybSourceHealth::from_bits_truncate(0b10111),
            gyro_bias: [0.000_976_562_5, -0.001_953_125, 0.003_906_25],
            accel_bias: [0.007_812_5, -0.015_625, 0.031_25],
            std_dev: core::array::from_fn(|i| (i + 1) as f32 / 64.0),
            test_ratio: [0.5, 0.25, 1.5, 0.125],
            position_applied: 1000,
            position_rejected: 3,
            baro_rejected: 2,
            mag_rejected: 1,
        }),
        MavMessage::CYB_TRAJECTORY_PROGRESS(CYB_TRAJECTORY_PROGRESS_DATA {
            time_boot_ms: 777,
            trajectory_id: 0xA1B2_C3D4,
            state: CybTrajectoryState::CYB_TRAJECTORY_STATE_ACTIVE,
            segment_count: 17,
            segment: 5,
            time: 3.5,
            duration: 12.25,
            crc32: 0xDEAD_BEEF,
        }),
        MavMessage::CYB_CONTROLLER_VARIANTS(CYB_CONTROLLER_VARIANTS_DATA {
            outer_compiled: 0b0001,
            inner_compiled: 0b0011,
            estimator_compiled: 0b0011,
            outer: CybOuterController::CYB_OUTER_CONTROLLER_GEOMETRIC,
            inner: CybInnerController::CYB_INNER_CONTROLLER_INDI,
            estimator: CybEstimator::CYB_ESTIMATOR_ESKF,
        }),
    ]
}

fn golden() -> Vec<(String, Vec<u8>)> {
    include_str!("golden/golden_frames.txt")
        .lines()
        .map(|l| {
            let (name, hex) = l.split_once(' ').expect("NAME HEX");
            let bytes =
                (0..hex.len()).step_by(2).map(|i| u8::from_str_radix(&hex[i..i + 2], 16).unwrap()).collect();
            (name.to_string(), bytes)
        })
        .collect()
}

#[test]
fn pymavlink_frames_decode_to_the_expected_values() {
    let golden = golden();
    let expected = expected();
    assert_eq!(golden.len(), expected.len());
    for ((name, bytes), want) in golden.iter().zip(&expected) {
        let mut rx = Receiver::new();
        rx.push(bytes);
        let (header, got) = rx.next().unwrap_or_else(|| panic!("{name} did not decode"));
        assert_eq!(cyb_protocol::Message::message_name(&got), name);
        assert_eq!(&got, want, "{name}");
        assert_eq!((header.system_id, header.component_id), (1, 1));
    }
}

#[test]
fn our_encoder_reproduces_the_pymavlink_bytes() {
    for (seq, ((name, bytes), msg)) in golden().iter().zip(expected()).enumerate() {
        let mut raw = MAVLinkV2MessageRaw::new();
        raw.serialize_message(MavHeader { system_id: 1, component_id: 1, sequence: seq as u8 }, &msg);
        assert_eq!(raw.raw_bytes(), &bytes[..], "{name}");
    }
}

#[test]
fn custom_ids_stay_outside_common_and_the_v1_range() {
    for msg in expected() {
        let id = cyb_protocol::Message::message_id(&msg);
        assert!((51_000..51_100).contains(&id), "{id}");
    }
}
