//! [`Storage`]: two fixed-size slots of bytes, the only thing persistence needs from a medium (flash
//! sectors on the board, a file in the SITL, RAM in tests: [`RamStorage`]).

/// Bytes per slot. A slot image is a header, the postcard record and a CRC; the rest stays erased.
pub const SLOT_BYTES: usize = 4096;

/// One of the two slots.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slot {
    /// The first slot.
    A,
    /// The second slot.
    B,
}

impl Slot {
    /// Both slots.
    pub const BOTH: [Slot; 2] = [Slot::A, Slot::B];

    /// The other slot.
    pub const fn other(self) -> Slot {
        match self {
            Slot::A => Slot::B,
            Slot::B => Slot::A,
        }
    }

    /// 0 for A, 1 for B.
    pub const fn index(self) -> usize {
        match self {
            Slot::A => 0,
            Slot::B => 1,
        }
    }
}

/// Two slots of [`SLOT_BYTES`] bytes each.
///
/// A write may be cut at any byte (power loss): the slot then holds the first `k` bytes of the new
/// image and anything in the rest (the old bytes, or erased flash). The format survives that
/// because each save goes to the slot that does not hold the newest valid table.
pub trait Storage {
    /// Why a read or write failed.
    type Error: core::fmt::Debug;

    /// Reads all of `slot` into `buf`.
    fn read_slot(&mut self, slot: Slot, buf: &mut [u8; SLOT_BYTES]) -> Result<(), Self::Error>;

    /// Replaces the contents of `slot` with `image` (flash: erase, then program).
    fn write_slot(&mut self, slot: Slot, image: &[u8; SLOT_BYTES]) -> Result<(), Self::Error>;
}

/// Both slots in RAM, starting erased (`0xFF`), as flash does.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RamStorage {
    /// The slots' bytes, `[A, B]`.
    pub slots: [[u8; SLOT_BYTES]; 2],
}

impl RamStorage {
    /// Two erased slots.
    pub const fn new() -> Self {
        Self { slots: [[0xFF; SLOT_BYTES]; 2] }
    }
}

impl Default for RamStorage {
    fn default() -> Self {
        Self::new()
    }
}

impl Storage for RamStorage {
    type Error = core::convert::Infallible;

    fn read_slot(&mut self, slot: Slot, buf: &mut [u8; SLOT_BYTES]) -> Result<(), Self::Error> {
        buf.copy_from_slice(&self.slots[slot.index()]);
        Ok(())
    }

    fn write_slot(&mut self, slot: Slot, image: &[u8; SLOT_BYTES]) -> Result<(), Self::Error> {
        self.slots[slot.index()].copy_from_slice(image);
        Ok(())
    }
}
