//! [`Uart`]: the endpoint image's link, three one-byte stand-ins for a UART's registers.
//!
//! Received bytes are volatile reads of `UART_RX_DATA`, as many as `UART_RX_LEVEL` says are
//! waiting; sent bytes are volatile writes to `UART_TX_DATA`. A register-sized link keeps the
//! harness out of the RAM figures: the receive queue that counts is the endpoint's own
//! ([`cyb_protocol::framing::Receiver`]).

/// The next received byte.
static mut UART_RX_DATA: u8 = 0;

/// How many received bytes are waiting.
static mut UART_RX_LEVEL: u8 = 0;

/// Where sent bytes go.
static mut UART_TX_DATA: u8 = 0;

/// The link (module docs).
pub struct Uart {
    _private: (),
}

impl Default for Uart {
    fn default() -> Self {
        Self::new()
    }
}

impl Uart {
    /// The link.
    pub const fn new() -> Self {
        Self { _private: () }
    }

    /// Reads the waiting bytes into `buf`, at most `buf.len()`; returns how many.
    pub fn read(&self, buf: &mut [u8]) -> usize {
        // SAFETY: valid u8s that nothing in the image writes; volatile reads take no reference.
        let level = usize::from(unsafe { core::ptr::read_volatile(&raw const UART_RX_LEVEL) });
        let n = level.min(buf.len());
        for b in &mut buf[..n] {
            // SAFETY: as above.
            *b = unsafe { core::ptr::read_volatile(&raw const UART_RX_DATA) };
        }
        n
    }

    /// Sends `bytes`.
    pub fn write(&self, bytes: &[u8]) {
        for b in bytes {
            // SAFETY: a valid u8; the images are single-threaded and have no interrupt handlers, so
            // nothing else accesses it.
            unsafe { core::ptr::write_volatile(&raw mut UART_TX_DATA, *b) };
        }
    }
}
