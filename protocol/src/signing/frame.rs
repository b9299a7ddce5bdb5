//! The signature block of one frame: writing it, reading it, and the signature it must hold.
//!
//! A MAVLink 2 frame is `STX ‖ header ‖ payload ‖ CRC`, and when signed `‖ link id ‖ t ‖ sig`. The
//! bytes the signature covers are the whole frame but its last six, so the block is found from the
//! frame's end and the layout of the header (9 bytes, 12 with 32-bit system ids) does not matter.

use super::key::SecretKey;
use mavlink_core::{MAVLinkV2MessageRaw, calculate_crc};
use sha2::{Digest, Sha256};

/// MAVLink 2's start byte.
const STX_V2: u8 = 0xFD;
/// Offset of the incompatibility flags in a MAVLink 2 frame.
const INCOMPAT_OFFSET: usize = 2;
/// The incompatibility flag of a signed frame.
pub const IFLAG_SIGNED: u8 = 0x01;
/// Bytes of the signature value.
pub const SIGNATURE_VALUE_BYTES: usize = 6;
/// Bytes of the whole block: link id, timestamp, signature.
pub const BLOCK_BYTES: usize = 1 + 6 + SIGNATURE_VALUE_BYTES;

/// What a signed frame carries after its CRC.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SignatureBlock {
    /// The sender's link id (one stream per system, component and link id).
    pub link_id: u8,
    /// Signing timestamp [10 µs since 2015-01-01], 48 bits.
    pub timestamp_10us: u64,
    /// The first six bytes of the SHA-256.
    pub value: [u8; SIGNATURE_VALUE_BYTES],
}

/// The signature block of `frame` (a whole frame as received), or `None` for a MAVLink 1 frame, an
/// unsigned MAVLink 2 frame or one too short to hold a block.
pub fn signature_block(frame: &[u8]) -> Option<SignatureBlock> {
    let signed = frame.first() == Some(&STX_V2)
        && frame.get(INCOMPAT_OFFSET).is_some_and(|f| f & IFLAG_SIGNED != 0)
        && frame.len() >= 12 + BLOCK_BYTES;
    if !signed {
        return None;
    }
    let block = &frame[frame.len() - BLOCK_BYTES..];
    let mut t = [0u8; 8];
    t[..6].copy_from_slice(&block[1..7]);
    let mut value = [0u8; SIGNATURE_VALUE_BYTES];
    value.copy_from_slice(&block[7..]);
    Some(SignatureBlock { link_id: block[0], timestamp_10us: u64::from_le_bytes(t), value })
}

/// The signature `frame` must carry under `key`: the first six bytes of
/// SHA-256(key ‖ frame without its last six bytes). `frame` is a whole signed frame.
pub fn signature_of(key: &SecretKey, frame: &[u8]) -> [u8; SIGNATURE_VALUE_BYTES] {
    let covered = &frame[..frame.len().saturating_sub(SIGNATURE_VALUE_BYTES)];
    let digest = Sha256::new().chain_update(key.bytes()).chain_update(covered).finalize();
    let mut sig = [0u8; SIGNATURE_VALUE_BYTES];
    sig.copy_from_slice(&digest[..SIGNATURE_VALUE_BYTES]);
    sig
}

/// True when `frame`'s signature is the one `key` gives, compared without an early exit.
pub fn signature_matches(key: &SecretKey, frame: &[u8], block: &SignatureBlock) -> bool {
    let want = signature_of(key, frame);
    want.iter().zip(block.value.iter()).fold(0u8, |acc, (a, b)| acc | (a ^ b)) == 0
}

/// Signs a serialised, unsigned frame in place: sets the signed flag, recomputes the CRC over the
/// new header (`extra_crc` is the message's CRC_EXTRA), and appends the block.
pub fn sign(raw: &mut MAVLinkV2MessageRaw, extra_crc: u8, key: &SecretKey, link_id: u8, timestamp_10us: u64) {
    let crc_at = 1 + raw.header().len() + usize::from(raw.payload_length());
    let bytes = raw.as_mut_slice();
    bytes[INCOMPAT_OFFSET] |= IFLAG_SIGNED;
    let crc = calculate_crc(&bytes[1..crc_at], extra_crc);
    bytes[crc_at..crc_at + 2].copy_from_slice(&crc.to_le_bytes());
    let block_at = crc_at + 2;
    bytes[block_at] = link_id;
    bytes[block_at + 1..block_at + 7].copy_from_slice(&timestamp_10us.to_le_bytes()[..6]);
    let end = block_at + BLOCK_BYTES;
    let sig = signature_of(key, &bytes[..end]);
    bytes[end - SIGNATURE_VALUE_BYTES..end].copy_from_slice(&sig);
}
