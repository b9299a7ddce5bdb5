//! The inertial sensor: an ICM-42688-P on SPI1.

pub mod icm42688;
