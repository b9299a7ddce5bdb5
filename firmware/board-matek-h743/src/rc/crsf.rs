//! CRSF (Crossfire / ExpressLRS) frames from the receiver, parsed byte by byte.
//!
//! The receiver sends at 420 000 baud, 8N1, frames of
//!
//! ```text
//! [address 0xC8] [length n] [type] [payload: n − 2 bytes] [CRC-8]
//! ```
//!
//! where `n` counts type, payload and CRC (2 ≤ n ≤ 62, so a frame is at most [`MAX_FRAME_BYTES`])
//! and the CRC is CRC-8/DVB-S2 (polynomial 0xD5, init 0) over type and payload. The frames read here:
//!
//! - `0x16` RC channels: 22 bytes holding 16 channels of 11 bits each, little-endian bit order
//!   (channel 0 in the lowest 11 bits of the first bytes). A channel's ticks `c` (172 … 1811,
//!   centre 992) map to a pulse width `1500 + (c − 992)·5/8` µs, so 172 → 987.5 µs and
//!   1811 → 2011.9 µs.
//! - `0x14` link statistics: the uplink's link quality [%] and RSSI [−dBm] among ten bytes.
//!
//! Anything else with a good CRC is [`Frame::Other`]. A byte that cannot start a frame, a length
//! out of range or a bad CRC is an error the caller counts; the parser then looks for the next
//! address byte, so it resynchronises on its own.

use crc::{CRC_8_DVB_S2, Crc};

/// The address byte that starts a frame to the flight controller.
pub const ADDRESS_FLIGHT_CONTROLLER: u8 = 0xC8;

/// The longest frame: address, length and 62 counted bytes.
pub const MAX_FRAME_BYTES: usize = 64;

/// RC channels in one frame.
pub const CHANNELS: usize = 16;

/// Frame type: packed RC channels.
pub const TYPE_RC_CHANNELS: u8 = 0x16;

/// Frame type: link statistics.
pub const TYPE_LINK_STATISTICS: u8 = 0x14;

/// Payload bytes of an RC-channels frame.
const RC_PAYLOAD_BYTES: usize = 22;

/// Payload bytes of a link-statistics frame.
const LINK_PAYLOAD_BYTES: usize = 10;

/// Smallest and largest value of the length byte.
const LENGTH_RANGE: core::ops::RangeInclusive<u8> = 2..=62;

const CRC8: Crc<u8> = Crc::<u8>::new(&CRC_8_DVB_S2);

/// One frame read from the receiver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Frame {
    /// The 16 channels [µs], in channel order.
    RcChannels([u16; CHANNELS]),
    /// The uplink's quality.
    LinkStatistics {
        /// Uplink RSSI of the first antenna [−dBm].
        uplink_rssi_neg_dbm: u8,
        /// Uplink link quality [%].
        uplink_quality_pct: u8,
    },
    /// A frame of another type, with a good CRC: its type byte.
    Other(u8),
}

/// Why bytes were dropped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CrsfError {
    /// A byte where an address was expected that is not [`ADDRESS_FLIGHT_CONTROLLER`]: the byte.
    NotAnAddress(u8),
    /// A length byte outside 2 … 62: the byte.
    BadLength(u8),
    /// The CRC did not match: the frame's type byte.
    BadCrc(u8),
    /// A known type with the wrong payload size: type and payload bytes.
    BadPayload(u8, usize),
}

/// CRC-8/DVB-S2 of `bytes` (module docs).
pub fn crc8(bytes: &[u8]) -> u8 {
    CRC8.checksum(bytes)
}

/// A channel's ticks → pulse width [µs] (module docs), rounded to nearest.
pub fn ticks_to_us(ticks: u16) -> u16 {
    // (c − 992)·5/8 + 1500 = (5c + 7040)/8; ticks are 11 bits, so no overflow in u32.
    ((5 * u32::from(ticks) + 7040 + 4) / 8) as u16
}

/// The 16 channels' ticks from an RC-channels payload (module docs).
pub fn unpack_channels(payload: &[u8; RC_PAYLOAD_BYTES]) -> [u16; CHANNELS] {
    let mut ticks = [0u16; CHANNELS];
    let mut acc: u32 = 0;
    let mut acc_bits = 0;
    let mut next = 0;
    for byte in payload {
        acc |= u32::from(*byte) << acc_bits;
        acc_bits += 8;
        while acc_bits >= 11 && next < CHANNELS {
            ticks[next] = (acc & 0x7FF) as u16;
            acc >>= 11;
            acc_bits -= 11;
            next += 1;
        }
    }
    ticks
}

/// The byte-at-a-time parser (module docs).
#[derive(Clone, Debug)]
pub struct Parser {
    buf: [u8; MAX_FRAME_BYTES],
    len: usize,
}

impl Default for Parser {
    fn default() -> Self {
        Self::new()
    }
}

impl Parser {
    /// A parser waiting for an address byte.
    pub const fn new() -> Self {
        Self { buf: [0; MAX_FRAME_BYTES], len: 0 }
    }

    /// Takes one byte; returns a frame when it completes one, an error when bytes were dropped,
    /// and `None` while a frame is still coming.
    pub fn push(&mut self, byte: u8) -> Option<Result<Frame, CrsfError>> {
        match self.len {
            0 if byte != ADDRESS_FLIGHT_CONTROLLER => return Some(Err(CrsfError::NotAnAddress(byte))),
            1 if !LENGTH_RANGE.contains(&byte) => {
                self.len = 0;
                return Some(Err(CrsfError::BadLength(byte)));
            }
            _ => {}
        }
        // `len` < 2 + 62 = MAX_FRAME_BYTES here: the frame ends (and `len` resets) at 2 + n.
        self.buf[self.len] = byte;
        self.len += 1;
        let total = 2 + usize::from(self.buf[1]);
        if self.len < 2 || self.len < total {
            return None;
        }
        self.len = 0;
        Some(Self::decode(&self.buf[2..total]))
    }

    /// Checks and decodes `counted` = type, payload and CRC.
    fn decode(counted: &[u8]) -> Result<Frame, CrsfError> {
        let (body, crc) = counted.split_at(counted.len() - 1);
        let kind = body[0];
        if crc8(body) != crc[0] {
            return Err(CrsfError::BadCrc(kind));
        }
        let payload = &body[1..];
        match kind {
            TYPE_RC_CHANNELS => {
                let packed: &[u8; RC_PAYLOAD_BYTES] =
                    payload.try_into().map_err(|_| CrsfError::BadPayload(kind, payload.len()))?;
                Ok(Frame::RcChannels(unpack_channels(packed).map(ticks_to_us)))
            }
            TYPE_LINK_STATISTICS => {
                if payload.len() != LINK_PAYLOAD_BYTES {
                    return Err(CrsfError::BadPayload(kind, payload.len()));
                }
                Ok(Frame::LinkStatistics { uplink_rssi_neg_dbm: payload[0], uplink_quality_pct: payload[2] })
            }
            other => Ok(Frame::Other(other)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(kind: u8, payload: &[u8]) -> Vec<u8> {
        let mut f = vec![ADDRESS_FLIGHT_CONTROLLER, (payload.len() + 2) as u8, kind];
        f.extend_from_slice(payload);
        let crc = crc8(&f[2..]);
        f.push(crc);
        f
    }

    fn parse_all(parser: &mut Parser, bytes: &[u8]) -> Vec<Result<Frame, CrsfError>> {
        bytes.iter().filter_map(|b| parser.push(*b)).collect()
    }

    #[test]
    fn crc8_is_dvb_s2() {
        // The catalogue's check value of CRC-8/DVB-S2.
        assert_eq!(crc8(b"123456789"), 0xBC);
        // By hand, polynomial 0xD5: 0x01 shifted through 8 steps gives 0xD5.
        assert_eq!(crc8(&[0x01]), 0xD5);
    }

    #[test]
    fn channels_unpack_eleven_bits_little_endian() {
        let mut p = [0u8; RC_PAYLOAD_BYTES];
        // Channel 0 = 0x7FF: its 11 bits fill byte 0 and the low 3 bits of byte 1.
        p[0] = 0xFF;
        p[1] = 0x07;
        // Channel 1 = 1: bit 11 = byte 1 bit 3.
        p[1] |= 0x08;
        // Channel 15 = 0x400: bits 165 … 175, its top bit is bit 175 = byte 21 bit 7.
        p[21] = 0x80;
        let t = unpack_channels(&p);
        assert_eq!(t[0], 0x7FF);
        assert_eq!(t[1], 1);
        assert_eq!(t[15], 0x400);
        assert!(t[2..15].iter().all(|c| *c == 0));
    }

    #[test]
    fn ticks_map_to_pulse_widths() {
        assert_eq!(ticks_to_us(992), 1500);
        assert_eq!(ticks_to_us(172), 988);
        assert_eq!(ticks_to_us(1811), 2012);
    }

    #[test]
    fn an_rc_frame_parses_and_garbage_before_it_is_reported() {
        // All 16 channels at 992 ticks (0x3E0): the bit pattern repeats every 11 bytes.
        let mut packed = [0u8; RC_PAYLOAD_BYTES];
        for ch in 0..CHANNELS {
            let bit = ch * 11;
            for b in 0..11 {
                if (992 >> b) & 1 == 1 {
                    packed[(bit + b) / 8] |= 1 << ((bit + b) % 8);
                }
            }
        }
        let mut bytes = vec![0x00, 0x55];
        bytes.extend(frame(TYPE_RC_CHANNELS, &packed));
        let mut parser = Parser::new();
        let out = parse_all(&mut parser, &bytes);
        assert_eq!(
            out,
            vec![
                Err(CrsfError::NotAnAddress(0x00)),
                Err(CrsfError::NotAnAddress(0x55)),
                Ok(Frame::RcChannels([1500; CHANNELS]))
            ]
        );
    }

    #[test]
    fn a_bad_crc_is_refused_and_the_next_frame_still_parses() {
        let mut bad = frame(TYPE_LINK_STATISTICS, &[40, 0, 99, 10, 0, 4, 2, 50, 100, 8]);
        let last = bad.len() - 1;
        bad[last] ^= 0x01;
        let good = frame(TYPE_LINK_STATISTICS, &[40, 0, 99, 10, 0, 4, 2, 50, 100, 8]);
        let mut parser = Parser::new();
        let out = parse_all(&mut parser, &[bad, good].concat());
        assert_eq!(
            out,
            vec![
                Err(CrsfError::BadCrc(TYPE_LINK_STATISTICS)),
                Ok(Frame::LinkStatistics { uplink_rssi_neg_dbm: 40, uplink_quality_pct: 99 })
            ]
        );
    }

    #[test]
    fn bad_lengths_and_payload_sizes_are_refused() {
        let mut parser = Parser::new();
        assert_eq!(parse_all(&mut parser, &[0xC8, 63]), vec![Err(CrsfError::BadLength(63))]);
        assert_eq!(parse_all(&mut parser, &[0xC8, 1]), vec![Err(CrsfError::BadLength(1))]);
        let short = frame(TYPE_RC_CHANNELS, &[0; 21]);
        assert_eq!(parse_all(&mut parser, &short), vec![Err(CrsfError::BadPayload(TYPE_RC_CHANNELS, 21))]);
        let other = frame(0x29, &[1, 2, 3]);
        assert_eq!(parse_all(&mut parser, &other), vec![Ok(Frame::Other(0x29))]);
    }
}
