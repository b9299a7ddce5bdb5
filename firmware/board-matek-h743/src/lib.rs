//! # cyb-board-matek-h743: the flight firmware for the MATEK H743 flight controllers
//!
//! Runs the `cyb-core` flight stack on an STM32H743VI at 480 MHz (board, pin map, wiring and
//! flashing: `docs/board.md`). The modules, by what they talk to:
//!
//! - [`imu`], [`baro`], [`mag`]: the sensors (ICM-42688-P on SPI1, DPS310 on I2C2, QMC5883L on
//!   I2C1), each a register map, its scaling to SI units (pure) and an async driver (target);
//! - [`alignment`]: how a sensor's axes sit in the body frame;
//! - [`dshot`]: DShot600 frames and bidirectional eRPM replies (pure), and the timer output;
//! - [`rc`]: CRSF frames from the receiver and the arm and kill switches (pure);
//! - `clocks`, `leds`, `mavlink_link`, `flight`: target only (clock tree, status LEDs, MAVLink on
//!   a UART and on USB CDC-ACM, and the flight tasks).
//!
//! The pure parts compile on every target so `cargo test -p cyb-board-matek-h743` checks them on
//! the host; everything that touches the chip is `cfg(target_arch = "arm")`, and every
//! target-only dependency is under `[target.'cfg(target_arch = "arm")'.dependencies]`, so the
//! workspace's host builds stay as fast as before.
#![cfg_attr(target_arch = "arm", no_std)]

pub mod alignment;
pub mod baro;
pub mod dshot;
pub mod imu;
pub mod mag;
pub mod rc;

#[cfg(target_arch = "arm")]
pub mod clocks;
#[cfg(target_arch = "arm")]
pub mod irqs;
#[cfg(target_arch = "arm")]
pub mod leds;
#[cfg(target_arch = "arm")]
pub mod mailbox;
#[cfg(target_arch = "arm")]
pub mod mavlink_link;
#[cfg(target_arch = "arm")]
pub mod tasks;

/// Stops here for good, interrupts off: what the firmware does when it cannot start, and on a
/// panic. The motors get no more frames, so the ESCs disarm by their own signal-loss timeout.
#[cfg(target_arch = "arm")]
pub fn halt() -> ! {
    cortex_m::interrupt::disable();
    loop {
        cortex_m::asm::wfi();
    }
}

#[cfg(target_arch = "arm")]
#[panic_handler]
fn halt_on_panic(_: &core::panic::PanicInfo) -> ! {
    halt()
}
