//! Controllers: the outer loop (position → thrust and rates), the inner loop (rates → torque), and the
//! differential-flatness map they share.

pub mod flatness;
pub mod inner;
#[cfg(feature = "outer-nn")]
pub mod mlp;
pub mod mpc;
pub mod outer;
