//! # cyb-gcs: the `cyb` ground station
//!
//! - [`link`]: link strings and the transports behind them (UDP, TCP, serial).
//! - [`client`]: the vehicle client, one task that owns the link, and the async protocols on it
//!   (commands, parameters, trajectory upload, telemetry subscriptions).
//! - [`cli`]: the `cyb` command line on top of the client.
//! - [`plot`]: figures of flight logs (`cyb log plot`).
//! - [`rerun`]: flights in the Rerun viewer, from a log or live (the `rerun` feature).
//!
//! - [`tui`]: the terminal ground station, a pure state and view around the client.
//! - [`recorder`]: flight logs of a live link; [`replay`]: a log fed back into the TUI.

pub mod cli;
pub mod client;
pub mod link;
pub mod param_text;
pub mod plot;
pub mod recorder;
pub mod replay;
pub mod rerun;
pub mod tui;
