//! # cyb-footprint-fw: what the MAVLink endpoint costs on the Cortex-M7
//!
//! Two firmware images for `thumbv7em-none-eabihf` that are linked only to be measured:
//!
//! - `cyb-footprint-stack` (`src/bin/stack.rs`): the baseline, a [`FlightStack`] configured from the
//!   parameter table's snapshot, fed by [`sensor_feed`] and ticked in a loop.
//! - `cyb-footprint-endpoint` (`src/bin/endpoint.rs`): the same stack inside a `Vehicle`, with the
//!   parameter table, the `Endpoint`, a `Receiver` and an `Encoder` on a [`uart`].
//!
//! `cargo run --release -p cyb-tools --bin cyb-footprint` builds both and prints their flash and
//! RAM and the difference. Every input is a volatile read and every output a volatile write, so the
//! optimiser keeps what a flying board would run; the harness statics are the same few bytes in
//! both images apart from the UART's three. The endpoint image also carries the target's
//! `size_of` of its big types ([`type_sizes`]).
//!
//! On any other target (the workspace's host builds) this library is empty and both binaries are
//! stub `main`s: every dependency is ARM-only.
//!
//! [`FlightStack`]: cyb_core::scheduler::FlightStack
#![cfg_attr(target_arch = "arm", no_std)]

#[cfg(target_arch = "arm")]
pub mod motor_out;
#[cfg(target_arch = "arm")]
pub mod sensor_feed;
#[cfg(target_arch = "arm")]
pub mod type_sizes;
#[cfg(target_arch = "arm")]
pub mod uart;

/// Stops here for good: what both images do on an error at start-up and on a panic. The images
/// are only measured, so there is nothing to report to.
#[cfg(target_arch = "arm")]
pub fn halt() -> ! {
    loop {
        cortex_m::asm::wfi();
    }
}

#[cfg(target_arch = "arm")]
#[panic_handler]
fn halt_on_panic(_: &core::panic::PanicInfo) -> ! {
    halt()
}
