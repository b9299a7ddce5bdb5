//! The policy compiled into the firmware: `firmware/core/policies/nn_outer.cybnn`, written by
//! `cyb-nn train` (docs/nn.md).
//!
//! The build checks the file's CRC, magic, format version, feature set and layer sizes at compile
//! time, so a firmware whose baked policy would be refused does not build; the tensors are checked
//! again (finite values, positive scales) when the controller is made.

use super::features::FEATURE_SET;
use super::policy_file::{FORMAT_VERSION, LAYER_SIZES, MAGIC, NnPolicy, PolicyError, crc32};

/// The baked policy file's bytes.
pub const BAKED_POLICY: &[u8] = include_bytes!("../../../../policies/nn_outer.cybnn");

const _: () = assert!(
    header_is_sound(BAKED_POLICY),
    "firmware/core/policies/nn_outer.cybnn is not a policy file for this build (CRC, magic, format \
     version, feature set or layer sizes): retrain it with cyb-nn train (docs/nn.md)"
);

/// The baked policy, parsed.
pub fn baked_policy() -> Result<NnPolicy, PolicyError> {
    NnPolicy::parse(BAKED_POLICY)
}

/// The compile-time check: the CRC trailer, then the header's leading fields as postcard writes
/// them (four magic bytes, then varints: format version, feature set, four layer sizes).
const fn header_is_sound(bytes: &[u8]) -> bool {
    let n = bytes.len();
    if n < 8 {
        return false;
    }
    let (content, trailer) = bytes.split_at(n - 4);
    let stored = u32::from_le_bytes([trailer[0], trailer[1], trailer[2], trailer[3]]);
    if stored != crc32(content) {
        return false;
    }
    let mut i = 0;
    while i < 4 {
        if content[i] != MAGIC[i] {
            return false;
        }
        i += 1;
    }
    let mut at = 4;
    let expected =
        [FORMAT_VERSION, FEATURE_SET, LAYER_SIZES[0], LAYER_SIZES[1], LAYER_SIZES[2], LAYER_SIZES[3]];
    let mut k = 0;
    while k < expected.len() {
        match varint_u16(content, at) {
            Some((v, next)) if v == expected[k] => at = next,
            _ => return false,
        }
        k += 1;
    }
    true
}

/// A postcard varint `u16` at `at`: the value and the index after it.
const fn varint_u16(bytes: &[u8], at: usize) -> Option<(u16, usize)> {
    let mut value: u32 = 0;
    let mut shift = 0;
    let mut i = at;
    while i < bytes.len() && shift <= 14 {
        let b = bytes[i];
        value |= ((b & 0x7f) as u32) << shift;
        i += 1;
        if b & 0x80 == 0 {
            return if value <= u16::MAX as u32 { Some((value as u16, i)) } else { None };
        }
        shift += 7;
    }
    None
}
