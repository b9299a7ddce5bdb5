//! The sending side: every outgoing frame signed with the key, when there is one.

use super::clock::SigningClock;
use super::key::SecretKey;
use crate::MavMessage;
use crate::framing::Encoder;
use mavlink_core::MAVLinkV2MessageRaw;

/// Signs what an [`Encoder`] serialises, with strictly increasing timestamps; sends unsigned
/// while it has no key.
#[derive(Clone, Debug, Default)]
pub struct Signer {
    key: Option<SecretKey>,
    link_id: u8,
    clock: SigningClock,
}

impl Signer {
    /// A signer with `key` (or none) on `link_id`.
    pub const fn new(key: Option<SecretKey>, link_id: u8) -> Self {
        Self { key, link_id, clock: SigningClock::starting_at(0) }
    }

    /// The key, if signing is on.
    pub const fn key(&self) -> Option<&SecretKey> {
        self.key.as_ref()
    }

    /// Signs with `key` from now on (`None`: unsigned). The clock is kept, so the stream never
    /// goes back.
    pub fn set_key(&mut self, key: Option<SecretKey>) {
        self.key = key;
    }

    /// Moves the clock forward to at least `t_10us` (e.g. the timestamp a key was set up with).
    pub fn observe(&mut self, t_10us: u64) {
        self.clock.observe(t_10us);
    }

    /// The last timestamp handed out [10 µs since 2015-01-01].
    pub const fn timestamp(&self) -> u64 {
        self.clock.now()
    }

    /// `message` as the encoder's next frame, signed at host time `now_10us` when there is a key.
    pub fn encode(
        &mut self,
        encoder: &mut Encoder,
        message: &MavMessage,
        now_10us: u64,
    ) -> MAVLinkV2MessageRaw {
        match &self.key {
            Some(key) => {
                let t = self.clock.next(now_10us);
                encoder.encode_signed(message, key, self.link_id, t)
            }
            None => encoder.encode(message),
        }
    }
}
