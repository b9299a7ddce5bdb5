//! # cyb-gcs: the `cyb` ground station
//!
//! - [`link`]: link strings and the transports behind them (UDP, TCP, serial).
//! - [`client`]: the vehicle client, one task that owns the link, and the async protocols on it
//!   (commands, parameters, trajectory upload, telemetry subscriptions).
//! - [`cli`]: the `cyb` command line on top of the client.
//! - [`rerun`]: flights in the Rerun viewer, from a log or live (the `rerun` feature).
//!
//! The TUI (a later issue) shares the client.

pub mod cli;
pub mod client;
pub mod link;
pub mod param_text;
pub mod recorder;
pub mod rerun;
pub mod tui;
