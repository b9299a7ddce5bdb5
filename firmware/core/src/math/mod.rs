//! Small numerical building blocks shared by several nodes.

mod angle;
mod butterworth;
mod low_pass;

pub use angle::wrap_angle_rad;
pub use butterworth::Butterworth2;
pub use low_pass::LowPass3;
