//! Outer-loop controllers: state + reference → collective thrust and body rates.

#[cfg(feature = "outer-geometric")]
mod geometric;

#[cfg(feature = "outer-geometric")]
pub use geometric::{GeometricController, GeometricGains};
