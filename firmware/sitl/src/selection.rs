//! Command-line names → flight-graph implementations, with errors that list what is compiled in.

use cyb_core::variants::{EstimatorKind, InnerKind, OuterKind, SelectError};

/// A bad controller or estimator name.
#[derive(Debug, thiserror::Error)]
#[error("{flag} '{name}': {reason}; this build has: {available}")]
pub struct SelectionError {
    /// The flag it came from, e.g. `--outer`.
    pub flag: &'static str,
    /// The name given.
    pub name: String,
    /// Unknown or not compiled in.
    pub reason: &'static str,
    /// The compiled-in names, comma-separated.
    pub available: String,
}

fn resolve<K: Copy>(
    flag: &'static str,
    name: &str,
    from_name: fn(&str) -> Result<K, SelectError>,
    compiled: impl Iterator<Item = &'static str>,
) -> Result<K, SelectionError> {
    from_name(name).map_err(|e| SelectionError {
        flag,
        name: name.to_string(),
        reason: match e {
            SelectError::Unknown => "no such implementation",
            SelectError::NotCompiled => "known, but not compiled into this build",
        },
        available: compiled.collect::<Vec<_>>().join(", "),
    })
}

/// Resolves `--outer`.
pub fn outer(name: &str) -> Result<OuterKind, SelectionError> {
    resolve("--outer", name, OuterKind::from_name, OuterKind::compiled().map(OuterKind::name))
}

/// Resolves `--inner`.
pub fn inner(name: &str) -> Result<InnerKind, SelectionError> {
    resolve("--inner", name, InnerKind::from_name, InnerKind::compiled().map(InnerKind::name))
}

/// Resolves `--estimator`.
pub fn estimator(name: &str) -> Result<EstimatorKind, SelectionError> {
    resolve("--estimator", name, EstimatorKind::from_name, EstimatorKind::compiled().map(EstimatorKind::name))
}
