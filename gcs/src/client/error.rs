//! What can go wrong talking to the vehicle.

use std::time::Duration;

/// A failure of the link or of a protocol exchange (a refusal by the vehicle is not an error
/// here: it is a result, returned as such).
#[derive(Debug, thiserror::Error)]
pub enum ClientError {
    /// The link could not be opened.
    #[error("{0}")]
    Link(String),
    /// The link closed.
    #[error("the link closed: {0}")]
    Closed(String),
    /// No vehicle sent a heartbeat.
    #[error("no vehicle on {link}: no heartbeat in {:.1} s", waited.as_secs_f64())]
    NoVehicle {
        /// The link.
        link: String,
        /// How long we listened.
        waited: Duration,
    },
    /// An exchange got no answer after every retry.
    #[error("{what}: no answer from the vehicle after {attempts} attempts in {:.1} s", waited.as_secs_f64())]
    Timeout {
        /// What was asked.
        what: String,
        /// How often.
        attempts: u32,
        /// From the first send to giving up.
        waited: Duration,
    },
    /// The vehicle answered something we cannot use.
    #[error("{0}")]
    Protocol(String),
}
