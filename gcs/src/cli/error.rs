//! The CLI's failures and its exit codes.
//!
//! | code | meaning |
//! |---:|---|
//! | 0 | done |
//! | 1 | the vehicle refused (a command, a parameter, an upload), or did not get where `--wait` waited for |
//! | 2 | usage or input error (bad flags, a bad file, an unknown parameter, an infeasible trajectory) |
//! | 3 | link: it would not open, no vehicle, no answer after the retries, or an answer that makes no sense |

use crate::client::ClientError;
use std::process::ExitCode;

/// Why a command failed, and so its exit code.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Failure {
    /// The vehicle said no.
    Refused,
    /// The user's input is wrong.
    Input,
    /// The link failed or timed out.
    Link,
}

impl Failure {
    /// The process exit code.
    pub fn code(self) -> u8 {
        match self {
            Failure::Refused => 1,
            Failure::Input => 2,
            Failure::Link => 3,
        }
    }
    /// A stable name for JSON output.
    pub fn name(self) -> &'static str {
        match self {
            Failure::Refused => "refused",
            Failure::Input => "input",
            Failure::Link => "link",
        }
    }
}

/// A failed command: what kind, and the message for the user.
#[derive(Clone, Debug)]
pub struct CliError {
    /// Kind (exit code).
    pub failure: Failure,
    /// What went wrong, in words.
    pub message: String,
}

impl CliError {
    /// A refusal by the vehicle.
    pub fn refused(message: impl Into<String>) -> Self {
        Self { failure: Failure::Refused, message: message.into() }
    }
    /// Bad input.
    pub fn input(message: impl Into<String>) -> Self {
        Self { failure: Failure::Input, message: message.into() }
    }
    /// A link failure.
    pub fn link(message: impl Into<String>) -> Self {
        Self { failure: Failure::Link, message: message.into() }
    }
    /// The exit code.
    pub fn exit_code(&self) -> ExitCode {
        ExitCode::from(self.failure.code())
    }
}

impl From<ClientError> for CliError {
    fn from(e: ClientError) -> Self {
        CliError::link(e.to_string())
    }
}

/// The result of a command.
pub type CliResult<T = ()> = Result<T, CliError>;
