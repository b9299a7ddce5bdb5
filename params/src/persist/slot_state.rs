//! What each slot holds ([`SlotState`]) and which one is the newest valid table.

use super::slot_image::{SlotFault, is_erased, is_newer, verify};
use super::storage::{SLOT_BYTES, Slot, Storage};
use core::fmt;

/// What a slot held when it was read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SlotState {
    /// A complete table of this generation.
    Valid {
        /// Its save counter.
        generation: u32,
    },
    /// Erased: never written.
    Empty,
    /// Written, but not a complete table.
    Corrupt(SlotFault),
    /// The medium refused the read.
    ReadFailed,
}

impl fmt::Display for SlotState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SlotState::Valid { generation } => write!(f, "generation {generation}"),
            SlotState::Empty => f.write_str("empty"),
            SlotState::Corrupt(SlotFault::Header) => f.write_str("corrupt header"),
            SlotState::Corrupt(SlotFault::Format(v)) => write!(f, "unknown format {v}"),
            SlotState::Corrupt(SlotFault::Length) => f.write_str("corrupt length"),
            SlotState::Corrupt(SlotFault::Crc) => f.write_str("CRC mismatch"),
            SlotState::Corrupt(SlotFault::Record) => f.write_str("undecodable record"),
            SlotState::ReadFailed => f.write_str("read failed"),
        }
    }
}

/// Reads `slot` into `buf` and judges it.
pub(crate) fn inspect<S: Storage>(storage: &mut S, slot: Slot, buf: &mut [u8; SLOT_BYTES]) -> SlotState {
    if storage.read_slot(slot, buf).is_err() {
        return SlotState::ReadFailed;
    }
    match verify(buf) {
        Ok(record) => SlotState::Valid { generation: record.generation },
        Err(_) if is_erased(buf) => SlotState::Empty,
        Err(fault) => SlotState::Corrupt(fault),
    }
}

/// Reads both slots (through `buf`) and judges them, `[A, B]`.
pub(crate) fn inspect_both<S: Storage>(storage: &mut S, buf: &mut [u8; SLOT_BYTES]) -> [SlotState; 2] {
    Slot::BOTH.map(|slot| inspect(storage, slot, buf))
}

/// The valid slot with the newer generation and that generation (A when both are equal).
pub(crate) fn newest_valid(states: &[SlotState; 2]) -> Option<(Slot, u32)> {
    let generation = |s: &SlotState| match *s {
        SlotState::Valid { generation } => Some(generation),
        _ => None,
    };
    match (generation(&states[0]), generation(&states[1])) {
        (Some(a), Some(b)) if is_newer(b, a) => Some((Slot::B, b)),
        (Some(a), _) => Some((Slot::A, a)),
        (None, Some(b)) => Some((Slot::B, b)),
        (None, None) => None,
    }
}
