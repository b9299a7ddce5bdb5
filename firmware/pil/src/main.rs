//! `cyb-pil-fw`: the flight stack on QEMU's mps2-an500 (Cortex-M7), flown by the host in lockstep.
//!
//! At reset it enables UART0 and UART1 ([`uart`]) and waits for requests of the PIL protocol
//! (`cyb_pil_protocol`: postcard messages in COBS frames). Each request is answered with exactly one
//! reply by the [`session`]: parameters staged, the stack built from the table, the trajectory
//! loaded in segments, then one `Step` per physics step (samples in, rotor commands and the report's
//! view of the stack out). Each `Step` also serves the MAVLink endpoint on UART1 ([`ground_link`]):
//! the bytes a ground station sent, then the telemetry due. The firmware has no clock of its own:
//! every time it uses comes in the requests. On a panic it writes `cyb-pil-fw panicked at FILE:LINE` between two frame terminators
//! (which the host shows in its error) and stops.
//!
//! `cyb-sitl fly --pil` and `cyb-sitl run --pil` run it: `qemu-system-arm -M mps2-an500 -nographic
//! -kernel ELF -serial chardev:… -serial chardev:…` (docs/pil.md). Build it with `cargo build
//! --release -p cyb-pil-fw --target thumbv7em-none-eabihf`. A host build is a stub `main`.

#![cfg_attr(target_arch = "arm", no_std, no_main)]

#[cfg(not(target_arch = "arm"))]
fn main() {
    eprintln!(
        "cyb-pil-fw is Cortex-M7 firmware for QEMU's mps2-an500: build it with `cargo build --release \
         -p cyb-pil-fw --target thumbv7em-none-eabihf` and fly it with `cyb-sitl fly --pil`"
    );
    std::process::exit(2);
}

#[cfg(target_arch = "arm")]
mod ground_link;
#[cfg(target_arch = "arm")]
mod session;
#[cfg(target_arch = "arm")]
mod uart;

#[cfg(target_arch = "arm")]
mod firmware {
    use crate::ground_link::GroundLink;
    use crate::session::Session;
    use crate::uart::Uart;
    use cortex_m_rt::entry;
    use cyb_pil_protocol::{Decoder, MAX_FRAME_BYTES, Refusal, Reply, Request, encode};

    #[entry]
    fn main() -> ! {
        // SAFETY: the only user of UART0 outside the panic handler, which takes over for good.
        let uart = unsafe { Uart::uart0() };
        // SAFETY: UART1's only user.
        let Some(ground) = cortex_m::singleton!(: GroundLink = GroundLink::new(unsafe { Uart::uart1() }))
        else {
            halt()
        };
        // Each `None` only on a second call; `main` runs once.
        let Some(session) = cortex_m::singleton!(: Session = Session::new()) else { halt() };
        let Some(decoder) = cortex_m::singleton!(: Decoder = Decoder::new()) else { halt() };
        let Some(out) = cortex_m::singleton!(: [u8; MAX_FRAME_BYTES] = [0; MAX_FRAME_BYTES]) else { halt() };
        loop {
            let byte = uart.read_byte();
            let reply = match decoder.push::<Request>(byte) {
                None => continue,
                Some(Ok(request)) => session.handle(&request, ground),
                Some(Err(_)) => Reply::Refused(Refusal::Malformed),
            };
            // Every reply fits a frame (the protocol's tests encode the largest).
            if let Ok(frame) = encode(&reply, out) {
                uart.write(frame);
            }
        }
    }

    /// Stops for good.
    pub fn halt() -> ! {
        loop {
            cortex_m::asm::wfi();
        }
    }

    #[panic_handler]
    fn panicked(info: &core::panic::PanicInfo) -> ! {
        use core::fmt::Write as _;
        // SAFETY: `main` never runs again; this handler is UART0's user from now on.
        let mut uart = unsafe { Uart::uart0() };
        uart.write(&[0]);
        let _ = match info.location() {
            Some(l) => write!(uart, "cyb-pil-fw panicked at {}:{}", l.file(), l.line()),
            None => write!(uart, "cyb-pil-fw panicked"),
        };
        uart.write(&[0]);
        halt()
    }
}
