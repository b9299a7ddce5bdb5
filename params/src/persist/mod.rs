//! Persistence: the table in two slots with a generation counter and a CRC-32, so that a save cut
//! at any byte still leaves a valid table.
//!
//! [`ParamTable::save`](crate::ParamTable::save) writes the slot that does *not* hold the newest
//! valid table, one generation later; [`ParamTable::load`](crate::ParamTable::load) takes the newest
//! slot whose CRC verifies, or the defaults when neither does. Values are stored by name (postcard,
//! see `slot_image.rs` for the layout), so a firmware whose table changed loads the values it knows
//! and reports the ones it skipped or rejected ([`LoadReport`]). No heap: both sides stream the
//! entries through one slot-sized buffer on the stack.

mod load;
mod save;
mod slot_image;
mod slot_state;
mod storage;
#[cfg(test)]
mod tests;

pub use load::{LoadReport, LoadSource, MAX_REPORTED};
pub use save::{SaveError, SaveReport};
pub use slot_image::{FORMAT_VERSION, MAGIC, SlotFault};
pub use slot_state::SlotState;
pub use storage::{RamStorage, SLOT_BYTES, Slot, Storage};
