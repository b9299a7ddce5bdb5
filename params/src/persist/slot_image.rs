//! The bytes of one slot, and how a slot is judged valid.
//!
//! ```text
//! offset      size  field
//! 0           4     magic "CYBP"
//! 4           1     format version (1)
//! 5           2     payload length L, little-endian
//! 7           L     payload, postcard: generation (u32 varint), entry count (varint), then per entry
//!                   name (varint length + UTF-8) and value (f32, 4 bytes little-endian)
//! 7 + L       4     CRC-32/ISO-HDLC of bytes 0 .. 7 + L, little-endian
//! 11 + L      …     erased (0xFF)
//! ```
//!
//! The payload is byte for byte postcard's encoding of `(u32, [(&str, f32)])`, written and read
//! one entry at a time so neither side needs a buffer of entries. A slot is valid only if the magic,
//! the version, the length and the CRC all check and the payload decodes to its last byte, so a
//! write cut anywhere leaves it invalid (up to a 2⁻³² CRC collision), never half new.

use super::storage::SLOT_BYTES;
use crate::table::{COUNT, ParamId};
use serde::{Deserialize, Serialize};

/// The first four bytes of a written slot.
pub const MAGIC: [u8; 4] = *b"CYBP";
/// The version of this layout.
pub const FORMAT_VERSION: u8 = 1;

const HEADER_BYTES: usize = 7;
const CRC_BYTES: usize = 4;
const CRC32: crc::Crc<u32> = crc::Crc::<u32>::new(&crc::CRC_32_ISO_HDLC);

/// The largest image this table can produce: every name at 16 bytes, varints at their longest.
const MAX_IMAGE_BYTES: usize = HEADER_BYTES + 5 + 5 + COUNT * (1 + 16 + 4) + CRC_BYTES;
const _: () = assert!(MAX_IMAGE_BYTES <= SLOT_BYTES, "the table no longer fits a slot");

/// One stored value, keyed by name so a firmware whose table changed still finds the ones it knows.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct StoredEntry<'a> {
    /// The parameter name as written (any length: a later firmware may differ).
    pub name: &'a str,
    /// The value as written.
    pub value: f32,
}

/// Why a slot is not valid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SlotFault {
    /// The magic is neither `CYBP` nor erased: never written completely, or overwritten.
    Header,
    /// Written by an unknown layout version.
    Format(u8),
    /// The payload length runs past the slot.
    Length,
    /// The CRC does not match: a write was cut, or the medium changed a bit.
    Crc,
    /// The CRC matches but the payload does not decode (a writer bug).
    Record,
}

/// A slot's contents, once checked.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Record<'a> {
    /// The save counter: the valid slot with the newer generation wins.
    pub generation: u32,
    count: u32,
    entries: &'a [u8],
}

impl<'a> Record<'a> {
    /// The stored entries, in stored order.
    pub fn entries(&self) -> impl Iterator<Item = StoredEntry<'a>> + 'a {
        let mut rest = self.entries;
        (0..self.count).map_while(move |_| {
            let (entry, tail) = postcard::take_from_bytes::<StoredEntry<'a>>(rest).ok()?;
            rest = tail;
            Some(entry)
        })
    }
}

/// True when `a` is a later generation than `b` (serial-number order, so the counter may wrap).
pub(crate) fn is_newer(a: u32, b: u32) -> bool {
    (a.wrapping_sub(b) as i32) > 0
}

/// True when the slot's header bytes are all erased: nothing was ever written there.
pub(crate) fn is_erased(image: &[u8; SLOT_BYTES]) -> bool {
    image[..MAGIC.len()].iter().all(|&b| b == 0xFF)
}

/// Writes `values` as generation `generation` into `image`; returns the bytes used.
pub(crate) fn encode(
    generation: u32,
    values: &[f32; COUNT],
    image: &mut [u8; SLOT_BYTES],
) -> Result<usize, postcard::Error> {
    let entries = ParamId::ALL.iter().map(|id| StoredEntry { name: id.name(), value: values[id.index()] });
    encode_entries(generation, entries, image)
}

/// Writes `entries` as generation `generation` into `image`; returns the bytes used.
pub(crate) fn encode_entries<'a>(
    generation: u32,
    entries: impl ExactSizeIterator<Item = StoredEntry<'a>>,
    image: &mut [u8; SLOT_BYTES],
) -> Result<usize, postcard::Error> {
    image.fill(0xFF);
    let end = SLOT_BYTES - CRC_BYTES;
    let mut pos = HEADER_BYTES;
    pos += postcard::to_slice(&generation, &mut image[pos..end])?.len();
    pos += postcard::to_slice(&(entries.len() as u32), &mut image[pos..end])?.len();
    for entry in entries {
        pos += postcard::to_slice(&entry, &mut image[pos..end])?.len();
    }
    // Fits in u16: `pos < SLOT_BYTES` < 2¹⁶.
    let payload_len = (pos - HEADER_BYTES) as u16;
    image[..4].copy_from_slice(&MAGIC);
    image[4] = FORMAT_VERSION;
    image[5..7].copy_from_slice(&payload_len.to_le_bytes());
    let crc = CRC32.checksum(&image[..pos]);
    image[pos..pos + CRC_BYTES].copy_from_slice(&crc.to_le_bytes());
    Ok(pos + CRC_BYTES)
}

/// Checks header, CRC and payload of `image`.
pub(crate) fn verify(image: &[u8; SLOT_BYTES]) -> Result<Record<'_>, SlotFault> {
    if image[..4] != MAGIC {
        return Err(SlotFault::Header);
    }
    if image[4] != FORMAT_VERSION {
        return Err(SlotFault::Format(image[4]));
    }
    let payload_len = usize::from(u16::from_le_bytes([image[5], image[6]]));
    let body_end = HEADER_BYTES + payload_len;
    if body_end + CRC_BYTES > SLOT_BYTES {
        return Err(SlotFault::Length);
    }
    let stored_crc =
        u32::from_le_bytes([image[body_end], image[body_end + 1], image[body_end + 2], image[body_end + 3]]);
    if CRC32.checksum(&image[..body_end]) != stored_crc {
        return Err(SlotFault::Crc);
    }
    let payload = &image[HEADER_BYTES..body_end];
    let (generation, rest) = postcard::take_from_bytes::<u32>(payload).map_err(|_| SlotFault::Record)?;
    let (count, entries) = postcard::take_from_bytes::<u32>(rest).map_err(|_| SlotFault::Record)?;
    // Walk every entry once, so that applying them later cannot stop half-way.
    let mut tail = entries;
    for _ in 0..count {
        let (_, t) = postcard::take_from_bytes::<StoredEntry<'_>>(tail).map_err(|_| SlotFault::Record)?;
        tail = t;
    }
    if !tail.is_empty() {
        return Err(SlotFault::Record);
    }
    Ok(Record { generation, count, entries })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generations_compare_across_the_wrap() {
        assert!(is_newer(2, 1));
        assert!(!is_newer(1, 2));
        assert!(!is_newer(5, 5));
        assert!(is_newer(0, u32::MAX));
    }

    #[test]
    fn an_image_decodes_to_what_was_encoded() {
        let mut values = [0.0; COUNT];
        for (i, v) in values.iter_mut().enumerate() {
            *v = i as f32 * 0.5;
        }
        let mut image = [0; SLOT_BYTES];
        let used = encode(7, &values, &mut image).unwrap();
        assert!(used <= MAX_IMAGE_BYTES);
        assert!(image[used..].iter().all(|&b| b == 0xFF));
        let record = verify(&image).unwrap();
        assert_eq!(record.generation, 7);
        let mut n = 0;
        for (entry, id) in record.entries().zip(ParamId::ALL) {
            assert_eq!((entry.name, entry.value), (id.name(), values[id.index()]));
            n += 1;
        }
        assert_eq!(n, COUNT);
    }

    #[test]
    fn a_flipped_bit_or_an_unknown_version_is_refused() {
        let mut image = [0; SLOT_BYTES];
        encode(1, &[1.0; COUNT], &mut image).unwrap();
        let mut flipped = image;
        flipped[40] ^= 0x04;
        assert_eq!(verify(&flipped).unwrap_err(), SlotFault::Crc);
        let mut later = image;
        later[4] = 2;
        assert_eq!(verify(&later).unwrap_err(), SlotFault::Format(2));
        let mut long = image;
        long[5..7].copy_from_slice(&u16::MAX.to_le_bytes());
        assert_eq!(verify(&long).unwrap_err(), SlotFault::Length);
        assert!(is_erased(&[0xFF; SLOT_BYTES]));
        assert_eq!(verify(&[0xFF; SLOT_BYTES]).unwrap_err(), SlotFault::Header);
    }
}
