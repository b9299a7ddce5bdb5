//! State estimators.

#[cfg(feature = "estimator-truth")]
mod truth;

#[cfg(feature = "estimator-truth")]
pub use truth::TruthEstimator;
