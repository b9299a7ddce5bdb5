//! One state machine per microservice.

pub mod command_cache;
pub mod external_pose;
pub mod param_transaction;
pub mod params;
pub mod signing;
pub mod status_text;
pub mod streams;
pub mod upload;
#[cfg(test)]
mod upload_tests;
