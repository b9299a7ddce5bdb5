//! Small numerical building blocks shared by several nodes.

mod low_pass;

pub use low_pass::LowPass3;
