//! The TDK InvenSense ICM-42688-P, a 6-axis IMU, on SPI (mode 3, ≤ 24 MHz).
//!
//! Register facts used (bank 0, from the datasheet): `WHO_AM_I` (0x75) reads 0x47; a 1 in bit 0 of
//! `DEVICE_CONFIG` (0x11) resets the chip; `PWR_MGMT0` (0x4E) = 0x0F puts gyro and accelerometer in
//! low-noise mode; `GYRO_CONFIG0` (0x4F) and `ACCEL_CONFIG0` (0x50) hold full scale (bits 7:5) and
//! output data rate (bits 3:0, 0x06 = 1 kHz); `INT_CONFIG` (0x14) = 0x03 makes INT1 push-pull,
//! active high, pulsed; `INT_SOURCE0` (0x65) bit 3 routes data-ready to INT1; `INT_CONFIG1` (0x64)
//! bit 4 (`INT_ASYNC_RESET`) must be cleared for INT1 to pulse. A read sets bit 7 of the address.
//!
//! One sample is the 14 bytes from `TEMP_DATA1` (0x1D): temperature, accelerometer x y z, gyro
//! x y z, each a big-endian `i16`. At ±2000 °/s the gyro counts 16.4 LSB per °/s; at ±16 g the
//! accelerometer 2048 LSB per g; the temperature is `raw / 132.48 + 25` °C. A value of −32768 means
//! the sensor had no data (it is off or was reset): [`scale`] refuses such a sample.
//!
//! The board runs the chip at a 1 kHz output data rate and reads a sample on each data-ready pulse
//! (INT1 → PB2, an EXTI line), so the inner loop is paced by the IMU itself.

use crate::alignment::Alignment;

/// `WHO_AM_I`'s value on an ICM-42688-P.
pub const WHO_AM_I_VALUE: u8 = 0x47;

/// Register addresses (bank 0).
pub mod reg {
    /// Soft reset (bit 0).
    pub const DEVICE_CONFIG: u8 = 0x11;
    /// INT1/INT2 pin configuration.
    pub const INT_CONFIG: u8 = 0x14;
    /// First byte of a sample (temperature, high byte).
    pub const TEMP_DATA1: u8 = 0x1D;
    /// Power modes of gyro and accelerometer.
    pub const PWR_MGMT0: u8 = 0x4E;
    /// Gyro full scale and data rate.
    pub const GYRO_CONFIG0: u8 = 0x4F;
    /// Accelerometer full scale and data rate.
    pub const ACCEL_CONFIG0: u8 = 0x50;
    /// Interrupt timing; bit 4 `INT_ASYNC_RESET`.
    pub const INT_CONFIG1: u8 = 0x64;
    /// Interrupt sources routed to INT1.
    pub const INT_SOURCE0: u8 = 0x65;
    /// Chip identity.
    pub const WHO_AM_I: u8 = 0x75;
    /// Register bank select.
    pub const REG_BANK_SEL: u8 = 0x76;
}

/// Bytes of one sample, from [`reg::TEMP_DATA1`].
pub const SAMPLE_BYTES: usize = 14;

/// The set-up writes, in order, after the reset (module docs): ±2000 °/s and ±16 g at 1 kHz,
/// data-ready on INT1, both sensors in low-noise mode last.
pub const INIT_SEQUENCE: [(u8, u8); 6] = [
    (reg::INT_CONFIG, 0x03),
    (reg::INT_CONFIG1, 0x00),
    (reg::INT_SOURCE0, 0x08),
    (reg::GYRO_CONFIG0, 0x06),
    (reg::ACCEL_CONFIG0, 0x06),
    (reg::PWR_MGMT0, 0x0F),
];

/// Gyro sensitivity at ±2000 °/s [LSB per °/s].
pub const GYRO_LSB_PER_DPS: f32 = 16.4;

/// Accelerometer sensitivity at ±16 g [LSB per g].
pub const ACCEL_LSB_PER_G: f32 = 2048.0;

/// Standard gravity [m/s²], the accelerometer's g.
pub const STANDARD_GRAVITY_MPS2: f32 = 9.80665;

/// One sample in SI units, body axes (after the [`Alignment`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuReading {
    /// Angular rate [rad/s].
    pub gyro_radps: [f32; 3],
    /// Specific force [m/s²] (+g on z at rest, level).
    pub accel_mps2: [f32; 3],
    /// Die temperature [°C].
    pub temperature_c: f32,
}

/// What went wrong talking to the chip.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImuError {
    /// `WHO_AM_I` read this instead of [`WHO_AM_I_VALUE`] (wrong chip, or no answer: 0x00/0xFF).
    WrongChip(u8),
    /// A sample held −32768, the chip's "no data" value.
    NoData,
    /// The SPI transfer failed.
    Bus,
}

fn be_i16(hi: u8, lo: u8) -> i16 {
    i16::from_be_bytes([hi, lo])
}

/// A sample block (module docs) in SI units, rotated into body axes by `alignment`.
pub fn scale(block: &[u8; SAMPLE_BYTES], alignment: Alignment) -> Result<ImuReading, ImuError> {
    let mut words = [0i16; 7];
    for (w, pair) in words.iter_mut().zip(block.chunks_exact(2)) {
        *w = be_i16(pair[0], pair[1]);
    }
    if words[1..].contains(&i16::MIN) {
        return Err(ImuError::NoData);
    }
    let accel = |i: usize| f32::from(words[1 + i]) / ACCEL_LSB_PER_G * STANDARD_GRAVITY_MPS2;
    let gyro = |i: usize| (f32::from(words[4 + i]) / GYRO_LSB_PER_DPS).to_radians();
    Ok(ImuReading {
        gyro_radps: alignment.apply([gyro(0), gyro(1), gyro(2)]),
        accel_mps2: alignment.apply([accel(0), accel(1), accel(2)]),
        temperature_c: f32::from(words[0]) / 132.48 + 25.0,
    })
}

#[cfg(target_arch = "arm")]
pub use driver::Icm42688;

#[cfg(target_arch = "arm")]
mod driver {
    use super::*;
    use embassy_time::Timer;
    use embedded_hal::digital::OutputPin;
    use embedded_hal_async::spi::SpiBus;

    /// The chip on an SPI bus of its own, with its chip-select pin.
    pub struct Icm42688<S, CS> {
        spi: S,
        cs: CS,
        alignment: Alignment,
    }

    impl<S: SpiBus, CS: OutputPin> Icm42688<S, CS> {
        /// The driver; nothing is sent until [`Self::init`].
        pub fn new(spi: S, cs: CS, alignment: Alignment) -> Self {
            Self { spi, cs, alignment }
        }

        async fn transfer(&mut self, buf: &mut [u8]) -> Result<(), ImuError> {
            self.cs.set_low().map_err(|_| ImuError::Bus)?;
            let r = self.spi.transfer_in_place(buf).await;
            let f = self.spi.flush().await;
            self.cs.set_high().map_err(|_| ImuError::Bus)?;
            r.and(f).map_err(|_| ImuError::Bus)
        }

        async fn write(&mut self, reg: u8, value: u8) -> Result<(), ImuError> {
            self.transfer(&mut [reg & 0x7F, value]).await
        }

        async fn read_reg(&mut self, reg: u8) -> Result<u8, ImuError> {
            let mut buf = [reg | 0x80, 0];
            self.transfer(&mut buf).await?;
            Ok(buf[1])
        }

        /// Resets the chip, checks its identity and starts both sensors at 1 kHz with data-ready
        /// on INT1 ([`INIT_SEQUENCE`]).
        pub async fn init(&mut self) -> Result<(), ImuError> {
            self.write(reg::REG_BANK_SEL, 0).await?;
            self.write(reg::DEVICE_CONFIG, 0x01).await?;
            // The datasheet asks for 1 ms after a soft reset.
            Timer::after_millis(2).await;
            let who = self.read_reg(reg::WHO_AM_I).await?;
            if who != WHO_AM_I_VALUE {
                return Err(ImuError::WrongChip(who));
            }
            for (r, v) in INIT_SEQUENCE {
                self.write(r, v).await?;
            }
            // No register writes for 200 µs after a power-mode change; the gyro needs 30 ms to
            // give valid data.
            Timer::after_millis(40).await;
            Ok(())
        }

        /// Reads and scales one sample.
        pub async fn read(&mut self) -> Result<ImuReading, ImuError> {
            let mut buf = [0u8; 1 + SAMPLE_BYTES];
            buf[0] = reg::TEMP_DATA1 | 0x80;
            self.transfer(&mut buf).await?;
            let mut block = [0u8; SAMPLE_BYTES];
            block.copy_from_slice(&buf[1..]);
            scale(&block, self.alignment)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn block(temp: i16, accel: [i16; 3], gyro: [i16; 3]) -> [u8; SAMPLE_BYTES] {
        let mut b = [0u8; SAMPLE_BYTES];
        for (i, w) in [temp, accel[0], accel[1], accel[2], gyro[0], gyro[1], gyro[2]].iter().enumerate() {
            b[2 * i..2 * i + 2].copy_from_slice(&w.to_be_bytes());
        }
        b
    }

    #[test]
    fn counts_scale_to_si_units() {
        // 1640 LSB = 100 °/s = 1.7453 rad/s; 2048 LSB = 1 g; −1024 = −½ g; temp 0 = 25 °C.
        let r = scale(&block(0, [0, -1024, 2048], [1640, 0, -164]), Alignment::Identity).expect("valid");
        assert!((r.gyro_radps[0] - 1.745_33).abs() < 1e-4);
        assert!((r.gyro_radps[2] + 0.174_53).abs() < 1e-4);
        assert!((r.accel_mps2[2] - 9.806_65).abs() < 1e-5);
        assert!((r.accel_mps2[1] + 4.903_32).abs() < 1e-5);
        assert_eq!(r.temperature_c, 25.0);
        // 132.48 LSB per °C: 1325 ≈ +10 °C.
        let hot = scale(&block(1325, [0; 3], [0; 3]), Alignment::Identity).expect("valid");
        assert!((hot.temperature_c - 35.0).abs() < 0.01);
    }

    #[test]
    fn big_endian_bytes_are_read_high_first() {
        let mut b = [0u8; SAMPLE_BYTES];
        // accel x = 0x0800 = 2048 → 1 g.
        b[2] = 0x08;
        let r = scale(&b, Alignment::Identity).expect("valid");
        assert!((r.accel_mps2[0] - STANDARD_GRAVITY_MPS2).abs() < 1e-5);
    }

    #[test]
    fn the_alignment_rotates_both_sensors() {
        let r = scale(&block(0, [0, 0, 2048], [1640, 0, 0]), Alignment::Pitch180).expect("valid");
        assert!((r.accel_mps2[2] + STANDARD_GRAVITY_MPS2).abs() < 1e-5);
        assert!((r.gyro_radps[0] + 1.745_33).abs() < 1e-4);
    }

    #[test]
    fn a_no_data_sample_is_refused() {
        assert_eq!(scale(&block(0, [0, i16::MIN, 0], [0; 3]), Alignment::Identity), Err(ImuError::NoData));
        assert_eq!(scale(&block(0, [0; 3], [0, 0, i16::MIN]), Alignment::Identity), Err(ImuError::NoData));
    }

    #[test]
    fn the_set_up_selects_1khz_full_scale_and_data_ready() {
        let get = |r: u8| INIT_SEQUENCE.iter().find(|(a, _)| *a == r).map(|(_, v)| *v);
        // ODR field 0x06 = 1 kHz, full-scale field 0 = ±2000 °/s / ±16 g.
        assert_eq!(get(reg::GYRO_CONFIG0), Some(0x06));
        assert_eq!(get(reg::ACCEL_CONFIG0), Some(0x06));
        assert_eq!(get(reg::INT_SOURCE0).map(|v| v & 0x08), Some(0x08));
        // The sensors are switched on last.
        assert_eq!(INIT_SEQUENCE.last(), Some(&(reg::PWR_MGMT0, 0x0F)));
    }
}
