//! Counting executed instructions with SysTick under QEMU's `-icount shift=0`.
//!
//! With `-icount shift=0` QEMU's virtual clock advances exactly 1 ns per executed guest instruction,
//! and SysTick, clocked from the processor clock (the mps2 boards' 25 MHz SYSCLK), decrements once
//! per 40 ns of virtual time. So
//!
//! ```text
//! instructions = ticks · INSTRUCTIONS_PER_TICK,   INSTRUCTIONS_PER_TICK = 1e9 / 25e6 / 2^shift = 40
//! ```
//!
//! quantised to 40 instructions per reading. A sample therefore sums [`CALLS_PER_SAMPLE`] calls, so
//! the quantisation per call is 40 / `CALLS_PER_SAMPLE` and the readings' phase errors average out.
//! [`calibrate`] checks the factor on a loop of known length.
//!
//! These are instructions, not cycles: the count knows nothing of the M7's dual issue, pipeline
//! stalls, caches or flash wait states.

use core::arch::asm;
use core::hint::black_box;
use cortex_m::peripheral::SYST;
use cortex_m::peripheral::syst::SystClkSource;

/// Instructions per SysTick decrement: 1 ns per instruction (`-icount shift=0`) against 40 ns per
/// tick (25 MHz processor clock).
pub const INSTRUCTIONS_PER_TICK: u32 = 40;

/// Samples per operation; the report gives their median, minimum and maximum.
pub const SAMPLES: usize = 50;

/// Timed calls summed into one sample.
pub const CALLS_PER_SAMPLE: u32 = 4;

/// Untimed calls before the first sample.
pub const WARM_UP_CALLS: u32 = 20;

/// SysTick's counter is 24 bits wide.
const RELOAD: u32 = 0x00FF_FFFF;

/// Instructions per call of one operation, over [`SAMPLES`] samples.
#[derive(Clone, Copy, Debug)]
pub struct Summary {
    /// Median over samples.
    pub median: u32,
    /// Smallest sample.
    pub min: u32,
    /// Largest sample.
    pub max: u32,
}

/// One calibration run: a loop of `iterations` × 2 instructions and what the counter saw.
#[derive(Clone, Copy, Debug)]
pub struct Calibration {
    /// Loop iterations.
    pub iterations: u32,
    /// Instructions the loop executes (two per iteration).
    pub expected: u32,
    /// Instructions counted, including the counter's own overhead (a call and two reads).
    pub measured: u32,
}

/// SysTick, free-running from the processor clock with its interrupt off.
pub struct InstructionCounter {
    _syst: SYST,
}

impl InstructionCounter {
    /// Takes SysTick and starts it counting down from its full 24-bit range.
    pub fn new(mut syst: SYST) -> Self {
        syst.disable_counter();
        syst.disable_interrupt();
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(RELOAD);
        syst.clear_current();
        syst.enable_counter();
        Self { _syst: syst }
    }

    /// Instructions `op` executes, quantised to [`INSTRUCTIONS_PER_TICK`]; `op` must take fewer than
    /// 2^24 ticks (671 M instructions).
    ///
    /// `op` is called through a `dyn` reference from a function that is never inlined, so the
    /// compiler cannot move its work across the two counter reads.
    #[inline(never)]
    pub fn count(&self, op: &mut dyn FnMut()) -> u32 {
        let start = SYST::get_current();
        op();
        let end = SYST::get_current();
        (start.wrapping_sub(end) & RELOAD) * INSTRUCTIONS_PER_TICK
    }

    /// Instructions per call of `op(state, k)`, with `prepare(state, k)` run untimed before each call;
    /// `k` counts calls from 0 across warm-up and samples.
    pub fn per_call<S>(
        &self,
        state: &mut S,
        mut prepare: impl FnMut(&mut S, u32),
        mut op: impl FnMut(&mut S, u32),
    ) -> Summary {
        let mut k = 0;
        for _ in 0..WARM_UP_CALLS {
            prepare(state, k);
            op(state, k);
            k += 1;
        }
        let mut samples = [0u32; SAMPLES];
        for sample in samples.iter_mut() {
            let mut total = 0;
            for _ in 0..CALLS_PER_SAMPLE {
                prepare(state, k);
                total += self.count(&mut || op(black_box(&mut *state), black_box(k)));
                k += 1;
            }
            *sample = total / CALLS_PER_SAMPLE;
        }
        black_box(state);
        summarize(&mut samples)
    }
}

/// Median (the upper one for an even count), minimum and maximum of `samples` (at least one), which
/// it sorts.
pub fn summarize(samples: &mut [u32]) -> Summary {
    samples.sort_unstable();
    Summary { median: samples[samples.len() / 2], min: samples[0], max: samples[samples.len() - 1] }
}

/// Runs `iterations` (at least 1) turns of a two-instruction loop (`subs`, `bne`).
#[inline(always)]
fn spin(iterations: u32) {
    // SAFETY: the loop only decrements the register it is given and touches no memory.
    unsafe {
        asm!(
            "2:",
            "subs {n}, #1",
            "bne 2b",
            n = inout(reg) iterations.max(1) => _,
            options(nomem, nostack),
        );
    }
}

/// Counts loops of 10³ … 10⁶ iterations; a sound counter gives `measured ≈ expected` and a slope of
/// two instructions per iteration.
pub fn calibrate(counter: &InstructionCounter) -> [Calibration; 4] {
    [1_000, 10_000, 100_000, 1_000_000].map(|iterations| {
        let n = black_box(iterations);
        let measured = counter.count(&mut || spin(n));
        Calibration { iterations, expected: 2 * iterations, measured }
    })
}
