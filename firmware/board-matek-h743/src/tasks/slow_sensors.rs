//! The barometer and the compass, polled at their own rates and posted to the flight task.
//!
//! The barometer's altitude is relative to the mean pressure of its first
//! [`BARO_REFERENCE_SAMPLES`] readings after start-up (the vehicle must rest on the ground then).

use crate::baro::dps310::{self, Dps310};
use crate::mag::qmc5883l::Qmc5883l;
use crate::mailbox::{BARO, FAULTS, MAG};
use crate::tasks::flight::now;
use core::sync::atomic::Ordering;
use cyb_core::frames::Vec3;
use cyb_core::types::{BaroSample, MagSample};
use embassy_stm32::i2c::{I2c, Master};
use embassy_stm32::mode::Async;
use embassy_time::{Duration, Ticker};

/// Barometer readings averaged for the altitude reference.
pub const BARO_REFERENCE_SAMPLES: u32 = 16;

/// The barometer's read period (it measures at 32 Hz) [ms].
pub const BARO_PERIOD_MS: u64 = 31;

/// The compass's read period (it measures at 200 Hz; the ESKF takes 100 Hz) [ms].
pub const MAG_PERIOD_MS: u64 = 10;

/// An I2C bus of its own.
pub type Bus = I2c<'static, Async, Master>;

/// Reads the barometer forever (module docs).
#[embassy_executor::task]
pub async fn barometer(mut baro: Dps310<Bus>) {
    let mut ticker = Ticker::every(Duration::from_millis(BARO_PERIOD_MS));
    let (mut sum_pa, mut n) = (0.0f32, 0u32);
    loop {
        ticker.next().await;
        let Ok(p) = baro.pressure_pa().await else {
            FAULTS.slow_sensor_errors.fetch_add(1, Ordering::Relaxed);
            continue;
        };
        if n < BARO_REFERENCE_SAMPLES {
            sum_pa += p;
            n += 1;
            continue;
        }
        let reference_pa = sum_pa / n as f32;
        BARO.signal(BaroSample { time: now(), altitude_m: dps310::altitude_m(p, reference_pa) });
    }
}

/// Reads the compass forever.
#[embassy_executor::task]
pub async fn compass(mut mag: Qmc5883l<Bus>) {
    let mut ticker = Ticker::every(Duration::from_millis(MAG_PERIOD_MS));
    loop {
        ticker.next().await;
        match mag.read().await {
            Ok([x, y, z]) => MAG.signal(MagSample { time: now(), field_gauss: Vec3::new(x, y, z) }),
            Err(_) => {
                FAULTS.slow_sensor_errors.fetch_add(1, Ordering::Relaxed);
            }
        }
    }
}
