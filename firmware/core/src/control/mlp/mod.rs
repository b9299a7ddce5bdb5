//! Fixed-size multilayer perceptrons: dense layers whose sizes are const generics, so a network is
//! plain arrays (no heap, no run-time shapes) and its forward pass is a few loops of
//! multiply-adds.
//!
//! The learned outer controller ([`crate::control::outer::NnController`]) is the user; the module
//! knows nothing of flight.

mod activation;
mod dense;
mod network;

pub use activation::Activation;
pub use dense::Dense;
pub use network::Mlp;
