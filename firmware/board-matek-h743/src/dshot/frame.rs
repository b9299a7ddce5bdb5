//! The DShot throttle frame and its bit timing.
//!
//! A frame is 16 bits sent most significant first:
//!
//! ```text
//! v v v v v v v v v v v t c c c c
//! └──── value (11 bits) ───┘ │ └ CRC ┘
//!                 telemetry request
//! ```
//!
//! `value` 0 stops the motor, 1 … 47 are ESC commands, 48 … 2047 is throttle (2000 steps). With
//! `d = value << 1 | t` (12 bits) the checksum is the XOR of its three nibbles,
//! `crc = (d ⊕ d>>4 ⊕ d>>8) & 0xF`; bidirectional DShot sends the line inverted (idle high) and the
//! checksum complemented, `crc = ¬(d ⊕ d>>4 ⊕ d>>8) & 0xF`, which is how the ESC knows to reply.
//!
//! DShot600's bit lasts 1/600 kHz = 1.667 µs; a `1` is high for 3/4 of it, a `0` for 3/8. A timer
//! counting `period_ticks` per bit therefore compares at `period · 3/4` or `period · 3/8`;
//! [`duty_cycles`] turns a frame into those compare values, followed by zeros so the line rests
//! between frames.

/// Lowest throttle value (0 % throttle, motor spinning at the ESC's idle).
pub const THROTTLE_MIN: u16 = 48;

/// Highest throttle value (100 %).
pub const THROTTLE_MAX: u16 = 2047;

/// The motor-stop value: what a disarmed output sends.
pub const MOTOR_STOP: u16 = 0;

/// DShot600 bit rate [bit/s].
pub const DSHOT600_BIT_RATE_HZ: u32 = 600_000;

/// Bits of one frame.
pub const FRAME_BITS: usize = 16;

/// Idle bit slots sent after each frame (line at rest), so the timer ends on a zero compare.
pub const RESET_SLOTS: usize = 2;

/// Duty-cycle slots per frame: the bits and the rest after them.
pub const SLOTS: usize = FRAME_BITS + RESET_SLOTS;

/// Which checksum and line polarity a frame uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Polarity {
    /// Plain DShot: line idle low, checksum as is. No telemetry on the wire.
    Normal,
    /// Bidirectional DShot: line idle high, checksum complemented; the ESC answers with eRPM.
    Inverted,
}

/// Why a throttle value cannot be framed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameError {
    /// Above 11 bits: the value that was given.
    ValueTooLarge(u16),
}

/// The 4-bit checksum of the 12 data bits `d` (module docs).
pub const fn crc(data12: u16, polarity: Polarity) -> u16 {
    let x = (data12 ^ (data12 >> 4) ^ (data12 >> 8)) & 0xF;
    match polarity {
        Polarity::Normal => x,
        Polarity::Inverted => !x & 0xF,
    }
}

/// The 16-bit frame of `value` (0 … 2047) with the telemetry bit `telemetry`.
pub fn encode(value: u16, telemetry: bool, polarity: Polarity) -> Result<u16, FrameError> {
    if value > THROTTLE_MAX {
        return Err(FrameError::ValueTooLarge(value));
    }
    let data = (value << 1) | u16::from(telemetry);
    Ok((data << 4) | crc(data, polarity))
}

/// The DShot value for a rotor command: [`MOTOR_STOP`] when disarmed, otherwise the normalised
/// throttle `t ∈ [0, 1]` mapped linearly onto [`THROTTLE_MIN`] … [`THROTTLE_MAX`]. Out-of-range and
/// NaN throttles are clamped (NaN to the minimum), so a bad command can never become an ESC command
/// value (1 … 47).
pub fn throttle_value(throttle: f32, armed: bool) -> u16 {
    if !armed {
        return MOTOR_STOP;
    }
    let t = if throttle.is_nan() { 0.0 } else { throttle.clamp(0.0, 1.0) };
    let span = f32::from(THROTTLE_MAX - THROTTLE_MIN);
    // `t · span` is in [0, 1999]; the cast rounds to nearest by adding ½ first.
    THROTTLE_MIN + (t * span + 0.5) as u16
}

/// The timer compare values that send `frame` (most significant bit first), then [`RESET_SLOTS`]
/// zeros. `period_ticks` is the timer's count per bit (its auto-reload + 1).
pub fn duty_cycles(frame: u16, period_ticks: u16) -> [u16; SLOTS] {
    let one = (u32::from(period_ticks) * 3 / 4) as u16;
    let zero = (u32::from(period_ticks) * 3 / 8) as u16;
    let mut slots = [0u16; SLOTS];
    for (i, slot) in slots.iter_mut().take(FRAME_BITS).enumerate() {
        let bit = (frame >> (FRAME_BITS - 1 - i)) & 1;
        *slot = if bit == 1 { one } else { zero };
    }
    slots
}

/// Timer counts per DShot600 bit for a timer clocked at `timer_clock_hz`, rounded to nearest.
pub const fn dshot600_period_ticks(timer_clock_hz: u32) -> u32 {
    (timer_clock_hz + DSHOT600_BIT_RATE_HZ / 2) / DSHOT600_BIT_RATE_HZ
}

#[cfg(test)]
mod tests {
    use super::*;

    // Hand computed from the module's definition. 1046 << 1 = 0x82C; nibbles 8 ⊕ 2 ⊕ C = 6.
    #[test]
    fn frames_of_a_throttle_value_match_the_hand_computed_checksum() {
        assert_eq!(encode(1046, false, Polarity::Normal), Ok(0x82C6));
        assert_eq!(encode(1046, false, Polarity::Inverted), Ok(0x82C9));
        // With the telemetry bit, d = 0x82D: 8 ⊕ 2 ⊕ D = 7.
        assert_eq!(encode(1046, true, Polarity::Normal), Ok(0x82D7));
        assert_eq!(encode(1046, true, Polarity::Inverted), Ok(0x82D8));
    }

    #[test]
    fn the_extremes_frame_and_a_twelve_bit_value_is_refused() {
        // 0 → d = 0, crc 0 (inverted F).
        assert_eq!(encode(0, false, Polarity::Normal), Ok(0x0000));
        assert_eq!(encode(0, false, Polarity::Inverted), Ok(0x000F));
        // 2047 → d = 0xFFE: F ⊕ F ⊕ E = E.
        assert_eq!(encode(2047, false, Polarity::Normal), Ok(0xFFEE));
        assert_eq!(encode(2048, false, Polarity::Normal), Err(FrameError::ValueTooLarge(2048)));
    }

    #[test]
    fn the_receiver_check_accepts_every_encoded_frame() {
        // An ESC checks the frame by recomputing the CRC over the top 12 bits.
        for value in (0..=THROTTLE_MAX).step_by(7) {
            for polarity in [Polarity::Normal, Polarity::Inverted] {
                let f = encode(value, value % 2 == 0, polarity).expect("11-bit value");
                assert_eq!(f & 0xF, crc(f >> 4, polarity));
                assert_eq!(f >> 5, value);
            }
        }
    }

    #[test]
    fn throttle_maps_onto_the_dshot_range_and_disarmed_stops() {
        assert_eq!(throttle_value(0.0, true), THROTTLE_MIN);
        assert_eq!(throttle_value(1.0, true), THROTTLE_MAX);
        assert_eq!(throttle_value(0.5, true), 48 + 1000);
        assert_eq!(throttle_value(2.0, true), THROTTLE_MAX);
        assert_eq!(throttle_value(-1.0, true), THROTTLE_MIN);
        assert_eq!(throttle_value(f32::NAN, true), THROTTLE_MIN);
        assert_eq!(throttle_value(1.0, false), MOTOR_STOP);
    }

    #[test]
    fn duty_cycles_send_the_bits_most_significant_first_then_rest() {
        // 240 MHz timer clock: 400 ticks per bit, 300 for a one, 150 for a zero.
        let period = dshot600_period_ticks(240_000_000) as u16;
        assert_eq!(period, 400);
        let d = duty_cycles(0x82C6, period);
        let expected_bits = [1, 0, 0, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 1, 1, 0];
        for (slot, bit) in d.iter().zip(expected_bits) {
            assert_eq!(*slot, if bit == 1 { 300 } else { 150 });
        }
        assert_eq!(&d[FRAME_BITS..], &[0; RESET_SLOTS]);
    }
}
