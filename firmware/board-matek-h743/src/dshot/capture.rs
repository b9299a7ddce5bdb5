//! Receiving the eRPM replies by sampling the motor pads' GPIO ports: the timing plan, the pin
//! map, and the sampled port words turned into one reply per motor.
//!
//! After each frame the pads are inputs and a timer-paced DMA stream per port copies the port's
//! input register (`IDR`, one 32-bit word a sample) into a buffer of [`SAMPLES`] words: GPIOB for
//! S1/S2 (PB0, PB1), GPIOA for S3/S4 (PA0, PA1). Every motor's reply is then found in its port's
//! buffer by its pin's bit ([`MOTOR_PINS`]), with [`erpm::edges_from_samples`] and
//! [`erpm::raw_from_edges`], and decoded to its electrical period ([`erpm::decode_period_us`]).
//!
//! ## Timing plan
//!
//! With the telemetry bit rate `f_t = 5/4 · f_dshot` (750 kHz for DShot600) and `n` samples a bit
//! ([`SAMPLES_PER_BIT`] = 4), the sample rate is `f_s = n · f_t` (3 MHz). A timer clocked at
//! `f_clk` paces it every `s = round(f_clk / f_s)` ticks and one telemetry bit lasts
//! `b = round(f_clk / f_t)` ticks (240 MHz: `s` = 80, `b` = 320, exactly 4 samples a bit). Sample
//! `i` is taken at `i · s` ticks, so the decoder measures the reply's edges in the timer's own
//! ticks and a rounded `s` only changes how many samples fall in a bit, never the bit length.
//!
//! Sampling starts as soon as the frame's DMA burst is done (start delay 0: the line is then at
//! rest, high), so the ESC's turnaround (about 30 µs) lies inside the window. The window is
//! `T = T_start + (21 + tail) / f_t` with the latest accepted reply start `T_start` =
//! [`REPLY_START_LATEST_US`] (45 µs) and [`TAIL_BITS`] (2) bits of rest after the reply:
//! 45 + 23 / 0.75 MHz = 75.7 → [`WINDOW_US`] = 76 µs, [`SAMPLES`] = `T · f_s` = 228 words a port.
//!
//! ## Outcomes
//!
//! A motor's line that never falls from high within the window sent no reply
//! ([`Reply::Missing`]); one that falls but does not decode (bad timing, no GCR code, bad
//! checksum) is [`Reply::Corrupt`]. The flight stack gets speeds only when all four motors
//! replied ([`rotor_speeds_radps`]); otherwise the stack's rotor-speed source falls back to its
//! motor model once the last feedback is stale.

use super::erpm::{self, LINE_BITS, TelemetryError};
use super::frame::DSHOT600_BIT_RATE_HZ;

/// The motors with telemetry (pads S1 … S4).
pub const MOTORS: usize = 4;

/// Pole pairs of the motors (a 12N14P motor, the common 5-inch and smaller ones, has 14 magnet
/// poles = 7 pairs). eRPM / pole pairs = mechanical rpm: set it to your motors' before flight.
pub const MOTOR_POLE_PAIRS: u8 = 7;

/// The telemetry bit rate of DShot600 [bit/s]: 5/4 of the frame's.
pub const TELEMETRY_BIT_RATE_HZ: u32 = DSHOT600_BIT_RATE_HZ / 4 * 5;

/// Samples per telemetry bit.
pub const SAMPLES_PER_BIT: u32 = 4;

/// The sample rate [Hz] (module docs).
pub const SAMPLE_RATE_HZ: u32 = TELEMETRY_BIT_RATE_HZ * SAMPLES_PER_BIT;

/// The latest reply start after sampling begins that the window still holds whole [µs].
pub const REPLY_START_LATEST_US: u32 = 45;

/// Bits of rest sampled after a reply that started at [`REPLY_START_LATEST_US`].
pub const TAIL_BITS: u32 = 2;

/// The sampling window [µs], rounded up (module docs).
pub const WINDOW_US: u32 =
    REPLY_START_LATEST_US + ((LINE_BITS + TAIL_BITS) * 1_000_000).div_ceil(TELEMETRY_BIT_RATE_HZ);

/// Port words sampled per port and reply (module docs).
pub const SAMPLES: usize = (WINDOW_US as u64 * SAMPLE_RATE_HZ as u64 / 1_000_000) as usize;

/// Fewest samples a telemetry bit may get: below it an edge's sampling error (up to one sample)
/// comes close to half a bit.
pub const MIN_SAMPLES_PER_BIT: u32 = 3;

/// Why a timer clock gives no usable plan.
///
/// (No clock is too fast: a `u32` clock gives at most 4.3 GHz / 3 MHz = 1432 ticks a sample,
/// well within the 16-bit pacing timer.)
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanError {
    /// Fewer than [`MIN_SAMPLES_PER_BIT`] whole sample periods fit a bit: the clock [Hz].
    ClockTooSlow(u32),
    /// The two ports' pacing timers run on different clocks: both [Hz].
    UnequalClocks(u32, u32),
}

/// When to sample, in ticks of the pacing timer (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CapturePlan {
    /// Timer ticks between two samples, `s` (the timer's auto-reload + 1).
    pub sample_ticks: u32,
    /// Timer ticks of one telemetry bit, `b`.
    pub bit_ticks: u32,
    /// Samples taken per port, [`SAMPLES`].
    pub samples: usize,
}

impl CapturePlan {
    /// The plan for DShot600 replies sampled by a timer clocked at `timer_clock_hz`.
    pub const fn dshot600(timer_clock_hz: u32) -> Result<Self, PlanError> {
        let clock = timer_clock_hz as u64;
        // Both quotients are below 2³² / 750 000, so the casts are exact.
        let sample_ticks = ((clock + SAMPLE_RATE_HZ as u64 / 2) / SAMPLE_RATE_HZ as u64) as u32;
        let bit_ticks = ((clock + TELEMETRY_BIT_RATE_HZ as u64 / 2) / TELEMETRY_BIT_RATE_HZ as u64) as u32;
        if sample_ticks == 0 || bit_ticks < MIN_SAMPLES_PER_BIT * sample_ticks {
            return Err(PlanError::ClockTooSlow(timer_clock_hz));
        }
        Ok(Self { sample_ticks, bit_ticks, samples: SAMPLES })
    }

    /// The window these samples span [µs] at `timer_clock_hz`.
    pub fn window_us(&self, timer_clock_hz: u32) -> f64 {
        self.samples as f64 * f64::from(self.sample_ticks) * 1.0e6 / f64::from(timer_clock_hz)
    }
}

/// A GPIO port with motor pads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Port {
    /// GPIOA (S3, S4).
    A,
    /// GPIOB (S1, S2).
    B,
}

/// Where a motor's line is read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MotorPin {
    /// The port.
    pub port: Port,
    /// The pin number in the port (0 … 15).
    pub pin: u8,
}

impl MotorPin {
    /// The pin's bit in the port's input register.
    pub const fn mask(self) -> u32 {
        1 << self.pin
    }
}

/// Motor `i`'s pad (`docs/board.md`): S1 PB0, S2 PB1, S3 PA0, S4 PA1.
pub const MOTOR_PINS: [MotorPin; MOTORS] = [
    MotorPin { port: Port::B, pin: 0 },
    MotorPin { port: Port::B, pin: 1 },
    MotorPin { port: Port::A, pin: 0 },
    MotorPin { port: Port::A, pin: 1 },
];

/// One motor's answer to one frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reply {
    /// A reply that decoded: the electrical period [µs].
    Period(u32),
    /// The line fell but the reply did not decode.
    Corrupt(TelemetryError),
    /// The line never fell from high: no reply.
    Missing,
}

/// The reply on the line `pin_mask` selects in `samples` of its port (module docs).
pub fn reply_from_samples(samples: &[u32], pin_mask: u32, plan: &CapturePlan) -> Reply {
    let high = |s: u32| s & pin_mask != 0;
    if !samples.windows(2).any(|w| high(w[0]) && !high(w[1])) {
        return Reply::Missing;
    }
    let decoded = erpm::edges_from_samples(samples, pin_mask, plan.sample_ticks)
        .and_then(|edges| erpm::raw_from_edges(edges.as_slice(), plan.bit_ticks))
        .and_then(erpm::decode_period_us);
    match decoded {
        Ok(period_us) => Reply::Period(period_us),
        Err(e) => Reply::Corrupt(e),
    }
}

/// Every motor's reply from the two ports' samples (each buffer only as far as its DMA stream
/// filled it).
pub fn replies(port_a: &[u32], port_b: &[u32], plan: &CapturePlan) -> [Reply; MOTORS] {
    MOTOR_PINS.map(|m| {
        let samples = match m.port {
            Port::A => port_a,
            Port::B => port_b,
        };
        reply_from_samples(samples, m.mask(), plan)
    })
}

/// The mechanical rotor speeds [rad/s] of a frame's replies on motors with `pole_pairs`, when
/// every motor replied; [`None`] when any reply is missing or corrupt.
pub fn rotor_speeds_radps(replies: &[Reply; MOTORS], pole_pairs: u8) -> Option<[f32; MOTORS]> {
    let mut speeds = [0.0; MOTORS];
    for (w, reply) in speeds.iter_mut().zip(replies) {
        match reply {
            Reply::Period(period_us) => *w = erpm::rotor_speed_radps(*period_us, pole_pairs),
            Reply::Corrupt(_) | Reply::Missing => return None,
        }
    }
    Some(speeds)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The timer clock of TIM6/TIM7 on the board (APB1 timers, `clocks.rs`) [Hz].
    const BOARD_TIMER_CLOCK_HZ: u32 = 240_000_000;

    // Hand-encoded replies (the derivation of erpm.rs's tests): the period m << e, the 12 data
    // bits e << 9 | m, the checksum nibble making the four nibbles XOR to F, GCR per nibble, and
    // the line bits r with r20 = 1 and r ⊕ r>>1 = g.
    //
    // 1000 µs = 250 << 2: 0x4FAE → GCR 1D 0F 0A 0E = 0xEBD4E → r = 0x14D674.
    const RAW_1000_US: u32 = 0x14D674;
    // 800 µs = 200 << 2: data 0x4C8, 4 ⊕ C ⊕ 8 = 0 → check F: 0x4C8F → GCR 1D 1E 1A 0F = 0xEFB4F
    // → r = 1 0100 1010 1101 1000 1010 = 0x14AD8A.
    const RAW_800_US: u32 = 0x14AD8A;
    // 1500 µs = 375 << 2: data 0x577, 5 ⊕ 7 ⊕ 7 = 5 → check A: 0x577A → GCR 15 17 17 0A = 0xADEEA
    // → r = 1 0011 0110 1011 0100 1100 = 0x136B4C.
    const RAW_1500_US: u32 = 0x136B4C;
    // 65 408 µs (stopped) = 511 << 7: data 0xFFF, F ⊕ F ⊕ F = F → check 0: 0xFFF0 → GCR 0F 0F 0F 19
    // = 0x7BDF9 → r = 1 1010 1101 0110 1010 1110 = 0x1AD6AE.
    const RAW_STOPPED: u32 = 0x1AD6AE;

    fn plan() -> CapturePlan {
        CapturePlan::dshot600(BOARD_TIMER_CLOCK_HZ).expect("the board's clock has a plan")
    }

    #[test]
    fn the_board_clock_samples_four_times_a_bit_over_a_76_us_window() {
        let p = plan();
        assert_eq!(TELEMETRY_BIT_RATE_HZ, 750_000);
        assert_eq!(SAMPLE_RATE_HZ, 3_000_000);
        assert_eq!(p.sample_ticks, 80);
        assert_eq!(p.bit_ticks, 320);
        assert_eq!(WINDOW_US, 76);
        assert_eq!(p.samples, 228);
        assert!((p.window_us(BOARD_TIMER_CLOCK_HZ) - 76.0).abs() < 1e-9);
        // The window holds the latest accepted reply whole, with its tail of rest.
        let reply_us = f64::from(LINE_BITS + TAIL_BITS) * 1e6 / f64::from(TELEMETRY_BIT_RATE_HZ);
        assert!(p.window_us(BOARD_TIMER_CLOCK_HZ) >= f64::from(REPLY_START_LATEST_US) + reply_us);
    }

    #[test]
    fn a_clock_that_does_not_divide_evenly_keeps_the_bit_in_its_own_ticks() {
        // 200 MHz: 66.67 → 67 ticks a sample (2.985 MHz), 266.67 → 267 ticks a bit.
        let p = CapturePlan::dshot600(200_000_000).expect("plan");
        assert_eq!((p.sample_ticks, p.bit_ticks), (67, 267));
        assert!((p.window_us(200_000_000) - 228.0 * 67.0 / 200.0).abs() < 1e-9);
    }

    #[test]
    fn clocks_without_a_plan_are_refused_with_the_clock() {
        // 2 MHz: 1 tick a sample, 3 a bit: the limit. 1.5 MHz: 1 and 2. 1 MHz: no whole tick.
        assert!(CapturePlan::dshot600(2_000_000).is_ok());
        assert_eq!(CapturePlan::dshot600(1_500_000), Err(PlanError::ClockTooSlow(1_500_000)));
        assert_eq!(CapturePlan::dshot600(1_000_000), Err(PlanError::ClockTooSlow(1_000_000)));
        assert_eq!(CapturePlan::dshot600(0), Err(PlanError::ClockTooSlow(0)));
        // The fastest clock still has a plan that fits the 16-bit timer.
        let fastest = CapturePlan::dshot600(u32::MAX).expect("plan");
        assert!(fastest.sample_ticks <= 1 << 16);
    }

    /// The board's two ports over one window: each motor's line idle high (its pull-up) with its
    /// reply `raw` (a line bit of 1 reads low) starting at `start_us[i]` after the first sample, at
    /// the ESC's bit rate scaled by `rate[i]` (its clock error). `None` leaves the line high. Other
    /// pins toggle every sample, as the SPI, UART and I2C lines of the same ports might.
    fn ports(
        raw: [Option<u32>; MOTORS],
        start_us: [f64; MOTORS],
        rate: [f64; MOTORS],
    ) -> (Vec<u32>, Vec<u32>) {
        let p = plan();
        let mut a = vec![0u32; p.samples];
        let mut b = vec![0u32; p.samples];
        for i in 0..p.samples {
            let noise = if i % 2 == 0 { 0xA5A4 } else { 0x5A58 };
            a[i] = noise;
            b[i] = noise;
            let t_us = i as f64 * f64::from(p.sample_ticks) / 240.0;
            for (m, pin) in MOTOR_PINS.iter().enumerate() {
                let bit_us = 1e6 / (f64::from(TELEMETRY_BIT_RATE_HZ) * rate[m]);
                let k = ((t_us - start_us[m]) / bit_us).floor();
                let low = match raw[m] {
                    Some(r) if (0.0..21.0).contains(&k) => (r >> (20 - k as u32)) & 1 == 1,
                    _ => false,
                };
                let word = match pin.port {
                    Port::A => &mut a[i],
                    Port::B => &mut b[i],
                };
                if !low {
                    *word |= pin.mask();
                }
            }
        }
        (a, b)
    }

    fn speed_radps(period_us: f64) -> f32 {
        (core::f64::consts::TAU * 1e6 / (period_us * f64::from(MOTOR_POLE_PAIRS))) as f32
    }

    #[test]
    fn a_whole_capture_decodes_each_motor_to_its_speed() {
        let raw = [Some(RAW_1000_US), Some(RAW_800_US), Some(RAW_1500_US), Some(RAW_STOPPED)];
        // Replies at different turnarounds (the latest accepted one too) and ESC clocks ±2 %.
        let (a, b) = ports(raw, [30.0, 26.3, 45.0, 33.7], [1.0, 1.02, 0.98, 1.0]);
        let r = replies(&a, &b, &plan());
        assert_eq!(r, [Reply::Period(1000), Reply::Period(800), Reply::Period(1500), Reply::Period(65_408)]);
        let w = rotor_speeds_radps(&r, MOTOR_POLE_PAIRS).expect("all replied");
        // 7 pole pairs: 1000 µs → 897.6 rad/s (as in erpm.rs), 800 µs → 1122.0, 1500 µs → 598.4.
        assert!((w[0] - 897.6).abs() < 0.1, "{w:?}");
        for (got, period) in w.iter().zip([1000.0, 800.0, 1500.0]) {
            assert!((got - speed_radps(period)).abs() < 1e-3, "{w:?}");
        }
        assert_eq!(w[3], 0.0, "a stopped motor");
    }

    #[test]
    fn ports_are_not_mixed_up() {
        // Only S3 (PA0) answers: its reply must not show on S1 (PB0), the same bit of the other port.
        let raw = [None, None, Some(RAW_800_US), None];
        let (a, b) = ports(raw, [30.0; MOTORS], [1.0; MOTORS]);
        let r = replies(&a, &b, &plan());
        assert_eq!(r, [Reply::Missing, Reply::Missing, Reply::Period(800), Reply::Missing]);
        // Swapping the buffers moves it to S1.
        let r = replies(&b, &a, &plan());
        assert_eq!(r[0], Reply::Period(800));
        assert_eq!(r[2], Reply::Missing);
    }

    #[test]
    fn a_missing_and_a_corrupt_reply_are_told_apart_and_withhold_the_speeds() {
        let raw = [Some(RAW_1000_US), None, Some(RAW_1500_US ^ (1 << 7)), Some(RAW_800_US)];
        let (a, b) = ports(raw, [30.0; MOTORS], [1.0; MOTORS]);
        let r = replies(&a, &b, &plan());
        assert_eq!(r[0], Reply::Period(1000));
        assert_eq!(r[1], Reply::Missing);
        assert!(matches!(r[2], Reply::Corrupt(_)), "{:?}", r[2]);
        assert_eq!(r[3], Reply::Period(800));
        assert_eq!(rotor_speeds_radps(&r, MOTOR_POLE_PAIRS), None);
        // Counted per motor, as the receiver counts every frame.
        let mut counters = crate::dshot::reply_counters::ReplyCounters::default();
        counters.record(&r);
        let (a, b) = ports([Some(RAW_1000_US); MOTORS], [30.0; MOTORS], [1.0; MOTORS]);
        counters.record(&replies(&a, &b, &plan()));
        assert_eq!(counters.good, [2, 1, 1, 2]);
        assert_eq!(counters.missing, [0, 1, 0, 0]);
        assert_eq!(counters.corrupt, [0, 0, 1, 0]);
    }

    #[test]
    fn a_reply_cut_by_the_window_or_by_a_short_transfer_is_not_taken_for_a_good_one() {
        // Starting 60 µs in, the reply runs past the window's end (76 µs).
        let raw = [Some(RAW_1000_US); MOTORS];
        let (a, b) = ports(raw, [60.0, 30.0, 30.0, 30.0], [1.0; MOTORS]);
        let r = replies(&a, &b, &plan());
        assert!(matches!(r[0], Reply::Corrupt(_)), "{:?}", r[0]);
        assert_eq!(r[1], Reply::Period(1000));
        // A DMA stream stopped early (40 µs = 120 samples of port A): S3 and S4 cut short.
        let r = replies(&a[..120], &b, &plan());
        assert!(matches!(r[2], Reply::Corrupt(_)) && matches!(r[3], Reply::Corrupt(_)), "{r:?}");
        // An empty buffer (no sample taken) holds no reply.
        assert_eq!(replies(&[], &[], &plan()), [Reply::Missing; MOTORS]);
    }

    #[test]
    fn a_line_held_low_is_missing() {
        // An ESC that holds the line low (or a short to ground) never falls from high.
        let low = vec![0u32; SAMPLES];
        assert_eq!(reply_from_samples(&low, 1, &plan()), Reply::Missing);
    }
}
