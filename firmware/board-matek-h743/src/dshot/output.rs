//! The motor outputs: four bidirectional DShot600 lines driven by timers and DMA.
//!
//! Motor pads S1 … S4 of the MATEK H743 (`docs/board.md`): S1 PB0 = TIM3 CH3, S2 PB1 = TIM3 CH4,
//! S3 PA0 = TIM5 CH1, S4 PA1 = TIM5 CH2. Each timer counts at 240 MHz with a 600 kHz update
//! (400 ticks a bit); on every update event a DMA stream bursts the next bit's compare values
//! into the timer's two channels, so one frame is 18 updates ([`frame::SLOTS`]) and both timers
//! send in parallel (≈ 30 µs for the four motors).
//!
//! The channels are active low: the line rests high and each bit is a low pulse of 3/4 or 3/8 of
//! the bit, which is DShot's inverted (bidirectional) form; the frames carry the inverted CRC
//! ([`Polarity::Inverted`]), so the ESCs answer with eRPM.
//!
//! After every frame [`DshotOutput::write`] listens for those answers ([`super::input`]: the pads
//! become inputs, their ports are sampled, the pads go back to the timers) and keeps the speeds
//! for [`DshotOutput::feed_rotor_feedback`] and the counts for [`DshotOutput::reply_counters`].

use crate::dshot::frame::{self, Polarity};
use crate::dshot::input::{CaptureIrqs, ErpmInput};
use crate::dshot::reply_counters::ReplyCounters;
use cyb_core::scheduler::FlightStack;
use cyb_core::types::RotorCommands;
use embassy_stm32::Peri;
use embassy_stm32::peripherals::{DMA1_CH0, DMA1_CH1, TIM3, TIM5};
use embassy_stm32::time::Hertz;
use embassy_stm32::timer::Channel;
use embassy_stm32::timer::low_level::{CountingMode, OutputPolarity};
use embassy_stm32::timer::simple_pwm::SimplePwm;

/// The motors driven (pads S1 … S4).
pub use crate::dshot::capture::MOTORS;

/// The two timers, their DMA streams and the interrupt bindings of those streams.
pub struct DshotOutput<'d, I> {
    tim3: SimplePwm<'d, TIM3>,
    tim5: SimplePwm<'d, TIM5>,
    dma3: Peri<'d, DMA1_CH0>,
    dma5: Peri<'d, DMA1_CH1>,
    irqs: I,
    period_ticks: u16,
    input: ErpmInput<'d>,
}

impl<'d, I> DshotOutput<'d, I>
where
    I: embassy_stm32::interrupt::typelevel::Binding<
            embassy_stm32::interrupt::typelevel::DMA1_STREAM0,
            embassy_stm32::dma::InterruptHandler<DMA1_CH0>,
        > + embassy_stm32::interrupt::typelevel::Binding<
            embassy_stm32::interrupt::typelevel::DMA1_STREAM1,
            embassy_stm32::dma::InterruptHandler<DMA1_CH1>,
        > + CaptureIrqs
        + Copy,
{
    /// The outputs on the timers (their pins already given as PWM pins), at DShot600's bit rate,
    /// channels active low, lines resting high; `input` listens for the replies.
    pub fn new(
        mut tim3: SimplePwm<'d, TIM3>,
        mut tim5: SimplePwm<'d, TIM5>,
        dma3: Peri<'d, DMA1_CH0>,
        dma5: Peri<'d, DMA1_CH1>,
        input: ErpmInput<'d>,
        irqs: I,
    ) -> Self {
        let rate = Hertz(frame::DSHOT600_BIT_RATE_HZ);
        tim3.set_frequency(rate);
        tim5.set_frequency(rate);
        for ch in [Channel::Ch3, Channel::Ch4] {
            let mut c = tim3.channel(ch);
            c.set_polarity(OutputPolarity::ActiveLow);
            c.set_duty_cycle_fully_off();
            c.enable();
        }
        for ch in [Channel::Ch1, Channel::Ch2] {
            let mut c = tim5.channel(ch);
            c.set_polarity(OutputPolarity::ActiveLow);
            c.set_duty_cycle_fully_off();
            c.enable();
        }
        // Both timers count at the same clock, so one period serves both.
        let period_ticks = u16::try_from(tim3.max_duty_cycle()).unwrap_or(u16::MAX);
        Self { tim3, tim5, dma3, dma5, irqs, period_ticks, input }
    }

    /// The up-counting timer mode the outputs need (for [`SimplePwm::new`]).
    pub const COUNTING_MODE: CountingMode = CountingMode::EdgeAlignedUp;

    /// Sends one frame to each motor: `commands`' throttles when armed, motor stop otherwise,
    /// then samples the replies. Returns when both bursts are out and the replies' window is
    /// over (about 30 + 76 µs; at most 30 + [`super::input::CAPTURE_TIMEOUT_US`]).
    pub async fn write(&mut self, commands: &RotorCommands) {
        let mut values = [frame::MOTOR_STOP; MOTORS];
        for (v, t) in values.iter_mut().zip(commands.throttle.iter()) {
            *v = frame::throttle_value(*t, commands.armed);
        }
        let slots = values.map(|v| {
            // `throttle_value` stays within 11 bits, so `encode` cannot refuse it.
            let f = frame::encode(v, false, Polarity::Inverted).unwrap_or(0);
            frame::duty_cycles(f, self.period_ticks)
        });
        // One row per update event, one column per channel (channels 3, 4 and 1, 2).
        let mut burst3 = [0u16; 2 * frame::SLOTS];
        let mut burst5 = [0u16; 2 * frame::SLOTS];
        for i in 0..frame::SLOTS {
            burst3[2 * i] = slots[0][i];
            burst3[2 * i + 1] = slots[1][i];
            burst5[2 * i] = slots[2][i];
            burst5[2 * i + 1] = slots[3][i];
        }
        let a = self.tim3.waveform_up_multi_channel(
            self.dma3.reborrow(),
            self.irqs,
            Channel::Ch3,
            Channel::Ch4,
            &burst3,
        );
        let b = self.tim5.waveform_up_multi_channel(
            self.dma5.reborrow(),
            self.irqs,
            Channel::Ch1,
            Channel::Ch2,
            &burst5,
        );
        embassy_futures::join::join(a, b).await;
        self.input.capture(self.irqs).await;
    }

    /// Hands `stack` the rotor speeds of the last frame's replies, when every motor replied
    /// (otherwise nothing: the stack's rotor-speed source goes on with its model once the last
    /// feedback is stale).
    pub fn feed_rotor_feedback(&mut self, stack: &mut FlightStack) {
        if let Some(feedback) = self.input.take_feedback() {
            stack.on_rotor_feedback(&feedback);
        }
    }

    /// The per-motor counts of good, corrupt and missing replies so far.
    pub fn reply_counters(&self) -> &ReplyCounters {
        self.input.counters()
    }
}
