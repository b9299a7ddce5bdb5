//! Flight metrics: the paper's contour error and the summary statistics reported per flight.

mod path_error;
mod stats;

pub use path_error::PlannedPath;
pub use stats::ErrorStats;
