//! Samplers: which point of a trajectory the controller tracks now.
//!
//! - [`TimeSampler`]: by the clock alone, `t = now − start`.
//! - [`SpatialSampler`]: the nearest point of the path, with monotone, bounded progress.

mod spatial_sampler;
mod time_sampler;

pub use spatial_sampler::{SpatialSampler, SpatialSamplerConfig};
pub use time_sampler::TimeSampler;
