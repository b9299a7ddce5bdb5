//! [`GroundLink`]: the vehicle's MAVLink endpoint (`cyb_endpoint::Endpoint`, the SITL's and the
//! board's) on UART1, QEMU's second `-serial`, which the host bridges to its UDP/TCP links.
//!
//! It runs inside each `Step`, at the step's time, never on a clock of its own: before the step's
//! samples, every byte already waiting on UART1 (at most [`MAX_RX_BYTES_PER_STEP`], without
//! waiting for more) goes into the MAVLink receiver and each complete frame to the endpoint; after
//! the tick, the endpoint's poll sends what is due. Without a ground station nothing arrives and the
//! endpoint only reads the stack (its telemetry; the failsafe events it says as STATUSTEXT are a
//! queue of their own), so a flight steps exactly as the bare stack did.

use crate::uart::Uart;
use cyb_core::time::TimeUs;
use cyb_endpoint::{Endpoint, EndpointConfig, Vehicle};
use cyb_protocol::MessageData;
use cyb_protocol::dialect::HEARTBEAT_DATA;
use cyb_protocol::framing::{Encoder, Receiver};

/// Most MAVLink bytes taken off UART1 in one step; the rest wait for the next step.
pub const MAX_RX_BYTES_PER_STEP: usize = 256;

/// The heartbeat's interval [µs of sim time], ten times the SITL's 1 Hz: under QEMU sim time runs
/// 3 to 10 times slower than the wall clock (docs/pil.md), and a ground station times its link out
/// on the wall clock (`cyb` after 3 s without a heartbeat), so it still hears one every second
/// down to a real-time factor of 0.1.
pub const HEARTBEAT_INTERVAL_US: f32 = 100_000.0;

/// The endpoint, its receiver and encoder, and UART1 (module docs).
pub struct GroundLink {
    endpoint: Endpoint,
    receiver: Receiver,
    encoder: Encoder,
    uart: Uart,
}

impl GroundLink {
    /// The endpoint of the default configuration (system 1, component 1) on `uart`, its heartbeat
    /// every [`HEARTBEAT_INTERVAL_US`].
    pub fn new(uart: Uart) -> Self {
        let config = EndpointConfig::default();
        let mut endpoint = Endpoint::new(config);
        // Within the allowed 1000 µs … 5 s, so never refused.
        let _ = endpoint.set_stream_interval(TimeUs::ZERO, HEARTBEAT_DATA::ID, HEARTBEAT_INTERVAL_US);
        Self {
            endpoint,
            receiver: Receiver::new(),
            encoder: Encoder::new(config.system_id, config.component_id),
            uart,
        }
    }

    /// Takes the bytes waiting and hands every complete frame to the endpoint, at `now`.
    pub fn receive(&mut self, now: TimeUs, vehicle: &mut Vehicle) {
        let mut chunk = [0u8; MAX_RX_BYTES_PER_STEP];
        let mut n = 0;
        while n < chunk.len() {
            match self.uart.try_read_byte() {
                Some(b) => {
                    chunk[n] = b;
                    n += 1;
                }
                None => break,
            }
        }
        let Self { endpoint, receiver, encoder, uart } = self;
        // The bridge's links are UDP or TCP, none of them trusted for signing setup.
        receiver.feed_frames(&chunk[..n], |frame| {
            endpoint.handle_frame(now, &frame, false, vehicle, &mut |m| {
                uart.write(encoder.encode(m).raw_bytes())
            });
        });
    }

    /// Sends what the endpoint has due at `now` (telemetry, replies, STATUSTEXT).
    pub fn poll(&mut self, now: TimeUs, vehicle: &mut Vehicle) {
        let Self { endpoint, encoder, uart, .. } = self;
        endpoint.poll(now, vehicle, &mut |m| uart.write(encoder.encode(m).raw_bytes()));
    }
}
