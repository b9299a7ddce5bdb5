//! # cyb-protocol: Cybflight's MAVLink 2 dialect
//!
//! - [`dialect`]: the bindings of `mavlink/cybflight.xml` (the `common` set plus our messages, ids
//!   51000–51099), generated at build time by rust-mavlink's `mavlink-bindgen`. No codec is written
//!   by hand: framing, CRCs and payload layouts are the library's.
//! - [`conventions`]: encodings both sides must read alike (parameter names, the force-disarm
//!   number).
//! - [`framing`]: a sans-IO receive buffer (bytes in, messages out) and the encoder, for the firmware
//!   and the ground station alike.
//! - [`ned`]: the one place where the core's ENU/FLU meets MAVLink's NED/FRD.
//! - [`signing`]: MAVLink 2 message signing: signing frames, checking them, the replay rules.
//! - [`trajectory_wire`]: polynomial segments on the wire and the upload's CRC-32.
//!
//! `no_std` and heap-free unless the `std` feature is on.
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]

mod generated {
    include!(concat!(env!("OUT_DIR"), "/dialects.rs"));
}

/// The generated dialect: every message and enum of `common.xml` and of `cybflight.xml`.
pub use generated::cybflight as dialect;
/// One message of the dialect.
pub use generated::cybflight::MavMessage;
pub use mavlink_core::{MAVLinkV2MessageRaw, MavHeader, MavlinkVersion, Message, MessageData};

/// The path the generated serde attributes name for field defaults (`crate::utils::RustDefault`).
#[cfg(feature = "serde")]
#[doc(hidden)]
pub mod utils {
    pub use mavlink_core::utils::RustDefault;
}

pub mod conventions;
pub mod framing;
pub mod ned;
pub mod signing;
pub mod trajectory_wire;

#[cfg(test)]
extern crate std;
