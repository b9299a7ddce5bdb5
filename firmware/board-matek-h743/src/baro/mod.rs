//! The barometer: an Infineon DPS310 on I2C2.

pub mod dps310;
