//! [`ParamTable::save`]: write the other slot than the newest valid one, one generation later, and
//! read it back.

use super::slot_image::{encode, verify};
use super::slot_state::{SlotState, inspect_both, newest_valid};
use super::storage::{SLOT_BYTES, Slot, Storage};
use crate::param_table::ParamTable;
use core::fmt;

/// What a save wrote.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SaveReport {
    /// The slot written.
    pub slot: Slot,
    /// The generation written: one past the newest valid one, 1 on an empty medium.
    pub generation: u32,
    /// Bytes of the image (header, record and CRC).
    pub bytes: usize,
}

/// Why a save failed. The slot that held the newest valid table is untouched in every case.
#[derive(Clone, Debug, PartialEq)]
pub enum SaveError<E> {
    /// The medium refused the write or the read-back.
    Storage(E),
    /// postcard could not encode the record (the slot is too small: a const assertion rules it out).
    Encode(postcard::Error),
    /// The slot read back is not the table just written.
    Verify(SlotState),
}

impl<E: fmt::Debug> fmt::Display for SaveError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SaveError::Storage(e) => write!(f, "parameter storage failed: {e:?}"),
            SaveError::Encode(e) => write!(f, "parameter record does not encode: {e}"),
            SaveError::Verify(state) => write!(f, "parameter slot read back as {state}"),
        }
    }
}

impl ParamTable {
    /// Writes the values to the slot that does not hold the newest valid table, with the next
    /// generation, and reads it back. A write cut at any byte leaves the previous table the newest
    /// valid one, so a later [`load`](ParamTable::load) returns either it or this one.
    pub fn save<S: Storage>(&self, storage: &mut S) -> Result<SaveReport, SaveError<S::Error>> {
        let mut buf = [0u8; SLOT_BYTES];
        let states = inspect_both(storage, &mut buf);
        let (slot, generation) = match newest_valid(&states) {
            Some((newest, g)) => (newest.other(), g.wrapping_add(1)),
            None => (Slot::A, 1),
        };
        let bytes = encode(generation, self.values(), &mut buf).map_err(SaveError::Encode)?;
        storage.write_slot(slot, &buf).map_err(SaveError::Storage)?;
        storage.read_slot(slot, &mut buf).map_err(SaveError::Storage)?;
        match verify(&buf) {
            Ok(record) if record.generation == generation => Ok(SaveReport { slot, generation, bytes }),
            Ok(record) => Err(SaveError::Verify(SlotState::Valid { generation: record.generation })),
            Err(fault) => Err(SaveError::Verify(SlotState::Corrupt(fault))),
        }
    }
}
