//! Sans-IO framing: bytes in, messages out, and messages in, frames out.
//!
//! [`Receiver`] wraps mavlink-core's own incremental [`MavlinkReader`] around a bounded byte queue,
//! so a transport (UART interrupt, UDP socket, pseudo-terminal) pushes whatever bytes it has and
//! then drains complete, CRC-checked messages. Partial frames stay buffered between pushes; garbage
//! and frames of unknown messages are skipped by the library's decoder. Nothing allocates.
//!
//! [`Encoder`] numbers outgoing frames (the MAVLink 2 sequence byte) and serialises them into a
//! fixed [`MAVLinkV2MessageRaw`] buffer.

use crate::MavMessage;
use mavlink_core::error::MessageReadError;
use mavlink_core::{MAVLinkMessageRaw, MAVLinkV2MessageRaw, MavHeader, MavlinkReader, Message};

/// Capacity of a [`Receiver`]'s byte queue: two maximum-size MAVLink 2 frames.
pub const RX_QUEUE_BYTES: usize = 2 * mavlink_core::consts::MAX_FRAME_SIZE;

/// A bounded FIFO of received bytes, the source the library's reader pulls from.
#[derive(Clone, Debug)]
pub struct ByteQueue {
    buf: [u8; RX_QUEUE_BYTES],
    head: usize,
    len: usize,
}

impl Default for ByteQueue {
    fn default() -> Self {
        Self { buf: [0; RX_QUEUE_BYTES], head: 0, len: 0 }
    }
}

impl ByteQueue {
    /// Appends as many bytes as fit; returns how many were taken.
    pub fn push(&mut self, bytes: &[u8]) -> usize {
        let free = RX_QUEUE_BYTES - self.len;
        let n = bytes.len().min(free);
        for (i, b) in bytes[..n].iter().enumerate() {
            self.buf[(self.head + self.len + i) % RX_QUEUE_BYTES] = *b;
        }
        self.len += n;
        n
    }

    /// Bytes waiting.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when no byte is waiting.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    fn pop_into(&mut self, out: &mut [u8]) -> usize {
        let n = out.len().min(self.len);
        for (i, o) in out[..n].iter_mut().enumerate() {
            *o = self.buf[(self.head + i) % RX_QUEUE_BYTES];
        }
        self.head = (self.head + n) % RX_QUEUE_BYTES;
        self.len -= n;
        n
    }
}

#[cfg(feature = "std")]
impl std::io::Read for ByteQueue {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        Ok(self.pop_into(buf))
    }
}

#[cfg(not(feature = "std"))]
impl embedded_io::ErrorType for ByteQueue {
    type Error = core::convert::Infallible;
}

#[cfg(not(feature = "std"))]
impl embedded_io::Read for ByteQueue {
    fn read(&mut self, buf: &mut [u8]) -> Result<usize, Self::Error> {
        Ok(self.pop_into(buf))
    }
}

/// What [`Receiver::push`] and [`Receiver::next`] saw, counted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RxCounters {
    /// Messages decoded.
    pub messages: u32,
    /// CRC-valid frames whose payload did not parse (e.g. an enum value out of range).
    pub parse_errors: u32,
    /// Bytes dropped because the queue was full (the caller pushed faster than it drained).
    pub overflow_bytes: u32,
}

/// Bytes in, messages out (module docs).
pub struct Receiver {
    reader: MavlinkReader<ByteQueue>,
    counters: RxCounters,
}

impl Default for Receiver {
    fn default() -> Self {
        Self::new()
    }
}

impl Receiver {
    /// An empty receiver.
    pub fn new() -> Self {
        Self { reader: MavlinkReader::new(ByteQueue::default()), counters: RxCounters::default() }
    }

    /// Queues received bytes; returns how many were taken. Drain with [`Receiver::next`] between
    /// pushes of more than [`RX_QUEUE_BYTES`]: what does not fit is dropped and counted.
    pub fn push(&mut self, bytes: &[u8]) -> usize {
        let n = self.reader.get_mut().push(bytes);
        let dropped = (bytes.len() - n) as u32;
        self.counters.overflow_bytes = self.counters.overflow_bytes.saturating_add(dropped);
        n
    }

    /// Pushes all of `bytes`, handing every message completed on the way to `on_message`, so no
    /// byte is dropped however long the slice.
    pub fn feed(&mut self, mut bytes: &[u8], mut on_message: impl FnMut(MavHeader, MavMessage)) {
        while !bytes.is_empty() {
            let n = self.reader.get_mut().push(bytes);
            bytes = &bytes[n..];
            while let Some((h, m)) = self.next() {
                on_message(h, m);
            }
        }
    }

    /// The next complete message, or `None` when the queued bytes hold no complete frame.
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> Option<(MavHeader, MavMessage)> {
        loop {
            match self.reader.read_any_message::<MavMessage>() {
                Ok(m) => {
                    self.counters.messages = self.counters.messages.saturating_add(1);
                    return Some(m);
                }
                Err(MessageReadError::Parse(_)) => {
                    self.counters.parse_errors = self.counters.parse_errors.saturating_add(1);
                }
                // The queue is empty: the rest of a partial frame has not arrived yet.
                Err(_) => return None,
            }
        }
    }

    /// The next complete message with the frame it came in, byte for byte (for a log that must
    /// replay losslessly), or `None` when the queued bytes hold no complete frame. A frame whose
    /// CRC is valid but whose payload does not decode counts as a parse error.
    pub fn next_frame(&mut self) -> Option<Frame> {
        loop {
            match self.reader.read_any_raw_message::<MavMessage>() {
                Ok(raw) => {
                    let header = MavHeader {
                        system_id: raw.system_id(),
                        component_id: raw.component_id(),
                        sequence: raw.sequence(),
                    };
                    match MavMessage::parse(raw.version(), raw.message_id(), raw.payload()) {
                        Ok(message) => {
                            self.counters.messages = self.counters.messages.saturating_add(1);
                            return Some(Frame { header, message, raw });
                        }
                        Err(_) => self.counters.parse_errors = self.counters.parse_errors.saturating_add(1),
                    }
                }
                Err(MessageReadError::Parse(_)) => {
                    self.counters.parse_errors = self.counters.parse_errors.saturating_add(1);
                }
                Err(_) => return None,
            }
        }
    }

    /// As [`Receiver::feed`], with each message's frame.
    pub fn feed_frames(&mut self, mut bytes: &[u8], mut on_frame: impl FnMut(Frame)) {
        while !bytes.is_empty() {
            let n = self.reader.get_mut().push(bytes);
            bytes = &bytes[n..];
            while let Some(f) = self.next_frame() {
                on_frame(f);
            }
        }
    }

    /// What was received so far.
    pub fn counters(&self) -> RxCounters {
        self.counters
    }
}

/// A received message and the frame it came in.
pub struct Frame {
    /// Sender and sequence.
    pub header: MavHeader,
    /// The message.
    pub message: MavMessage,
    /// The frame as received (MAVLink 1 or 2, with its CRC and any signature).
    pub raw: MAVLinkMessageRaw,
}

impl Frame {
    /// The frame's bytes, as received.
    pub fn raw_bytes(&self) -> &[u8] {
        match &self.raw {
            MAVLinkMessageRaw::V1(r) => r.raw_bytes(),
            MAVLinkMessageRaw::V2(r) => r.raw_bytes(),
        }
    }
}

/// Messages in, numbered MAVLink 2 frames out (module docs).
#[derive(Clone, Copy, Debug)]
pub struct Encoder {
    system_id: u8,
    component_id: u8,
    sequence: u8,
}

impl Encoder {
    /// An encoder that sends as `system_id`/`component_id`.
    pub const fn new(system_id: u8, component_id: u8) -> Self {
        Self { system_id, component_id, sequence: 0 }
    }

    /// Our system id.
    pub const fn system_id(&self) -> u8 {
        self.system_id
    }

    /// Our component id.
    pub const fn component_id(&self) -> u8 {
        self.component_id
    }

    /// Serialises `message` as the next frame of this sender.
    pub fn encode(&mut self, message: &MavMessage) -> MAVLinkV2MessageRaw {
        let header = MavHeader {
            system_id: u32::from(self.system_id),
            component_id: self.component_id,
            sequence: self.sequence,
        };
        self.sequence = self.sequence.wrapping_add(1);
        let mut raw = MAVLinkV2MessageRaw::new();
        raw.serialize_message(header, message);
        raw
    }

    /// As [`Encoder::encode`], signed with `key` on `link_id` at `timestamp_10us`
    /// ([`crate::signing`]; the caller's [`crate::signing::SigningClock`] keeps it increasing).
    pub fn encode_signed(
        &mut self,
        message: &MavMessage,
        key: &crate::signing::SecretKey,
        link_id: u8,
        timestamp_10us: u64,
    ) -> MAVLinkV2MessageRaw {
        let mut raw = self.encode(message);
        let extra_crc = MavMessage::extra_crc(message.message_id());
        crate::signing::sign(&mut raw, extra_crc, key, link_id, timestamp_10us);
        raw
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dialect::{HEARTBEAT_DATA, MavAutopilot, MavModeFlag, MavState, MavType};
    use std::vec::Vec;

    fn heartbeat() -> MavMessage {
        MavMessage::HEARTBEAT(HEARTBEAT_DATA {
            custom_mode: 7,
            mavtype: MavType::MAV_TYPE_QUADROTOR,
            autopilot: MavAutopilot::MAV_AUTOPILOT_GENERIC,
            base_mode: MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
            system_status: MavState::MAV_STATE_STANDBY,
            mavlink_version: 3,
        })
    }

    #[test]
    fn a_frame_split_at_every_byte_decodes_once() {
        let mut enc = Encoder::new(1, 1);
        let raw = enc.encode(&heartbeat());
        let bytes = raw.raw_bytes();
        for cut in 0..=bytes.len() {
            let mut rx = Receiver::new();
            rx.push(&bytes[..cut]);
            let first = rx.next();
            rx.push(&bytes[cut..]);
            let second = rx.next();
            let got: Vec<_> = first.into_iter().chain(second).collect();
            assert_eq!(got.len(), 1, "cut at {cut}");
            assert_eq!(got[0].1, heartbeat());
            assert_eq!(got[0].0.system_id, 1);
        }
    }

    #[test]
    fn garbage_and_corrupt_frames_are_skipped() {
        let mut enc = Encoder::new(1, 1);
        let good = enc.encode(&heartbeat());
        let mut bad = enc.encode(&heartbeat());
        let n = bad.raw_bytes().len();
        bad.as_mut_slice()[n - 1] ^= 0xff; // checksum byte
        let mut stream = std::vec![0x00, 0xfd, 0x55, 0x12];
        stream.extend_from_slice(bad.raw_bytes());
        stream.extend_from_slice(good.raw_bytes());
        let mut rx = Receiver::new();
        let mut got = std::vec::Vec::new();
        rx.feed(&stream, |h, m| got.push((h.sequence, m)));
        assert_eq!(got.len(), 1);
        assert_eq!(got[0].0, 0, "the good frame is the first one encoded");
    }

    #[test]
    fn frames_come_out_byte_for_byte_with_their_message() {
        let mut enc = Encoder::new(7, 1);
        let first = enc.encode(&heartbeat());
        let second = enc.encode(&heartbeat());
        let mut stream = std::vec![0x55, 0x00];
        stream.extend_from_slice(first.raw_bytes());
        let mut corrupt = second.raw_bytes().to_vec();
        *corrupt.last_mut().unwrap() ^= 0xff;
        stream.extend_from_slice(&corrupt);
        stream.extend_from_slice(second.raw_bytes());
        let mut rx = Receiver::new();
        let mut got = std::vec::Vec::new();
        rx.feed_frames(&stream, |f| got.push((f.header, f.raw_bytes().to_vec(), f.message)));
        assert_eq!(got.len(), 2, "the corrupt copy is skipped");
        assert_eq!(got[0].1, first.raw_bytes());
        assert_eq!(got[1].1, second.raw_bytes());
        assert_eq!((got[1].0.system_id, got[1].0.sequence), (7, 1));
        assert!(matches!(got[0].2, MavMessage::HEARTBEAT(_)));
    }

    #[test]
    fn sequence_numbers_count_up_and_wrap() {
        let mut enc = Encoder::new(3, 4);
        let mut seqs = std::vec::Vec::new();
        for _ in 0..258 {
            seqs.push(enc.encode(&heartbeat()).sequence());
        }
        assert_eq!(seqs[0], 0);
        assert_eq!(seqs[255], 255);
        assert_eq!(seqs[256], 0);
    }

    #[test]
    fn a_long_burst_loses_nothing_through_feed() {
        let mut enc = Encoder::new(1, 1);
        let mut stream = std::vec::Vec::new();
        for _ in 0..50 {
            stream.extend_from_slice(enc.encode(&heartbeat()).raw_bytes());
        }
        let mut rx = Receiver::new();
        let mut count = 0;
        rx.feed(&stream, |_, _| count += 1);
        assert_eq!(count, 50);
        assert_eq!(rx.counters().overflow_bytes, 0);
    }
}
