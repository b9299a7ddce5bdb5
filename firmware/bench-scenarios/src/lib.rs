//! # cyb-bench-scenarios: what the cost benchmarks measure
//!
//! The host tables (`cyb-bench-eskf`, `cyb-bench-inner`, `cyb-bench-nn`) and the Cortex-M7 counts (`cyb-m7-bench`)
//! feed the flight core the same inputs, defined once here, so their rows can be read side by side.
//! `no_std` and heap-free, like the core.

#![no_std]
#![forbid(unsafe_code)]

pub mod estimator;
pub mod inner;
pub mod outer;
