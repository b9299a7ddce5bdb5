//! [`Uart`]: a polled driver of the CMSDK APB UART: UART0 of QEMU's mps2-an500 (at `0x4000_4000`,
//! on QEMU's first `-serial`), the lockstep link, and UART1 (at `0x4000_5000`, on the second
//! `-serial`), the MAVLink link.
//!
//! Registers (Arm CMSDK technical reference): `DATA` (+0x00), `STATE` (+0x04: bit 0 TX buffer full,
//! bit 1 RX buffer full), `CTRL` (+0x08: bit 0 TX enable, bit 1 RX enable) and `BAUDDIV` (+0x10).
//! QEMU moves no byte while `BAUDDIV` is below 16, and paces nothing after that: a byte written
//! reaches the chardev at once, and the next received byte waits until `DATA` is read.
//!
//! A receive waits in `WFI` for UART0's RX interrupt (IRQ 0 on the mps2-an500), which is enabled
//! in the NVIC but masked by PRIMASK: the core wakes when a byte arrives and takes no handler. An
//! idle core lets QEMU's I/O thread deliver the next byte at once, where polling `STATE` would
//! compete with it for QEMU's global lock on every read (the slow circle in PIL took 143 s polling,
//! 94 s asleep).
//!
//! UART1 is never waited on: [`Uart::try_read_byte`] takes a byte only when one is there, and its
//! RX interrupt stays disabled, so MAVLink bytes never wake the core out of UART0's `WFI`.

use core::ptr::{read_volatile, write_volatile};

/// UART0's base address on the mps2-an500.
const UART0_BASE: usize = 0x4000_4000;
/// UART1's base address on the mps2-an500.
const UART1_BASE: usize = 0x4000_5000;
const DATA: usize = 0x00;
const STATE: usize = 0x04;
const CTRL: usize = 0x08;
const BAUDDIV: usize = 0x10;
const STATE_TX_FULL: u32 = 1 << 0;
const STATE_RX_FULL: u32 = 1 << 1;
const CTRL_TX_EN: u32 = 1 << 0;
const CTRL_RX_EN: u32 = 1 << 1;
const CTRL_RX_INT_EN: u32 = 1 << 3;
/// `INTSTATUS` on read, `INTCLEAR` on write.
const INTCLEAR: usize = 0x0C;
const INT_RX: u32 = 1 << 1;

/// UART0's receive interrupt on the mps2-an500.
#[derive(Clone, Copy)]
struct Uart0Rx;

// SAFETY: IRQ 0 is UART0's receive interrupt in the mps2-an500's interrupt map.
unsafe impl cortex_m::interrupt::InterruptNumber for Uart0Rx {
    fn number(self) -> u16 {
        0
    }
}
/// The smallest divider the UART accepts (the emulation does not pace bytes by it).
const MIN_BAUDDIV: u32 = 16;

/// UART0 or UART1 (module docs). One instance owns the peripheral.
pub struct Uart {
    base: usize,
}

impl Uart {
    /// Enables UART0's transmitter and receiver.
    ///
    /// # Safety
    /// The caller makes this the only user of UART0.
    pub unsafe fn uart0() -> Self {
        let u = Self { base: UART0_BASE };
        u.write_reg(BAUDDIV, MIN_BAUDDIV);
        u.write_reg(CTRL, CTRL_TX_EN | CTRL_RX_EN | CTRL_RX_INT_EN);
        // Wake-ups only: with PRIMASK set a pending interrupt ends a WFI and runs no handler.
        cortex_m::interrupt::disable();
        // SAFETY: no handler can run (PRIMASK is set), so unmasking cannot break a critical section.
        unsafe { cortex_m::peripheral::NVIC::unmask(Uart0Rx) };
        u
    }

    /// Enables UART1's transmitter and receiver, without its interrupt (module docs).
    ///
    /// # Safety
    /// The caller makes this the only user of UART1.
    pub unsafe fn uart1() -> Self {
        let u = Self { base: UART1_BASE };
        u.write_reg(BAUDDIV, MIN_BAUDDIV);
        u.write_reg(CTRL, CTRL_TX_EN | CTRL_RX_EN);
        u
    }

    fn read_reg(&self, offset: usize) -> u32 {
        // SAFETY: `base + offset` is one of UART0's word registers, always mapped on the board.
        unsafe { read_volatile((self.base + offset) as *const u32) }
    }

    fn write_reg(&self, offset: usize, value: u32) {
        // SAFETY: as in `read_reg`; this driver is UART0's only user (`uart0`).
        unsafe { write_volatile((self.base + offset) as *mut u32, value) }
    }

    /// The next received byte, waiting for it (asleep, module docs).
    pub fn read_byte(&self) -> u8 {
        while self.read_reg(STATE) & STATE_RX_FULL == 0 {
            cortex_m::asm::wfi();
        }
        let byte = (self.read_reg(DATA) & 0xff) as u8;
        // The interrupt stays pending until cleared in the UART and the NVIC.
        self.write_reg(INTCLEAR, INT_RX);
        cortex_m::peripheral::NVIC::unpend(Uart0Rx);
        byte
    }

    /// The received byte waiting, if any; never waits.
    pub fn try_read_byte(&self) -> Option<u8> {
        (self.read_reg(STATE) & STATE_RX_FULL != 0).then(|| (self.read_reg(DATA) & 0xff) as u8)
    }

    /// Sends `bytes`, waiting while the transmit buffer is full.
    pub fn write(&self, bytes: &[u8]) {
        for b in bytes {
            while self.read_reg(STATE) & STATE_TX_FULL != 0 {}
            self.write_reg(DATA, u32::from(*b));
        }
    }
}

impl core::fmt::Write for Uart {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        Uart::write(self, s.as_bytes());
        Ok(())
    }
}
