//! # cyb-core: the Cybflight flight core
//!
//! `no_std`, IO-free and heap-free. Everything that flies lives here; the board crate and the SITL host
//! only supply sensor samples and a clock, and take rotor commands back.
//!
//! Conventions, fixed for the whole crate:
//! - **World frame** is ENU (x east, y north, z up), **body frame** is FLU (x forward, y left, z up),
//!   as in ROS REP-103. Frames are part of the vector *type* ([`frames::Vec3`]), so a body-frame vector
//!   cannot be added to a world-frame one.
//! - **Time** is microseconds since boot ([`time::TimeUs`]).
//! - **Units** are SI and appear in field names (`_m`, `_mps`, `_radps`, `_n`, `_nm`).
//!
//! The flight graph, one way:
//!
//! ```text
//! sensors ─> Estimator ─> VehicleState ─┐
//! Trajectory ─> Sampler ─> Reference ───┴─> OuterController ─> ThrustRates
//!     ─> InnerController ─> Wrench ─> Allocation ─> RotorCommands
//! ```
#![no_std]
#![forbid(unsafe_code)]

pub mod allocation;
pub mod control;
pub mod estimation;
pub mod frames;
pub mod geodesy;
pub mod graph;
pub mod math;
pub mod sampling;
pub mod scheduler;
pub mod sensors;
pub mod supervisor;
pub mod time;
pub mod trajectory;
pub mod types;
pub mod variants;
pub mod vehicle;
