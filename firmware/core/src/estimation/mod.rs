//! State estimators.

#[cfg(feature = "estimator-eskf")]
pub mod eskf;
#[cfg(feature = "estimator-truth")]
mod truth;

#[cfg(feature = "estimator-eskf")]
pub use eskf::{Eskf, EskfConfig, EskfDiagnostics, EskfHealth, ImuCounters, SourceCounters};
#[cfg(feature = "estimator-truth")]
pub use truth::TruthEstimator;
