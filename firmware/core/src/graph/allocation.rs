//! The allocation contract.

use crate::types::{RotorCommands, Wrench};

/// The result of one allocation.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Allocated {
    /// The commands to send.
    pub commands: RotorCommands,
    /// The wrench those commands produce in steady state (differs from the request when saturated).
    pub achieved: Wrench,
    /// True when a rotor limit cut the request.
    pub saturated: bool,
}

/// Maps a body wrench to rotor commands within the rotor limits.
pub trait Allocation {
    /// Allocates `wrench` to the rotors.
    fn allocate(&mut self, wrench: &Wrench) -> Allocated;
}
