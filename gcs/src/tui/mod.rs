//! The terminal ground station's pure parts: the state, the one bus into it, and the screen.
//!
//! - [`model`]: [`App`], the state: link figures, the vehicle, bounded histories, statistics, the
//!   message log, focus and overlays.
//! - [`mod@update`]: [`Msg`] in, [`Action`]s out; [`update()`] is the only function that changes the
//!   state. [`keys`] is the key map, [`prompt`] the `:` commands.
//! - [`view`]: [`render`], a pure function of the state, one file per panel.
//!
//! The loop around them (terminal, vehicle client, recorder) owns all IO: it turns every input
//! into a [`Msg`], carries out the [`Action`]s and draws after each batch.

pub mod action;
pub mod keys;
pub mod model;
pub mod prompt;
pub mod update;
pub mod view;

#[cfg(test)]
pub(crate) mod fixture;

pub use action::Action;

/// How often the loop ticks the clock and draws the screen (a replay ticks at the same rate in
/// log time).
pub const TICK: std::time::Duration = std::time::Duration::from_millis(50);
pub use model::App;
pub use update::{Msg, Reply, update};
pub use view::render;
