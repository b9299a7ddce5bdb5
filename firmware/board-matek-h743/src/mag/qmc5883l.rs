//! The QST QMC5883L 3-axis magnetometer on I2C (address 0x0D).
//!
//! Facts from the datasheet: the field is three little-endian `i16` at 0x00 … 0x05 (x, y, z); the
//! status register 0x06 has data-ready (bit 0) and overflow (bit 1); control register 1 (0x09)
//! holds oversampling (bits 7:6), range (bits 5:4, 01 = ±8 G), data rate (bits 3:2, 11 = 200 Hz)
//! and mode (bits 1:0, 01 = continuous); register 0x0B should hold 0x01 (set/reset period);
//! 0x0D reads 0xFF. At ±8 G the chip counts 3000 LSB per gauss.

use crate::alignment::Alignment;

/// I2C address.
pub const ADDRESS: u8 = 0x0D;

/// Register addresses.
pub mod reg {
    /// x low byte, first of six.
    pub const DATA_X_LSB: u8 = 0x00;
    /// Data-ready and overflow.
    pub const STATUS: u8 = 0x06;
    /// Oversampling, range, rate, mode.
    pub const CONTROL1: u8 = 0x09;
    /// Set/reset period.
    pub const SET_RESET_PERIOD: u8 = 0x0B;
    /// Chip identity (0xFF).
    pub const CHIP_ID: u8 = 0x0D;
}

/// `CONTROL1`: 512× oversampling, ±8 G, 200 Hz, continuous.
pub const CONTROL1_VALUE: u8 = 0b00_01_11_01;

/// `CHIP_ID`'s value.
pub const CHIP_ID_VALUE: u8 = 0xFF;

/// Sensitivity at ±8 G [LSB per gauss].
pub const LSB_PER_GAUSS_8G: f32 = 3000.0;

/// Status bit: a new sample is waiting.
pub const STATUS_READY: u8 = 0x01;

/// Status bit: a reading overflowed the range.
pub const STATUS_OVERFLOW: u8 = 0x02;

/// What went wrong reading the chip.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MagError {
    /// `CHIP_ID` read this instead of [`CHIP_ID_VALUE`].
    WrongChip(u8),
    /// The reading overflowed (a magnet or a motor too close).
    Overflow,
    /// No new sample since the last read.
    NotReady,
    /// The I2C transfer failed.
    Bus,
}

/// The field [gauss] in body axes from the status byte and the six data bytes.
pub fn scale(status: u8, data: &[u8; 6], alignment: Alignment) -> Result<[f32; 3], MagError> {
    if status & STATUS_OVERFLOW != 0 {
        return Err(MagError::Overflow);
    }
    if status & STATUS_READY == 0 {
        return Err(MagError::NotReady);
    }
    let axis = |i: usize| f32::from(i16::from_le_bytes([data[2 * i], data[2 * i + 1]])) / LSB_PER_GAUSS_8G;
    Ok(alignment.apply([axis(0), axis(1), axis(2)]))
}

#[cfg(target_arch = "arm")]
pub use driver::Qmc5883l;

#[cfg(target_arch = "arm")]
mod driver {
    use super::*;
    use embedded_hal_async::i2c::I2c;

    /// The chip on an I2C bus.
    pub struct Qmc5883l<I> {
        i2c: I,
        alignment: Alignment,
    }

    impl<I: I2c> Qmc5883l<I> {
        /// The driver; nothing is sent until [`Self::init`].
        pub fn new(i2c: I, alignment: Alignment) -> Self {
            Self { i2c, alignment }
        }

        /// Checks the chip and starts continuous measurement.
        pub async fn init(&mut self) -> Result<(), MagError> {
            let mut id = [0u8];
            self.i2c.write_read(ADDRESS, &[reg::CHIP_ID], &mut id).await.map_err(|_| MagError::Bus)?;
            if id[0] != CHIP_ID_VALUE {
                return Err(MagError::WrongChip(id[0]));
            }
            self.i2c.write(ADDRESS, &[reg::SET_RESET_PERIOD, 0x01]).await.map_err(|_| MagError::Bus)?;
            self.i2c.write(ADDRESS, &[reg::CONTROL1, CONTROL1_VALUE]).await.map_err(|_| MagError::Bus)
        }

        /// Reads one sample [gauss], body axes.
        pub async fn read(&mut self) -> Result<[f32; 3], MagError> {
            // Data and status in one burst: 0x00 … 0x06.
            let mut b = [0u8; 7];
            self.i2c.write_read(ADDRESS, &[reg::DATA_X_LSB], &mut b).await.map_err(|_| MagError::Bus)?;
            let mut data = [0u8; 6];
            data.copy_from_slice(&b[..6]);
            scale(b[6], &data, self.alignment)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_scale_to_gauss_little_endian() {
        // x = 3000 = 0x0BB8 → 1 G; y = −1500 = 0xFA24 → −½ G; z = 600 = 0x0258 → 0.2 G.
        let data = [0xB8, 0x0B, 0x24, 0xFA, 0x58, 0x02];
        let f = scale(STATUS_READY, &data, Alignment::Identity).expect("ready");
        assert_eq!(f, [1.0, -0.5, 0.2]);
        let turned = scale(STATUS_READY, &data, Alignment::Yaw180).expect("ready");
        assert_eq!(turned, [-1.0, 0.5, 0.2]);
    }

    #[test]
    fn overflow_and_stale_samples_are_refused() {
        let data = [0; 6];
        assert_eq!(
            scale(STATUS_READY | STATUS_OVERFLOW, &data, Alignment::Identity),
            Err(MagError::Overflow)
        );
        assert_eq!(scale(0, &data, Alignment::Identity), Err(MagError::NotReady));
    }

    #[test]
    fn the_control_word_selects_8g_200hz_continuous() {
        assert_eq!((CONTROL1_VALUE >> 4) & 0b11, 0b01);
        assert_eq!((CONTROL1_VALUE >> 2) & 0b11, 0b11);
        assert_eq!(CONTROL1_VALUE & 0b11, 0b01);
    }
}
