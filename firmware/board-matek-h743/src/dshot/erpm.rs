//! Bidirectional DShot's reply: the electrical period of the motor, GCR coded.
//!
//! About 30 µs after an inverted frame the ESC drives the same wire with 21 line bits at 5/4 of the
//! DShot bit rate (750 kbit/s for DShot600). Decoding, as the protocol defines it:
//!
//! 1. **Line → GCR.** The 21 bits `r` (bit 20 the start bit) carry the 20-bit GCR word in their
//!    transitions: `g = (r ⊕ r>>1) & 0xFFFFF`.
//! 2. **GCR → 16 bits.** Each 5-bit group of `g` (most significant first) is one nibble by the
//!    table [`GCR_TO_NIBBLE`]; an unknown quintet is an error.
//! 3. **Checksum.** The 16 bits `eeem mmmm mmmm cccc` check when the XOR of their four nibbles is
//!    `0xF`.
//! 4. **Period.** The electrical period is `m << e` µs (`e` 3 bits, `m` 9 bits);
//!    `e = 7, m = 511` (period 65 408 µs) is what a stopped motor reports.
//!
//! The mechanical speed follows from the motor's pole pairs `p`: eRPM = 60·10⁶ / period, and
//! `ω = 2π · 10⁶ / (period_us · p)` [rad/s].
//!
//! Extended DShot telemetry (EDT) frames reuse the same code space; the firmware never enables
//! EDT, so every frame is read as a period.
//!
//! [`raw_from_edges`] builds `r` from the line's edge times as an input capture records them;
//! [`edges_from_samples`] finds those edges in samples of the GPIO port taken at a fixed rate (the
//! other way to receive: a timer-paced DMA copy of the port's input register).

use core::f32::consts::TAU;

/// The 21 line bits of one reply.
pub const LINE_BITS: u32 = 21;

/// The electrical period a stopped motor reports [µs] (module docs, step 4).
pub const STOPPED_PERIOD_US: u32 = 511 << 7;

/// GCR quintet → nibble; [`None`] for quintets that are not codes.
pub const GCR_TO_NIBBLE: [Option<u8>; 32] = {
    let mut t = [None; 32];
    let codes: [u8; 16] =
        [0x19, 0x1B, 0x12, 0x13, 0x1D, 0x15, 0x16, 0x17, 0x1A, 0x09, 0x0A, 0x0B, 0x1E, 0x0D, 0x0E, 0x0F];
    let mut nibble = 0;
    while nibble < 16 {
        t[codes[nibble] as usize] = Some(nibble as u8);
        nibble += 1;
    }
    t
};

/// Why a reply could not be read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TelemetryError {
    /// A 5-bit group that is no GCR code: the group's value.
    BadQuintet(u8),
    /// The checksum did not come out `0xF`: the decoded 16 bits.
    BadChecksum(u16),
    /// The line bits did not form a reply (no start edge, or more than [`LINE_BITS`] bits).
    BadTiming,
}

/// The electrical period in one reply [µs].
pub fn decode_period_us(raw21: u32) -> Result<u32, TelemetryError> {
    let gcr = (raw21 ^ (raw21 >> 1)) & 0xF_FFFF;
    let mut value: u16 = 0;
    for group in (0..4).rev() {
        let quintet = ((gcr >> (5 * group)) & 0x1F) as u8;
        let nibble = GCR_TO_NIBBLE[usize::from(quintet)].ok_or(TelemetryError::BadQuintet(quintet))?;
        value = (value << 4) | u16::from(nibble);
    }
    let check = (value ^ (value >> 4) ^ (value >> 8) ^ (value >> 12)) & 0xF;
    if check != 0xF {
        return Err(TelemetryError::BadChecksum(value));
    }
    let data = value >> 4;
    let exponent = u32::from(data >> 9);
    let mantissa = u32::from(data & 0x1FF);
    Ok(mantissa << exponent)
}

/// Mechanical rotor speed [rad/s] of an electrical period [µs] on a motor with `pole_pairs`
/// (module docs). A stopped motor's period, a zero period and zero pole pairs give 0.
pub fn rotor_speed_radps(period_us: u32, pole_pairs: u8) -> f32 {
    if period_us == 0 || period_us >= STOPPED_PERIOD_US || pole_pairs == 0 {
        return 0.0;
    }
    TAU * 1.0e6 / (period_us as f32 * f32::from(pole_pairs))
}

/// The electrical RPM of a period [µs]: 60·10⁶ / period (0 for a zero period).
pub fn erpm(period_us: u32) -> u32 {
    60_000_000u32.checked_div(period_us).unwrap_or(0)
}

/// The 21 line bits from the times of the line's edges [timer ticks], the first being the start
/// bit's edge, with `bit_ticks` ticks per telemetry bit. Each gap between edges is a run of
/// `round(gap / bit_ticks)` equal bits; the bits after the last edge repeat its level up to
/// [`LINE_BITS`]. The start bit reads 1.
pub fn raw_from_edges(edges_ticks: &[u32], bit_ticks: u32) -> Result<u32, TelemetryError> {
    if edges_ticks.is_empty() || bit_ticks == 0 {
        return Err(TelemetryError::BadTiming);
    }
    let mut raw: u32 = 0;
    let mut bits: u32 = 0;
    let mut level: u32 = 1;
    for pair in edges_ticks.windows(2) {
        let gap = pair[1].wrapping_sub(pair[0]);
        let run = (gap + bit_ticks / 2) / bit_ticks;
        if run == 0 || bits + run > LINE_BITS {
            return Err(TelemetryError::BadTiming);
        }
        for _ in 0..run {
            raw = (raw << 1) | level;
        }
        bits += run;
        level ^= 1;
    }
    for _ in bits..LINE_BITS {
        raw = (raw << 1) | level;
    }
    Ok(raw)
}

/// Most edges a reply can have: one per line bit, and the return to idle.
pub const MAX_EDGES: usize = LINE_BITS as usize + 1;

/// The edges of one reply found in port samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Edges {
    /// Edge times [ticks], the first being the start bit's falling edge.
    pub ticks: [u32; MAX_EDGES],
    /// How many of `ticks` are edges.
    pub count: usize,
}

impl Edges {
    /// The edge times found.
    pub fn as_slice(&self) -> &[u32] {
        &self.ticks[..self.count]
    }
}

/// The edges of the line `pin_mask` selects in `samples` of a GPIO input register, taken every
/// `ticks_per_sample`: from the first high → low change (the start bit; the line rests high)
/// on, every change of level, in ticks since the first sample. A line that never falls, or one
/// with more than [`MAX_EDGES`] edges, is [`TelemetryError::BadTiming`].
pub fn edges_from_samples(
    samples: &[u32],
    pin_mask: u32,
    ticks_per_sample: u32,
) -> Result<Edges, TelemetryError> {
    let high = |s: &u32| s & pin_mask != 0;
    let start =
        samples.windows(2).position(|w| high(&w[0]) && !high(&w[1])).ok_or(TelemetryError::BadTiming)? + 1;
    let mut edges = Edges { ticks: [0; MAX_EDGES], count: 0 };
    let mut level = false;
    for (i, sample) in samples.iter().enumerate().skip(start) {
        if i == start || high(sample) != level {
            level = high(sample);
            let slot = edges.ticks.get_mut(edges.count).ok_or(TelemetryError::BadTiming)?;
            *slot = (i as u32).saturating_mul(ticks_per_sample);
            edges.count += 1;
        }
    }
    Ok(edges)
}

#[cfg(test)]
mod tests {
    use super::*;

    // Hand computed: period 1000 µs = 250 << 2, so data = 2 << 9 | 250 = 0x4FA; the checksum nibble
    // makes the four nibbles XOR to F: ¬(4 ⊕ F ⊕ A) & F = E → 0x4FAE. GCR of 4, F, A, E is
    // 1D 0F 0A 0E → g = 0xEBD4E, and the line bits r with r20 = 1 and r ⊕ r>>1 = g are
    // 1 0100 1101 0110 0111 0100 = 0x14D674.
    const RAW_1000_US: u32 = 0x14D674;

    #[test]
    fn a_hand_encoded_reply_decodes_to_its_period() {
        assert_eq!(decode_period_us(RAW_1000_US), Ok(1000));
        assert_eq!(erpm(1000), 60_000);
        // 7 pole pairs (a 14-pole motor): 60 000 eRPM = 8571.4 rpm = 897.6 rad/s.
        let w = rotor_speed_radps(1000, 7);
        assert!((w - 897.6).abs() < 0.1, "{w}");
    }

    #[test]
    fn a_flipped_line_bit_is_caught() {
        for bit in 0..20 {
            let corrupted = RAW_1000_US ^ (1 << bit);
            assert!(decode_period_us(corrupted).is_err(), "bit {bit} flip accepted");
        }
    }

    #[test]
    fn the_checksum_is_checked_after_gcr() {
        // 0x4FAF: nibbles valid GCR, checksum one off. GCR of F is 0F: g = 0xEBD4F.
        // r from g with r20 = 1: flip of the last GCR bit flips r0 only.
        let raw = RAW_1000_US ^ 1;
        assert_eq!(decode_period_us(raw), Err(TelemetryError::BadChecksum(0x4FAF)));
    }

    #[test]
    fn a_stopped_motor_reads_zero_speed() {
        assert_eq!(STOPPED_PERIOD_US, 65_408);
        assert_eq!(rotor_speed_radps(STOPPED_PERIOD_US, 7), 0.0);
        assert_eq!(rotor_speed_radps(1000, 0), 0.0);
        assert_eq!(erpm(0), 0);
    }

    #[test]
    fn the_gcr_table_is_a_bijection_onto_the_nibbles() {
        let mut seen = [false; 16];
        for n in GCR_TO_NIBBLE.iter().flatten() {
            assert!(!seen[usize::from(*n)]);
            seen[usize::from(*n)] = true;
        }
        assert!(seen.iter().all(|s| *s));
    }

    #[test]
    fn edges_of_the_hand_reply_rebuild_its_line_bits_despite_jitter() {
        // Runs of r = 1 0 1 00 11 0 1 0 11 00 111 0 1 00 at 10 ticks a bit.
        let edges = [0, 10, 20, 30, 50, 70, 80, 90, 100, 120, 140, 170, 180, 190];
        assert_eq!(raw_from_edges(&edges, 10), Ok(RAW_1000_US));
        let jittered = [3, 11, 19, 32, 52, 68, 81, 89, 102, 121, 138, 172, 179, 191];
        assert_eq!(raw_from_edges(&jittered, 10), Ok(RAW_1000_US));
        // The same at the real rate: 240 MHz / 750 kHz = 320 ticks a bit, counter wrapping.
        let start = u32::MAX - 1000;
        let real: [u32; 14] = edges.map(|e| start.wrapping_add(e * 32));
        assert_eq!(raw_from_edges(&real, 320), Ok(RAW_1000_US));
    }

    /// Port samples of the hand reply on pin 1, idle high, `per_bit` samples a line bit (exact
    /// fractions allowed): a line bit of `r` reads low when it is 1.
    fn port_samples(per_bit: f64) -> Vec<u32> {
        let mut s = vec![0b10u32; 10];
        let n = (21.0 * per_bit) as usize;
        for k in 0..n {
            let bit = 20 - (k as f64 / per_bit) as u32;
            let low = (RAW_1000_US >> bit) & 1 == 1;
            s.push(if low { 0b01 } else { 0b11 });
        }
        s.extend([0b10u32; 10]);
        s
    }

    #[test]
    fn sampled_port_words_decode_to_the_hand_reply() {
        // 3 samples a bit: the ticks of one sample are a third of a bit's.
        let edges = edges_from_samples(&port_samples(3.0), 0b10, 1000).expect("a reply");
        assert_eq!(edges.as_slice()[0], 10_000);
        let raw = raw_from_edges(edges.as_slice(), 3000).expect("timing");
        assert_eq!(decode_period_us(raw), Ok(1000));
        // A sample clock 0.3 % slow (2.99 samples a bit) still decodes.
        let edges = edges_from_samples(&port_samples(2.99), 0b10, 1000).expect("a reply");
        assert_eq!(raw_from_edges(edges.as_slice(), 2990).and_then(decode_period_us), Ok(1000));
        // A line that never falls from high holds no reply.
        assert_eq!(edges_from_samples(&[0b01; 40], 0b10, 1000), Err(TelemetryError::BadTiming));
    }

    #[test]
    fn bad_timing_is_refused() {
        assert_eq!(raw_from_edges(&[], 10), Err(TelemetryError::BadTiming));
        assert_eq!(raw_from_edges(&[0, 300], 10), Err(TelemetryError::BadTiming));
        assert_eq!(raw_from_edges(&[0, 2, 20], 10), Err(TelemetryError::BadTiming));
    }
}
