//! The learned outer controller (`nn`): a multilayer perceptron trained to imitate MPCTC, behind
//! the same [`crate::graph::OuterController`] interface as every other outer loop, so perception,
//! estimation and the inner loop do not know which one flies.
//!
//! - [`features`]: the input, in a frame invariant to position and yaw.
//! - [`policy_file`]: the weights as data (postcard, a checked header, a CRC).
//! - [`baked`]: the policy compiled into the firmware, checked at build time.
//! - [`controller`]: the outer loop and its guards.
//!
//! Training: `cyb-nn train` (tools/, docs/nn.md).

mod baked;
mod controller;
pub mod features;
mod policy_file;

pub use baked::{BAKED_POLICY, baked_policy};
pub use controller::NnController;
pub use policy_file::{
    FORMAT_VERSION, HIDDEN1, HIDDEN2, LAYER_SIZES, MAGIC, MAX_FILE_BYTES, NnPolicy, PARAMETERS, PolicyError,
    PolicyHeader, PolicyNet, Prior, TENSOR_NAMES, crc32,
};
