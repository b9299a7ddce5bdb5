//! The motor pads as inputs: the ESCs' eRPM replies sampled after each frame.
//!
//! Right after a frame the four pads (PB0, PB1, PA0, PA1) become inputs with their pull-ups, and
//! two DMA2 streams copy the ports' input registers into memory, one word per update of a basic
//! timer: stream 0 reads `GPIOA.IDR` on TIM6's update (DMAMUX1 request 69), stream 1 `GPIOB.IDR` on
//! TIM7's (request 70), [`capture::SAMPLES`] words each, every 80 ticks of the 240 MHz timer clock
//! (3 MHz, [`CapturePlan`]). When both streams are done (or [`CAPTURE_TIMEOUT_US`] passed) the
//! timers stop, the pads go back to their timer channel (alternate function), and the buffers are
//! decoded ([`capture::replies`]).
//!
//! Why sampling and not the timers' input capture (`docs/board.md`): the pads' timers keep their
//! output configuration (only the pins' mode register changes), the decoder of sampled words is
//! the one already tested, and it needs two DMA streams and two otherwise unused timers instead of
//! four streams and a re-programmed TIM3/TIM5 per frame. The DMA masters of the D2 domain reach
//! the GPIO ports (AHB4, D3 domain) through the D2-to-D3 bus and the AXI SRAM, where the buffers
//! live, through the D2-to-D1 bus; they cannot reach the DTCM, which this firmware does not use.
//! The D-cache is off, so the buffers need no cache maintenance (enabling it would: the buffers
//! would have to move to a non-cacheable region).
//!
//! Everything here is bounded: the capture waits at most [`CAPTURE_TIMEOUT_US`], a stream that
//! had not finished by then is stopped and only the words it wrote are decoded, and a missing or
//! corrupt reply is counted ([`ReplyCounters`]), never an error.

use crate::dshot::capture::{self, CapturePlan, MOTOR_PINS, MOTOR_POLE_PAIRS, MOTORS, Port, Reply, SAMPLES};
use crate::dshot::reply_counters::{PublishedReplyCounters, ReplyCounters};
use cyb_core::time::TimeUs;
use cyb_core::types::{MAX_ROTORS, RotorFeedback};
use embassy_stm32::Peri;
use embassy_stm32::dma::{self, Priority, TransferOptions};
use embassy_stm32::interrupt::typelevel::{Binding, DMA2_STREAM0, DMA2_STREAM1};
use embassy_stm32::pac;
use embassy_stm32::pac::gpio::vals::{Moder, Pupdr};
use embassy_stm32::peripherals::{DMA2_CH0, DMA2_CH1, TIM6, TIM7};
use embassy_stm32::timer::low_level::Timer;
use embassy_stm32::timer::{BasicInstance, UpDma};
use embassy_time::{Duration, Instant, with_timeout};
use static_cell::StaticCell;

/// How long a capture may take before its streams are stopped [µs]: twice the window, so only a
/// pacing timer that does not run (or a starved DMA) reaches it.
pub const CAPTURE_TIMEOUT_US: u64 = 2 * capture::WINDOW_US as u64;

/// The receiver's counts, published after every capture (for a debugger, or any task).
pub static REPLY_COUNTERS: PublishedReplyCounters = PublishedReplyCounters::new();

/// The bindings of the two DMA2 streams' interrupts.
pub trait CaptureIrqs:
    Binding<DMA2_STREAM0, dma::InterruptHandler<DMA2_CH0>>
    + Binding<DMA2_STREAM1, dma::InterruptHandler<DMA2_CH1>>
    + Copy
{
}

impl<I> CaptureIrqs for I where
    I: Binding<DMA2_STREAM0, dma::InterruptHandler<DMA2_CH0>>
        + Binding<DMA2_STREAM1, dma::InterruptHandler<DMA2_CH1>>
        + Copy
{
}

/// The sample buffers of GPIOA and GPIOB.
type Buffers = [[u32; SAMPLES]; 2];

/// The buffers, in a static: in `.bss`, so in the AXI SRAM, where DMA2 reaches (module docs), and
/// once, not inside every future that moves the receiver.
static BUFFERS: StaticCell<Buffers> = StaticCell::new();

/// The receive side (module docs).
pub struct ErpmInput<'d> {
    clock_a: Timer<'d, TIM6>,
    clock_b: Timer<'d, TIM7>,
    dma_a: Peri<'d, DMA2_CH0>,
    dma_b: Peri<'d, DMA2_CH1>,
    plan: Result<CapturePlan, capture::PlanError>,
    buffers: Option<&'static mut Buffers>,
    counters: ReplyCounters,
    feedback: Option<RotorFeedback>,
}

impl<'d> ErpmInput<'d> {
    /// The receiver on its pacing timers and DMA streams. Sets the pads' pull-ups (kept in both
    /// modes: they only matter while the pads are inputs).
    pub fn new(
        tim6: Peri<'d, TIM6>,
        tim7: Peri<'d, TIM7>,
        dma_a: Peri<'d, DMA2_CH0>,
        dma_b: Peri<'d, DMA2_CH1>,
    ) -> Self {
        let clock_a = Timer::new(tim6);
        let clock_b = Timer::new(tim7);
        let hz = clock_a.get_clock_frequency().0;
        // Both are APB1 timers: one plan serves both (checked, not assumed).
        let hz_b = clock_b.get_clock_frequency().0;
        let plan = if hz_b == hz {
            CapturePlan::dshot600(hz)
        } else {
            Err(capture::PlanError::UnequalClocks(hz, hz_b))
        };
        if let Ok(p) = plan {
            configure_clock(&clock_a, p.sample_ticks);
            configure_clock(&clock_b, p.sample_ticks);
        }
        cortex_m::interrupt::free(|_| {
            for m in MOTOR_PINS {
                gpio(m.port).pupdr().modify(|w| w.set_pupdr(usize::from(m.pin), Pupdr::PULL_UP));
            }
        });
        Self {
            clock_a,
            clock_b,
            dma_a,
            dma_b,
            plan,
            // `None` only for a second receiver, which the firmware never makes; it would count
            // every reply missing.
            buffers: BUFFERS.try_init([[0; SAMPLES]; 2]),
            counters: ReplyCounters::default(),
            feedback: None,
        }
    }

    /// Samples the replies to the frame that just went out, decodes and counts them, and keeps
    /// the speeds for [`ErpmInput::take_feedback`] when every motor replied. Returns with the pads
    /// back on their timers. Call it right after the frame's DMA burst completes.
    pub async fn capture(&mut self, irqs: impl CaptureIrqs) {
        let (Ok(plan), Some(buffers)) = (self.plan, self.buffers.as_deref_mut()) else {
            self.counters.record(&[Reply::Missing; MOTORS]);
            REPLY_COUNTERS.publish(&self.counters);
            return;
        };
        let [port_a, port_b] = buffers;
        let Self { clock_a, clock_b, dma_a, dma_b, .. } = self;
        let req_a = UpDma::<TIM6>::request(&**dma_a);
        let req_b = UpDma::<TIM7>::request(&**dma_b);
        let mut options = TransferOptions::default();
        options.priority = Priority::VeryHigh;
        let mut ch_a = dma::Channel::new(dma_a.reborrow(), irqs);
        let mut ch_b = dma::Channel::new(dma_b.reborrow(), irqs);

        set_pads(Moder::INPUT);
        // SAFETY: the source is a GPIO input register, read-only and always readable once the
        // port is clocked (it is: the pads are in use); the destination is a buffer borrowed for
        // the transfer's lifetime, and each transfer is dropped (which stops its stream and waits
        // for it) before the buffer is read below.
        let mut read_a = unsafe { ch_a.read(req_a, pac::GPIOA.idr().as_ptr() as *mut u32, port_a, options) };
        // SAFETY: as above, for GPIOB.
        let mut read_b = unsafe { ch_b.read(req_b, pac::GPIOB.idr().as_ptr() as *mut u32, port_b, options) };
        start_clock(clock_a);
        start_clock(clock_b);
        let finished = with_timeout(
            Duration::from_micros(CAPTURE_TIMEOUT_US),
            embassy_futures::join::join(&mut read_a, &mut read_b),
        )
        .await
        .is_ok();
        let left_a = read_a.get_remaining_transfers() as usize;
        let left_b = read_b.get_remaining_transfers() as usize;
        drop(read_a);
        drop(read_b);
        stop_clock(clock_a);
        stop_clock(clock_b);
        set_pads(Moder::ALTERNATE);

        if !finished {
            self.counters.record_timeout();
        }
        let taken_a = SAMPLES.saturating_sub(left_a);
        let taken_b = SAMPLES.saturating_sub(left_b);
        let replies = capture::replies(
            port_a.get(..taken_a).unwrap_or(&[]),
            port_b.get(..taken_b).unwrap_or(&[]),
            &plan,
        );
        self.counters.record(&replies);
        REPLY_COUNTERS.publish(&self.counters);
        self.feedback = capture::rotor_speeds_radps(&replies, MOTOR_POLE_PAIRS).map(|w| {
            let mut speed_radps = [0.0; MAX_ROTORS];
            speed_radps[..MOTORS].copy_from_slice(&w);
            RotorFeedback { time: TimeUs(Instant::now().as_micros()), speed_radps }
        });
    }

    /// The speeds of the last capture, once, when every motor replied.
    pub fn take_feedback(&mut self) -> Option<RotorFeedback> {
        self.feedback.take()
    }

    /// The per-motor counts of replies so far.
    pub fn counters(&self) -> &ReplyCounters {
        &self.counters
    }
}

/// The register block of a motor port.
fn gpio(port: Port) -> pac::gpio::Gpio {
    match port {
        Port::A => pac::GPIOA,
        Port::B => pac::GPIOB,
    }
}

/// All four pads to `mode` (input, or alternate function = their timer channel). A critical
/// section, because other pins of the same mode registers belong to other drivers.
fn set_pads(mode: Moder) {
    cortex_m::interrupt::free(|_| {
        for m in MOTOR_PINS {
            gpio(m.port).moder().modify(|w| w.set_moder(usize::from(m.pin), mode));
        }
    });
}

/// A pacing timer at `sample_ticks` per update, stopped, its update DMA request off.
fn configure_clock<T: BasicInstance>(timer: &Timer<'_, T>, sample_ticks: u32) {
    let regs = timer.regs_core();
    timer.stop();
    timer.enable_update_dma(false);
    regs.psc().write_value(0);
    // `sample_ticks` ≤ 1432 (capture::PlanError), so it fits the 16-bit auto-reload.
    regs.arr().write(|w| w.set_arr(sample_ticks.saturating_sub(1) as u16));
    // Loads the prescaler and auto-reload without a DMA request.
    timer.generate_update_event();
}

/// Starts a pacing timer from zero, its update requesting DMA.
fn start_clock<T: BasicInstance>(timer: &Timer<'_, T>) {
    timer.reset();
    timer.enable_update_dma(true);
    timer.start();
}

/// Stops a pacing timer and its DMA requests.
fn stop_clock<T: BasicInstance>(timer: &Timer<'_, T>) {
    timer.stop();
    timer.enable_update_dma(false);
}
