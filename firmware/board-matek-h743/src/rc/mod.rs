//! The pilot's radio: CRSF frames from the receiver, and the arm and kill switches read from its
//! channels.

pub mod crsf;
pub mod switches;
