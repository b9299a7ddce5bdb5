//! MAVLink to the ground station over two links at once: UART1 (a telemetry radio, 115 200 baud)
//! and USB CDC-ACM (a cable on the bench).
//!
//! The endpoint ([`cyb_endpoint::Endpoint`]) and both [`Receiver`]s live in the flight task, which
//! owns the vehicle, so nothing about the vehicle is shared between priorities. Bytes cross to the
//! low-priority IO tasks through one pair of bounded [`Pipe`]s per link:
//!
//! ```text
//!  UART1 / USB ──(IO task)──▶ rx pipe ──▶ Receiver ──▶ Endpoint::handle_frame ──▶ Vehicle
//!  UART1 / USB ◀──(IO task)── tx pipe ◀── Encoder ◀── Endpoint (replies, telemetry)
//! ```
//!
//! A message is written to a link's tx pipe whole or not at all (when the pipe lacks room it is
//! dropped and counted in [`Link::dropped_messages`]), so a slow link never holds up the flight
//! task and never receives half a frame. The USB link is `trusted` for signing (it may provision a
//! key: `docs/signing.md`), the radio is not. Outgoing frames are unsigned, as in the footprint image.

use core::sync::atomic::{AtomicU32, Ordering};
use cyb_core::time::TimeUs;
use cyb_endpoint::{Endpoint, EndpointConfig, Vehicle};
use cyb_protocol::MavMessage;
use cyb_protocol::framing::{Encoder, Receiver};
use embassy_sync::blocking_mutex::raw::CriticalSectionRawMutex;
use embassy_sync::pipe::Pipe;

/// Bytes each pipe holds: a few full MAVLink 2 frames (280 bytes at most).
pub const PIPE_BYTES: usize = 2048;

/// Bytes moved from a rx pipe into its receiver per call of [`MavlinkLinks::receive`].
const RX_CHUNK_BYTES: usize = 128;

/// One link's byte pipes and its counters.
pub struct Link {
    /// Bytes received, written by the link's IO task.
    pub rx: Pipe<CriticalSectionRawMutex, PIPE_BYTES>,
    /// Bytes to send, read by the link's IO task.
    pub tx: Pipe<CriticalSectionRawMutex, PIPE_BYTES>,
    /// Messages not sent because the tx pipe was full.
    pub dropped_messages: AtomicU32,
    /// May provision a signing key.
    pub trusted: bool,
}

impl Link {
    /// An idle link.
    pub const fn new(trusted: bool) -> Self {
        Self { rx: Pipe::new(), tx: Pipe::new(), dropped_messages: AtomicU32::new(0), trusted }
    }

    /// Queues `bytes` whole, or counts a drop.
    fn send(&self, bytes: &[u8]) {
        if self.tx.free_capacity() >= bytes.len() {
            // The flight task is the pipe's only writer, so the room checked is still there.
            let _ = self.tx.try_write(bytes);
        } else {
            self.dropped_messages.fetch_add(1, Ordering::Relaxed);
        }
    }
}

/// The radio on UART1.
pub static UART_LINK: Link = Link::new(false);

/// The USB CDC-ACM port.
pub static USB_LINK: Link = Link::new(true);

/// Both links' receivers, the endpoint and the encoder: the flight task's half of MAVLink.
pub struct MavlinkLinks {
    endpoint: &'static mut Endpoint,
    receivers: [&'static mut Receiver; 2],
    encoder: Encoder,
}

impl MavlinkLinks {
    /// The endpoint half, with its (large) state in statics.
    pub fn new(
        config: &EndpointConfig,
        endpoint: &'static mut Endpoint,
        uart: &'static mut Receiver,
        usb: &'static mut Receiver,
    ) -> Self {
        Self {
            endpoint,
            receivers: [uart, usb],
            encoder: Encoder::new(config.system_id, config.component_id),
        }
    }

    /// Hands every message waiting on either link to the endpoint.
    pub fn receive(&mut self, now: TimeUs, vehicle: &mut Vehicle) {
        let links = [&UART_LINK, &USB_LINK];
        let encoder = &mut self.encoder;
        let mut send = |m: &MavMessage| {
            let frame = encoder.encode(m);
            for link in [&UART_LINK, &USB_LINK] {
                link.send(frame.raw_bytes());
            }
        };
        for (link, receiver) in links.iter().zip(self.receivers.iter_mut()) {
            let mut chunk = [0u8; RX_CHUNK_BYTES];
            // Bounded per call: at most one chunk per link and tick.
            let n = link.rx.try_read(&mut chunk).unwrap_or(0);
            receiver.push(&chunk[..n]);
            while let Some(frame) = receiver.next_frame() {
                self.endpoint.handle_frame(now, &frame, link.trusted, vehicle, &mut send);
            }
        }
    }

    /// Lets the endpoint send what is due (heartbeat, telemetry, replies in progress).
    pub fn poll(&mut self, now: TimeUs, vehicle: &mut Vehicle) {
        let encoder = &mut self.encoder;
        let mut send = |m: &MavMessage| {
            let frame = encoder.encode(m);
            for link in [&UART_LINK, &USB_LINK] {
                link.send(frame.raw_bytes());
            }
        };
        self.endpoint.poll(now, vehicle, &mut send);
    }
}
