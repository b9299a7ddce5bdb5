//! What can go wrong with a log, always naming the file.

use std::path::PathBuf;
use thiserror::Error;

/// A log that could not be written or read.
#[derive(Debug, Error)]
pub enum LogError {
    /// The file could not be created, written, read or renamed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The MCAP library refused a record, or the file is not MCAP.
    #[error("{}: {}", .path.display(), mcap_why(.source))]
    Mcap {
        /// The file.
        path: PathBuf,
        /// Why.
        source: mcap::McapError,
    },
    /// A decoded channel's message could not be encoded.
    #[error("{path}: encoding {topic}: {why}")]
    Encode {
        /// The file.
        path: PathBuf,
        /// The channel.
        topic: String,
        /// Why.
        why: String,
    },
}

/// What the MCAP library's error says, with the operating system's reason for an I/O error
/// (which its own message leaves out: "No space left on device" rather than only "I/O error").
fn mcap_why(e: &mcap::McapError) -> String {
    match e {
        mcap::McapError::Io(io) => format!("{e}: {io}"),
        other => other.to_string(),
    }
}
