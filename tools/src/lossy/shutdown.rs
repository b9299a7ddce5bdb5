//! A stop request on SIGTERM or SIGINT, without a signal-handling dependency.
//!
//! The handler only stores to a static atomic flag, which is async-signal-safe; the proxy's main
//! loop polls [`stop_requested`]. On targets other than Unix nothing is installed and the flag only
//! changes through [`request_stop`].

use std::sync::atomic::{AtomicBool, Ordering};

static STOP: AtomicBool = AtomicBool::new(false);

/// Whether a stop was requested (by a signal or [`request_stop`]).
pub fn stop_requested() -> bool {
    STOP.load(Ordering::Acquire)
}

/// Requests a stop, as SIGTERM would.
pub fn request_stop() {
    STOP.store(true, Ordering::Release);
}

/// Makes SIGTERM and SIGINT request a stop instead of killing the process. Returns whether the
/// handlers were installed.
pub fn stop_on_termination_signals() -> bool {
    platform::install()
}

#[cfg(unix)]
mod platform {
    use std::ffi::c_int;

    /// POSIX signal numbers; the same on every Unix Rust supports.
    const SIGINT: c_int = 2;
    const SIGTERM: c_int = 15;
    /// `SIG_ERR`, `(sighandler_t) -1`.
    const SIG_ERR: usize = usize::MAX;

    unsafe extern "C" {
        /// `signal(2)` from the C library that `std` already links.
        fn signal(signum: c_int, handler: extern "C" fn(c_int)) -> usize;
    }

    extern "C" fn on_signal(_signum: c_int) {
        super::request_stop();
    }

    pub fn install() -> bool {
        [SIGINT, SIGTERM].into_iter().all(|signum| {
            // SAFETY: `on_signal` has the C handler signature and only performs an atomic store,
            // which is async-signal-safe.
            unsafe { signal(signum, on_signal) != SIG_ERR }
        })
    }
}

#[cfg(not(unix))]
mod platform {
    pub fn install() -> bool {
        false
    }
}
