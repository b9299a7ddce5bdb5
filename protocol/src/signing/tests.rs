//! Signing against the rules of the spec: a signed frame is accepted once, a changed bit or key is
//! not, and the stream table stays bounded.

use super::*;
use crate::MavMessage;
use crate::dialect::{COMMAND_LONG_DATA, MavCmd};
use crate::framing::{Encoder, Receiver};
use std::vec::Vec;

const KEY: SecretKey = SecretKey::new([7; 32]);
const T0: u64 = 500_000_000_000;

fn arm() -> MavMessage {
    MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
        command: MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
        param1: 1.0,
        target_system: 1,
        target_component: 1,
        ..Default::default()
    })
}

fn signed(enc: &mut Encoder, key: &SecretKey, link: u8, t: u64) -> Vec<u8> {
    enc.encode_signed(&arm(), key, link, t).raw_bytes().to_vec()
}

#[test]
fn a_signed_frame_decodes_with_its_block_and_verifies_once() {
    let mut enc = Encoder::new(255, 190);
    let bytes = signed(&mut enc, &KEY, 3, T0);
    assert_eq!(bytes.len(), 10 + usize::from(bytes[1]) + 2 + 13, "13 bytes after the CRC");
    assert_eq!(bytes[2] & 0x01, 0x01, "the signed flag");
    let mut rx = Receiver::new();
    let mut frames = Vec::new();
    rx.feed_frames(&bytes, |f| frames.push(f.raw_bytes().to_vec()));
    assert_eq!(frames.len(), 1, "the CRC covers the signed flag");
    assert_eq!(frames[0], bytes);
    let block = signature_block(&bytes).unwrap();
    assert_eq!((block.link_id, block.timestamp_10us), (3, T0));
    let mut v = Verifier::<4>::default();
    let mut clock = SigningClock::starting_at(T0);
    assert_eq!(v.check(&KEY, &bytes, 255, 190, &mut clock), Ok(block));
    assert_eq!(v.check(&KEY, &bytes, 255, 190, &mut clock), Err(Rejected::Replayed));
}

#[test]
fn every_flipped_bit_is_rejected() {
    let mut enc = Encoder::new(255, 190);
    let bytes = signed(&mut enc, &KEY, 0, T0);
    // Bits of the header after the flags, the payload, the CRC, the link id, timestamp and value.
    for i in 3..bytes.len() {
        for bit in 0..8 {
            let mut b = bytes.clone();
            b[i] ^= 1 << bit;
            let mut v = Verifier::<4>::default();
            let mut clock = SigningClock::starting_at(T0);
            let got = v.check(&KEY, &b, 255, 190, &mut clock);
            assert!(got.is_err(), "byte {i} bit {bit} flipped was accepted");
        }
    }
}

#[test]
fn another_key_and_an_unsigned_frame_are_rejected() {
    let mut enc = Encoder::new(255, 190);
    let wrong = signed(&mut enc, &SecretKey::new([8; 32]), 0, T0);
    let plain = enc.encode(&arm()).raw_bytes().to_vec();
    let mut v = Verifier::<4>::default();
    let mut clock = SigningClock::starting_at(T0);
    assert_eq!(v.check(&KEY, &wrong, 255, 190, &mut clock), Err(Rejected::BadSignature));
    assert_eq!(v.check(&KEY, &plain, 255, 190, &mut clock), Err(Rejected::Unsigned));
    assert_eq!(v.streams(), 0, "nothing rejected enters the table");
}

#[test]
fn timestamps_must_rise_per_stream_and_stay_within_a_minute_of_the_clock() {
    let mut enc = Encoder::new(255, 190);
    let mut v = Verifier::<4>::default();
    let mut clock = SigningClock::starting_at(T0);
    let first = signed(&mut enc, &KEY, 0, T0 + 10);
    let older = signed(&mut enc, &KEY, 0, T0 + 5);
    assert!(v.check(&KEY, &first, 255, 190, &mut clock).is_ok());
    assert_eq!(v.check(&KEY, &older, 255, 190, &mut clock), Err(Rejected::Replayed));
    // The same timestamp on another link is another stream.
    let other_link = signed(&mut enc, &KEY, 1, T0 + 5);
    assert!(v.check(&KEY, &other_link, 255, 190, &mut clock).is_ok());
    let ahead = signed(&mut enc, &KEY, 0, clock.now() + ONE_MINUTE_10US + 1);
    assert_eq!(v.check(&KEY, &ahead, 255, 190, &mut clock), Err(Rejected::TooFarAhead));
    let stale_new = signed(&mut enc, &KEY, 2, T0 - ONE_MINUTE_10US - 1);
    assert_eq!(v.check(&KEY, &stale_new, 255, 190, &mut clock), Err(Rejected::TooOld));
    assert_eq!(clock.now(), T0 + 10, "the clock moved to the latest accepted timestamp");
}

#[test]
fn a_full_table_refuses_new_live_streams_and_reuses_silent_ones() {
    let mut enc = Encoder::new(255, 190);
    let mut v = Verifier::<2>::default();
    let mut clock = SigningClock::starting_at(T0);
    assert!(v.check(&KEY, &signed(&mut enc, &KEY, 0, T0), 255, 190, &mut clock).is_ok());
    assert!(v.check(&KEY, &signed(&mut enc, &KEY, 1, T0 + 1), 255, 190, &mut clock).is_ok());
    let third = signed(&mut enc, &KEY, 2, T0 + 2);
    assert_eq!(v.check(&KEY, &third, 255, 190, &mut clock), Err(Rejected::StreamsFull));
    // The known streams go on.
    assert!(v.check(&KEY, &signed(&mut enc, &KEY, 0, T0 + 3), 255, 190, &mut clock).is_ok());
    // Two minutes later link 1 has been silent for more than a minute; link 0 speaks again.
    clock.observe(T0 + 2 * ONE_MINUTE_10US);
    let later = T0 + 2 * ONE_MINUTE_10US;
    assert!(v.check(&KEY, &signed(&mut enc, &KEY, 0, later), 255, 190, &mut clock).is_ok());
    assert!(v.check(&KEY, &signed(&mut enc, &KEY, 2, later + 1), 255, 190, &mut clock).is_ok());
    assert_eq!(v.streams(), 2);
    // Link 1 forgotten: its old frames are now older than a minute, still refused.
    let replay = signed(&mut enc, &KEY, 1, T0 + 1);
    assert_eq!(v.check(&KEY, &replay, 255, 190, &mut clock), Err(Rejected::TooOld));
}

#[test]
fn timestamps_count_from_2015() {
    assert_eq!(timestamp_of_unix_us(SIGNING_EPOCH_UNIX_S * 1_000_000), 0);
    assert_eq!(timestamp_of_unix_us(SIGNING_EPOCH_UNIX_S * 1_000_000 + 1_000_000), 100_000);
    assert_eq!(timestamp_of_unix_us(0), 0);
}

#[test]
fn keys_read_and_write_as_64_hex_digits() {
    let k = SecretKey::new(core::array::from_fn(|i| (i * 9) as u8));
    let hex = k.to_hex();
    let text = core::str::from_utf8(&hex).unwrap();
    assert_eq!(&text[..6], "000912");
    assert_eq!(SecretKey::from_hex(&std::format!("  {}\n", text.to_uppercase())), Ok(k));
    assert_eq!(SecretKey::from_hex("abc"), Err(KeyTextError::Length(3)));
    let mut bad = std::string::String::from(text);
    bad.replace_range(10..11, "g");
    assert_eq!(SecretKey::from_hex(&bad), Err(KeyTextError::NotHex(10)));
}
