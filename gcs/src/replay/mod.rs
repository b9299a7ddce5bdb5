//! Replay of a flight log into the TUI: the log's frames, decoded once ([`timeline`]), fed to the
//! same [`App`](crate::tui::App) the live link feeds, at the pace of a [`playback`] clock that
//! pauses, seeks and changes speed.
//!
//! Time in a replay is log time: a frame logged `t` after the first arrives at `base + t`, and
//! the screen is drawn for `base + position`, so every age, rate and plot window is what it was
//! in the flight, at any speed and after any seek. The link figures are counted from the logged
//! frames by the client's own rule ([`observe`](crate::client::link_stats::observe)).

pub mod playback;
pub mod timeline;

pub use playback::Playback;
pub use timeline::{TimedFrame, Timeline};
