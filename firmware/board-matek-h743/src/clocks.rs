//! The clock tree: 480 MHz from the board's 8 MHz crystal.
//!
//! ```text
//! HSE 8 MHz ─ /1 (DIVM1) ─ 8 MHz ─ ×120 (DIVN1) ─ VCO 960 MHz ─┬ /2 (DIVP1) ─ 480 MHz SYSCLK (CPU)
//!                                                               └ /8 (DIVQ1) ─ 120 MHz SPI1/2/3
//! SYSCLK ─ /2 (HPRE) ─ 240 MHz AXI/AHB ─ /2 (PPRE1…4) ─ 120 MHz APB1…4
//!                                      timers on APB1/APB2: 2 × 120 = 240 MHz
//! HSI48 (trimmed from USB start-of-frame) ─ USB OTG FS
//! ```
//!
//! 480 MHz is only allowed at voltage scale 0 (VOS0) on revision V parts: `embassy-stm32`
//! programs the regulator, waits for it, and sets the flash wait states (4 at 240 MHz AXI) before
//! switching SYSCLK. The PLL's input (8 MHz) lies in its 8–16 MHz range and the VCO (960 MHz) at the
//! top of the wide range (192–960 MHz).

use embassy_stm32::Config;
use embassy_stm32::rcc::{
    AHBPrescaler, APBPrescaler, Hse, HseMode, Hsi48Config, Pll, PllDiv, PllMul, PllPreDiv, PllSource, Sysclk,
    VoltageScale, mux,
};
use embassy_stm32::time::Hertz;

/// The crystal on the MATEK H743 boards [Hz].
pub const HSE_HZ: u32 = 8_000_000;

/// The CPU clock [Hz].
pub const SYSCLK_HZ: u32 = 480_000_000;

/// The clock of the timers on APB1 and APB2 (TIM3, TIM5 drive the motors) [Hz].
pub const TIMER_CLOCK_HZ: u32 = 240_000_000;

/// The HAL configuration with the clock tree of the module docs.
pub fn config() -> Config {
    let mut config = Config::default();
    let rcc = &mut config.rcc;
    rcc.hse = Some(Hse { freq: Hertz(HSE_HZ), mode: HseMode::Oscillator });
    rcc.hsi48 = Some(Hsi48Config { sync_from_usb: true });
    rcc.pll1 = Some(Pll {
        source: PllSource::HSE,
        prediv: PllPreDiv::DIV1,
        mul: PllMul::MUL120,
        fracn: None,
        divp: Some(PllDiv::DIV2),
        divq: Some(PllDiv::DIV8),
        divr: None,
    });
    rcc.sys = Sysclk::PLL1_P;
    rcc.d1c_pre = AHBPrescaler::DIV1;
    rcc.ahb_pre = AHBPrescaler::DIV2;
    rcc.apb1_pre = APBPrescaler::DIV2;
    rcc.apb2_pre = APBPrescaler::DIV2;
    rcc.apb3_pre = APBPrescaler::DIV2;
    rcc.apb4_pre = APBPrescaler::DIV2;
    rcc.voltage_scale = VoltageScale::Scale0;
    rcc.mux.usbsel = mux::Usbsel::HSI48;
    config
}
