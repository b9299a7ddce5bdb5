//! Accepting a signed frame: its signature, and the timestamp rules that stop replays.
//!
//! A stream is one (system id, component id, link id). A signed frame is accepted when
//!
//! 1. its stream is known and its timestamp `t` is greater than the stream's last accepted one, or
//!    the stream is new and `t ≥ clock − 1 min` (the spec's rule: an old capture of a stream we
//!    have forgotten is not taken);
//! 2. `t ≤ clock + 1 min` (no timestamp far in our future, which would block the real sender's
//!    stream for as long);
//! 3. the signature matches the key.
//!
//! The timestamp checks come first, so a replay costs no hash. Only an accepted frame changes the
//! table, and the clock moves forward to its timestamp (as the spec and the C library do).
//!
//! The table holds `N` streams. A new stream takes a free slot, else the slot of a stream silent
//! for more than a minute (a replay of its frames would fail rule 1 anyway); when every slot is a
//! live stream, the new stream is refused ([`Rejected::StreamsFull`]) and the known ones go on.
//! Only frames with a valid signature reach this point, so only a key holder can fill the table.

use super::ONE_MINUTE_10US;
use super::clock::SigningClock;
use super::frame::{SignatureBlock, signature_block, signature_matches};
use super::key::SecretKey;

/// One logical stream of signed frames.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StreamId {
    /// Sender's system id.
    pub system: u32,
    /// Sender's component id.
    pub component: u8,
    /// The sender's link id.
    pub link_id: u8,
}

/// Why a signed frame was not accepted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rejected {
    /// The frame is not signed.
    Unsigned,
    /// The signature is not the key's.
    BadSignature,
    /// The timestamp is not greater than the stream's last accepted one.
    Replayed,
    /// A new stream's timestamp is more than a minute behind our clock.
    TooOld,
    /// The timestamp is more than a minute ahead of our clock.
    TooFarAhead,
    /// A new stream while every slot of the table holds a live stream.
    StreamsFull,
}

impl Rejected {
    /// A short reason, for STATUSTEXT.
    pub const fn reason(self) -> &'static str {
        match self {
            Rejected::Unsigned => "unsigned",
            Rejected::BadSignature => "bad signature",
            Rejected::Replayed => "replayed timestamp",
            Rejected::TooOld => "timestamp too old",
            Rejected::TooFarAhead => "timestamp too far ahead",
            Rejected::StreamsFull => "too many signed streams",
        }
    }
}

#[derive(Clone, Copy, Debug)]
struct Slot {
    id: StreamId,
    last_10us: u64,
}

/// The acceptance rules over a table of `N` streams (module docs).
#[derive(Clone, Debug)]
pub struct Verifier<const N: usize> {
    slots: [Option<Slot>; N],
}

impl<const N: usize> Default for Verifier<N> {
    fn default() -> Self {
        Self { slots: [None; N] }
    }
}

impl<const N: usize> Verifier<N> {
    /// Checks the whole received `frame` from `system`/`component` against `key` and `clock`;
    /// on acceptance records its timestamp and moves `clock` forward to it.
    pub fn check(
        &mut self,
        key: &SecretKey,
        frame: &[u8],
        system: u32,
        component: u8,
        clock: &mut SigningClock,
    ) -> Result<SignatureBlock, Rejected> {
        let block = signature_block(frame).ok_or(Rejected::Unsigned)?;
        let id = StreamId { system, component, link_id: block.link_id };
        let t = block.timestamp_10us;
        let now = clock.now();
        let known = self.slots.iter().position(|s| s.is_some_and(|s| s.id == id));
        match known.and_then(|i| self.slots[i]) {
            Some(s) if t <= s.last_10us => return Err(Rejected::Replayed),
            None if t.saturating_add(ONE_MINUTE_10US) < now => return Err(Rejected::TooOld),
            _ => {}
        }
        if t > now.saturating_add(ONE_MINUTE_10US) {
            return Err(Rejected::TooFarAhead);
        }
        if !signature_matches(key, frame, &block) {
            return Err(Rejected::BadSignature);
        }
        let slot = known
            .or_else(|| self.slots.iter().position(Option::is_none))
            .or_else(|| {
                self.slots
                    .iter()
                    .position(|s| s.is_some_and(|s| s.last_10us.saturating_add(ONE_MINUTE_10US) < now))
            })
            .ok_or(Rejected::StreamsFull)?;
        self.slots[slot] = Some(Slot { id, last_10us: t });
        clock.observe(t);
        Ok(block)
    }

    /// Forgets every stream (a new key).
    pub fn clear(&mut self) {
        self.slots = [None; N];
    }

    /// Streams known.
    pub fn streams(&self) -> usize {
        self.slots.iter().flatten().count()
    }
}
