//! Flight metrics: the paper's contour error and the summary statistics reported per flight.

mod chi_square;
mod estimation_error;
mod path_error;
mod stats;
mod time_lag;

pub use chi_square::{average_nees_band_95, chi_square_quantile, normal_quantile};
pub use estimation_error::{Covariance15, EstimationErrors, StateSample, attitude_error_rad};
pub use path_error::PlannedPath;
pub use stats::ErrorStats;
pub use time_lag::time_lag;
