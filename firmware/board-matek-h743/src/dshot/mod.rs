//! DShot, the ESCs' digital throttle protocol, at 600 kbit/s with bidirectional eRPM telemetry.
//!
//! - [`frame`]: the 16-bit throttle frame (11-bit value, telemetry bit, 4-bit CRC), normal and
//!   inverted (bidirectional) CRC, and the timer duty cycles that put one frame on the wire.
//! - [`erpm`]: the ESC's reply on the same wire, 21 line bits → GCR → 16 bits → electrical period
//!   → mechanical rotor speed.
//! - [`capture`]: when the pads are sampled for the replies, and the sampled port words turned
//!   into one reply per motor; [`reply_counters`]: the per-motor counts of good, corrupt and
//!   missing replies.
//! - `output` (target only): the timers and DMA streams that drive the motor pads; `input`
//!   (target only): the pads as inputs after each frame, sampled by timer-paced DMA.
//!
//! The codecs are pure and compiled on every target, so the host's `cargo test` checks them.

pub mod capture;
pub mod erpm;
pub mod frame;
#[cfg(target_arch = "arm")]
pub mod input;
#[cfg(target_arch = "arm")]
pub mod output;
pub mod reply_counters;
