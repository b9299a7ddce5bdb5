//! The Infineon DPS310 barometer on I2C (address 0x76 on the MATEK H743 boards).
//!
//! Facts from the datasheet: `PRODUCT_ID` (0x0D) reads 0x10; the raw pressure (0x00 … 0x02) and
//! temperature (0x03 … 0x05) are 24-bit two's complement, big-endian; 18 calibration bytes at 0x10
//! hold nine coefficients (`c0`, `c1`: 12 bit; `c00`, `c10`: 20 bit; `c01`, `c11`, `c20`, `c21`,
//! `c30`: 16 bit, all signed); `MEAS_CFG` (0x08) = 0x07 measures both continuously, and its bits
//! 7 and 6 say the coefficients and the sensor are ready.
//!
//! With the scale factors `kP`, `kT` of the chosen oversampling, `P_sc = P_raw / kP`,
//! `T_sc = T_raw / kT`:
//!
//! ```text
//! T = c0/2 + c1·T_sc                                          [°C]
//! P = c00 + P_sc·(c10 + P_sc·(c20 + P_sc·c30))
//!         + T_sc·c01 + T_sc·P_sc·(c11 + P_sc·c21)              [Pa]
//! ```
//!
//! The board measures pressure 16 times oversampled at 32 Hz (`PRS_CFG` = 0x54, `kP` = 253 952,
//! which needs the pressure shift bit in `CFG_REG`) and temperature once at 32 Hz from the sensor
//! that calibrated the coefficients (`TMP_CFG` = 0x50 | the source bit from `COEF_SRCE`,
//! `kT` = 524 288). The altitude above the power-on reference follows the standard atmosphere,
//! `h = 44 330 · (1 − (P / P_ref)^(1/5.255))` m.

/// I2C address (SDO pulled low).
pub const ADDRESS: u8 = 0x76;

/// `PRODUCT_ID`'s value.
pub const PRODUCT_ID_VALUE: u8 = 0x10;

/// Register addresses.
pub mod reg {
    /// Raw pressure, 3 bytes.
    pub const PSR_B2: u8 = 0x00;
    /// Pressure rate and oversampling.
    pub const PRS_CFG: u8 = 0x06;
    /// Temperature rate, oversampling and sensor.
    pub const TMP_CFG: u8 = 0x07;
    /// Measurement mode and ready flags.
    pub const MEAS_CFG: u8 = 0x08;
    /// Result shifts and interrupts.
    pub const CFG_REG: u8 = 0x09;
    /// Soft reset (0x89).
    pub const RESET: u8 = 0x0C;
    /// Product and revision.
    pub const PRODUCT_ID: u8 = 0x0D;
    /// First calibration byte.
    pub const COEF: u8 = 0x10;
    /// Which temperature sensor the coefficients belong to (bit 7).
    pub const COEF_SRCE: u8 = 0x28;
}

/// Bytes of calibration data.
pub const COEF_BYTES: usize = 18;

/// `PRS_CFG`: 32 measurements/s, 16× oversampling.
pub const PRS_CFG_VALUE: u8 = 0x54;

/// `TMP_CFG` without the source bit: 32 measurements/s, 1× oversampling.
pub const TMP_CFG_VALUE: u8 = 0x50;

/// `CFG_REG`: pressure result shift (needed above 8× oversampling).
pub const CFG_REG_VALUE: u8 = 0x04;

/// `MEAS_CFG`: continuous pressure and temperature.
pub const MEAS_CONTINUOUS: u8 = 0x07;

/// Pressure scale factor at 16× oversampling.
pub const K_P_16X: f32 = 253_952.0;

/// Temperature scale factor at 1× oversampling.
pub const K_T_1X: f32 = 524_288.0;

/// The nine calibration coefficients (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Coefficients {
    pub c0: i32,
    pub c1: i32,
    pub c00: i32,
    pub c10: i32,
    pub c01: i32,
    pub c11: i32,
    pub c20: i32,
    pub c21: i32,
    pub c30: i32,
}

/// `value`'s low `bits` as a two's complement number.
fn sign_extend(value: u32, bits: u32) -> i32 {
    let shift = 32 - bits;
    ((value << shift) as i32) >> shift
}

/// A 24-bit big-endian two's complement reading.
pub fn raw24(b: [u8; 3]) -> i32 {
    sign_extend(u32::from(b[0]) << 16 | u32::from(b[1]) << 8 | u32::from(b[2]), 24)
}

impl Coefficients {
    /// The coefficients from the 18 calibration bytes (module docs).
    pub fn parse(b: &[u8; COEF_BYTES]) -> Self {
        let u = |i: usize| u32::from(b[i]);
        let be16 = |i: usize| sign_extend(u(i) << 8 | u(i + 1), 16);
        Self {
            c0: sign_extend(u(0) << 4 | u(1) >> 4, 12),
            c1: sign_extend((u(1) & 0x0F) << 8 | u(2), 12),
            c00: sign_extend(u(3) << 12 | u(4) << 4 | u(5) >> 4, 20),
            c10: sign_extend((u(5) & 0x0F) << 16 | u(6) << 8 | u(7), 20),
            c01: be16(8),
            c11: be16(10),
            c20: be16(12),
            c21: be16(14),
            c30: be16(16),
        }
    }

    /// Compensated temperature [°C] of a raw temperature.
    pub fn temperature_c(&self, t_raw: i32, k_t: f32) -> f32 {
        let t_sc = t_raw as f32 / k_t;
        self.c0 as f32 * 0.5 + self.c1 as f32 * t_sc
    }

    /// Compensated pressure [Pa] of raw pressure and temperature (module docs).
    pub fn pressure_pa(&self, p_raw: i32, k_p: f32, t_raw: i32, k_t: f32) -> f32 {
        let p = p_raw as f32 / k_p;
        let t = t_raw as f32 / k_t;
        let c = |v: i32| v as f32;
        c(self.c00)
            + p * (c(self.c10) + p * (c(self.c20) + p * c(self.c30)))
            + t * c(self.c01)
            + t * p * (c(self.c11) + p * c(self.c21))
    }
}

/// Altitude [m] of `pressure_pa` above the level where the pressure is `reference_pa` (module
/// docs); 0 for a non-positive reference.
pub fn altitude_m(pressure_pa: f32, reference_pa: f32) -> f32 {
    if reference_pa <= 0.0 || pressure_pa <= 0.0 {
        return 0.0;
    }
    44_330.0 * (1.0 - libm::powf(pressure_pa / reference_pa, 1.0 / 5.255))
}

/// What went wrong talking to the chip.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaroError {
    /// `PRODUCT_ID` read this instead of [`PRODUCT_ID_VALUE`] in its low nibble.
    WrongChip(u8),
    /// The coefficients were not ready within the start-up time.
    NotReady,
    /// The I2C transfer failed.
    Bus,
}

#[cfg(target_arch = "arm")]
pub use driver::Dps310;

#[cfg(target_arch = "arm")]
mod driver {
    use super::*;
    use embassy_time::Timer;
    use embedded_hal_async::i2c::I2c;

    /// The chip on an I2C bus, with its calibration.
    pub struct Dps310<I> {
        i2c: I,
        coef: Coefficients,
    }

    impl<I: I2c> Dps310<I> {
        /// The driver; nothing is sent until [`Self::init`].
        pub fn new(i2c: I) -> Self {
            Self { i2c, coef: Coefficients::default() }
        }

        async fn write(&mut self, reg: u8, value: u8) -> Result<(), BaroError> {
            self.i2c.write(ADDRESS, &[reg, value]).await.map_err(|_| BaroError::Bus)
        }

        async fn read(&mut self, reg: u8, buf: &mut [u8]) -> Result<(), BaroError> {
            self.i2c.write_read(ADDRESS, &[reg], buf).await.map_err(|_| BaroError::Bus)
        }

        /// Resets the chip, checks it, reads its calibration and starts continuous measurement.
        pub async fn init(&mut self) -> Result<(), BaroError> {
            self.write(reg::RESET, 0x89).await?;
            // Coefficients are ready ≤ 40 ms after a reset.
            Timer::after_millis(50).await;
            let mut id = [0u8];
            self.read(reg::PRODUCT_ID, &mut id).await?;
            if id[0] & 0x0F != PRODUCT_ID_VALUE & 0x0F {
                return Err(BaroError::WrongChip(id[0]));
            }
            let mut meas = [0u8];
            self.read(reg::MEAS_CFG, &mut meas).await?;
            if meas[0] & 0xC0 != 0xC0 {
                return Err(BaroError::NotReady);
            }
            let mut coef = [0u8; COEF_BYTES];
            self.read(reg::COEF, &mut coef).await?;
            self.coef = Coefficients::parse(&coef);
            let mut src = [0u8];
            self.read(reg::COEF_SRCE, &mut src).await?;
            self.write(reg::PRS_CFG, PRS_CFG_VALUE).await?;
            self.write(reg::TMP_CFG, TMP_CFG_VALUE | (src[0] & 0x80)).await?;
            self.write(reg::CFG_REG, CFG_REG_VALUE).await?;
            self.write(reg::MEAS_CFG, MEAS_CONTINUOUS).await
        }

        /// The latest compensated pressure [Pa].
        pub async fn pressure_pa(&mut self) -> Result<f32, BaroError> {
            let mut b = [0u8; 6];
            self.read(reg::PSR_B2, &mut b).await?;
            let p = raw24([b[0], b[1], b[2]]);
            let t = raw24([b[3], b[4], b[5]]);
            Ok(self.coef.pressure_pa(p, K_P_16X, t, K_T_1X))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Hand packed: c0 = 200, c1 = −1, c00 = 80 000, c10 = −50 000, c01 = −2000, c11 = 1000,
    // c20 = −10 000, c21 = 100, c30 = −500.
    const COEF: [u8; COEF_BYTES] = [
        0x0C, 0x8F, 0xFF, 0x13, 0x88, 0x0F, 0x3C, 0xB0, 0xF8, 0x30, 0x03, 0xE8, 0xD8, 0xF0, 0x00, 0x64, 0xFE,
        0x0C,
    ];

    #[test]
    fn coefficients_unpack_with_their_signs() {
        let c = Coefficients::parse(&COEF);
        assert_eq!(
            c,
            Coefficients {
                c0: 200,
                c1: -1,
                c00: 80_000,
                c10: -50_000,
                c01: -2000,
                c11: 1000,
                c20: -10_000,
                c21: 100,
                c30: -500
            }
        );
    }

    #[test]
    fn compensation_follows_the_datasheet_polynomial() {
        let c = Coefficients::parse(&COEF);
        // P_raw = −253 952 (0xFC2000) → P_sc = −1; T_raw = 262 144 (0x040000) → T_sc = ½.
        let p_raw = raw24([0xFC, 0x20, 0x00]);
        let t_raw = raw24([0x04, 0x00, 0x00]);
        assert_eq!((p_raw, t_raw), (-253_952, 262_144));
        // T = 100 − ½; P = 80 000 + 40 500 − 1000 − 450 (by hand).
        assert_eq!(c.temperature_c(t_raw, K_T_1X), 99.5);
        assert_eq!(c.pressure_pa(p_raw, K_P_16X, t_raw, K_T_1X), 119_050.0);
    }

    #[test]
    fn altitude_follows_the_standard_atmosphere() {
        assert_eq!(altitude_m(101_325.0, 101_325.0), 0.0);
        // ISA: 89 874.6 Pa at 1000 m.
        let h = altitude_m(89_874.6, 101_325.0);
        assert!((h - 1000.0).abs() < 2.0, "{h}");
        // 12 Pa less is about one metre higher near sea level.
        let dh = altitude_m(101_313.0, 101_325.0);
        assert!((dh - 1.0).abs() < 0.05, "{dh}");
        assert_eq!(altitude_m(100.0, 0.0), 0.0);
    }
}
