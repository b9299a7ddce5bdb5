//! Allocation: body wrench → rotor commands.

mod quad_x;

pub use quad_x::{AllocationError, QuadXAllocation};
