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
//! Not done on the target yet: reading that answer (switching the pad to input capture with DMA
//! after the frame and feeding the edge times to [`super::erpm::raw_from_edges`]). Until then the
//! stack gets no rotor feedback from the board (`docs/board.md`, "What is not done").

use crate::dshot::frame::{self, Polarity};
use cyb_core::types::RotorCommands;
use embassy_stm32::Peri;
use embassy_stm32::peripherals::{DMA1_CH0, DMA1_CH1, TIM3, TIM5};
use embassy_stm32::time::Hertz;
use embassy_stm32::timer::Channel;
use embassy_stm32::timer::low_level::{CountingMode, OutputPolarity};
use embassy_stm32::timer::simple_pwm::SimplePwm;

/// The motors driven (pads S1 … S4).
pub const MOTORS: usize = 4;

/// The two timers, their DMA streams and the interrupt bindings of those streams.
pub struct DshotOutput<'d, I> {
    tim3: SimplePwm<'d, TIM3>,
    tim5: SimplePwm<'d, TIM5>,
    dma3: Peri<'d, DMA1_CH0>,
    dma5: Peri<'d, DMA1_CH1>,
    irqs: I,
    period_ticks: u16,
}

impl<'d, I> DshotOutput<'d, I>
where
    I: embassy_stm32::interrupt::typelevel::Binding<
            embassy_stm32::interrupt::typelevel::DMA1_STREAM0,
            embassy_stm32::dma::InterruptHandler<DMA1_CH0>,
        > + embassy_stm32::interrupt::typelevel::Binding<
            embassy_stm32::interrupt::typelevel::DMA1_STREAM1,
            embassy_stm32::dma::InterruptHandler<DMA1_CH1>,
        > + Copy,
{
    /// The outputs on the timers (their pins already given as PWM pins), at DShot600's bit rate,
    /// channels active low, lines resting high.
    pub fn new(
        mut tim3: SimplePwm<'d, TIM3>,
        mut tim5: SimplePwm<'d, TIM5>,
        dma3: Peri<'d, DMA1_CH0>,
        dma5: Peri<'d, DMA1_CH1>,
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
        Self { tim3, tim5, dma3, dma5, irqs, period_ticks }
    }

    /// The up-counting timer mode the outputs need (for [`SimplePwm::new`]).
    pub const COUNTING_MODE: CountingMode = CountingMode::EdgeAlignedUp;

    /// Sends one frame to each motor: `commands`' throttles when armed, motor stop otherwise.
    /// Returns when both bursts are out.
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
    }
}
