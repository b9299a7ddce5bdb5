//! MAVLink 2 message signing (<https://mavlink.io/en/guide/message_signing.html>), `no_std` and
//! heap-free, for the vehicle and the ground station alike.
//!
//! A signed frame carries 13 bytes after its CRC: a link id, a 48-bit timestamp `t` (10 µs units
//! since 2015-01-01 00:00 UTC) and the signature
//!
//! ```text
//! sig = SHA-256(key ‖ STX ‖ header ‖ payload ‖ CRC ‖ link id ‖ t)[0..6]
//! ```
//!
//! with the header's incompatibility flag `0x01` set (so the CRC covers it too).
//!
//! - [`key`]: the 32-byte secret key.
//! - [`frame`]: signing a frame, reading a frame's signature block, the signature itself.
//! - [`replay`]: the acceptance rules (signature, the per-stream timestamp rule, the clock window)
//!   over a fixed table of streams.
//! - [`clock`]: the sender's own timestamp, kept strictly increasing.
//! - [`signer`]: every outgoing frame signed while there is a key.

pub mod clock;
pub mod frame;
pub mod key;
pub mod replay;
pub mod signer;

pub use clock::SigningClock;
pub use frame::{SignatureBlock, sign, signature_block, signature_of};
pub use key::{KeyTextError, SecretKey};
pub use replay::{Rejected, StreamId, Verifier};
pub use signer::Signer;

/// Seconds from the Unix epoch to the signing epoch, 2015-01-01 00:00 UTC.
pub const SIGNING_EPOCH_UNIX_S: u64 = 1_420_070_400;

/// One minute in signing-timestamp units (10 µs): the spec's window for a new stream, and how far
/// ahead of our own clock a timestamp may be.
pub const ONE_MINUTE_10US: u64 = 6_000_000;

/// The largest timestamp (48 bits).
pub const TIMESTAMP_MAX: u64 = (1 << 48) - 1;

/// The signing timestamp [10 µs since 2015-01-01] of a Unix time [µs since 1970-01-01]; 0 before
/// 2015.
pub const fn timestamp_of_unix_us(unix_us: u64) -> u64 {
    let t = unix_us.saturating_sub(SIGNING_EPOCH_UNIX_S * 1_000_000) / 10;
    if t > TIMESTAMP_MAX { TIMESTAMP_MAX } else { t }
}

#[cfg(test)]
mod tests;
