//! Outer-loop controllers: state + reference → collective thrust and body rates.

#[cfg(feature = "outer-geometric")]
mod geometric;

mod geometric_gains;
#[cfg(any(feature = "outer-mpctc", feature = "outer-nmpc"))]
mod mpc_controller;
mod mpc_tuning;
#[cfg(feature = "outer-nn")]
pub mod nn;

#[cfg(feature = "outer-geometric")]
pub use geometric::GeometricController;
pub use geometric_gains::GeometricGains;
#[cfg(any(feature = "outer-mpctc", feature = "outer-nmpc"))]
pub use mpc_controller::{MpcController, MpcProblem};
pub use mpc_tuning::{M7_SOLVE_US, MPC_DT_S, MpcTuning};
#[cfg(feature = "outer-nn")]
pub use nn::NnController;
