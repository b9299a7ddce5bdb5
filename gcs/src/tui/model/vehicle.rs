//! What the vehicle is doing: its slow state messages, and its mode and phase by the client's rule
//! ([`crate::client::phase`]), from the client's last heartbeat
//! ([`LinkState::heartbeat`](crate::client::LinkState)).

pub use crate::client::phase::{Phase, armed, mode, phase};
use cyb_protocol::dialect::{CYB_CONTROLLER_STATUS_DATA, MavLandedState};

/// The latest of the vehicle's slow state messages.
#[derive(Clone, Debug, Default)]
pub struct Vehicle {
    /// Landed state (EXTENDED_SYS_STATE, 1 Hz).
    pub landed: Option<MavLandedState>,
    /// The controllers (CYB_CONTROLLER_STATUS, 20 Hz).
    pub controller: Option<CYB_CONTROLLER_STATUS_DATA>,
}
