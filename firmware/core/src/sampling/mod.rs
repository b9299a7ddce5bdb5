//! Samplers: which point of a trajectory the controller tracks now.
//!
//! - [`TimeSampler`]: by the clock alone, `t = now − start`.

mod time_sampler;

pub use time_sampler::TimeSampler;
