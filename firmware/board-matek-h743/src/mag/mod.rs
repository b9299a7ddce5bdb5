//! The magnetometer: a QST QMC5883L in the GPS-and-compass module on I2C1 (for example MATEK's
//! M10Q-5883).

pub mod qmc5883l;
