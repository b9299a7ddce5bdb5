//! Who may change the vehicle: MAVLink 2 signing at the endpoint (docs/signing.md).
//!
//! Without a key every message is taken, signed or not, as before. Once a key is provisioned:
//!
//! - a signed frame must pass [`Verifier`] (the key, the per-stream timestamp rule, the one-minute
//!   window of the clock), whatever it carries;
//! - an unsigned frame is taken only when it is a read ([`Access::Read`]) and the policy is
//!   [`SigningPolicy::ReadsUnsigned`]; everything else (commands, parameter sets, the trajectory
//!   upload, SET_MODE, any message this table does not list as a read) is refused.
//!
//! SETUP_SIGNING ([`Signing::setup`]) is taken on a trusted link (the board's USB serial, the
//! SITL's pseudo-terminal), or on any link when signed with the current key (rotating or clearing
//! it); never while armed. An all-zero key with timestamp 0 switches signing off.
//!
//! Refusals are counted ([`SigningCounters`]); they are said at most once per
//! [`REFUSAL_TEXT_INTERVAL_US`], with the number said nothing about since, so a flood of forged
//! frames cannot flood the link with STATUSTEXTs.

use cyb_core::time::TimeUs;
use cyb_protocol::MavMessage;
use cyb_protocol::dialect::{MavCmd, SETUP_SIGNING_DATA};
use cyb_protocol::signing::{
    Rejected, SecretKey, SignatureBlock, SigningClock, TIMESTAMP_MAX, Verifier, signature_block,
};

/// Signed streams the vehicle tracks (sender system, component and link id).
pub const SIGNING_STREAMS: usize = 8;

/// Shortest interval between two STATUSTEXTs about refused frames [µs].
pub const REFUSAL_TEXT_INTERVAL_US: u64 = 1_000_000;

/// Most replies (COMMAND_ACK, PARAM_VALUE) to refused frames per [`REFUSAL_TEXT_INTERVAL_US`]:
/// an honest sender without the key learns it was refused, a flood gets no echo beyond this.
pub const REFUSAL_REPLIES_PER_INTERVAL: u32 = 10;

/// Which unsigned frames a keyed vehicle still takes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SigningPolicy {
    /// Reads ([`Access::Read`]) unsigned too: a ground station without the key can watch.
    #[default]
    ReadsUnsigned,
    /// Nothing unsigned.
    AllSigned,
}

/// What a message may do to the vehicle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    /// It asks for telemetry or parameters, or says the ground station is there.
    Read,
    /// It changes state (every message not listed as a read).
    Change,
}

/// The access of `msg` (module docs). A whitelist: what is not a read is a change.
pub fn access_of(msg: &MavMessage) -> Access {
    #[allow(deprecated)]
    let read_command = |c: MavCmd| {
        matches!(
            c,
            MavCmd::MAV_CMD_REQUEST_MESSAGE
                | MavCmd::MAV_CMD_SET_MESSAGE_INTERVAL
                | MavCmd::MAV_CMD_GET_MESSAGE_INTERVAL
                | MavCmd::MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES
        )
    };
    match msg {
        MavMessage::HEARTBEAT(_)
        | MavMessage::PARAM_REQUEST_LIST(_)
        | MavMessage::PARAM_REQUEST_READ(_)
        | MavMessage::MISSION_REQUEST_LIST(_)
        | MavMessage::TIMESYNC(_) => Access::Read,
        MavMessage::COMMAND_LONG(m) if read_command(m.command) => Access::Read,
        MavMessage::COMMAND_INT(m) if read_command(m.command) => Access::Read,
        _ => Access::Change,
    }
}

/// What became of received frames.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SigningCounters {
    /// Signed frames accepted.
    pub accepted_signed: u32,
    /// Unsigned frames taken under the policy (reads while keyed).
    pub accepted_unsigned_reads: u32,
    /// Unsigned frames refused.
    pub refused_unsigned: u32,
    /// Frames whose signature is not the key's.
    pub refused_bad_signature: u32,
    /// Frames refused by the timestamp rules (replayed, too old, too far ahead).
    pub refused_timestamp: u32,
    /// New streams refused because the table was full of live ones.
    pub refused_streams_full: u32,
    /// SETUP_SIGNING taken.
    pub setups: u32,
    /// SETUP_SIGNING refused.
    pub setups_refused: u32,
}

impl SigningCounters {
    /// Every refused frame.
    pub fn refused(&self) -> u32 {
        self.refused_unsigned
            .saturating_add(self.refused_bad_signature)
            .saturating_add(self.refused_timestamp)
            .saturating_add(self.refused_streams_full)
    }
}

/// How a frame passed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Admitted {
    /// No key: signing is off.
    Open,
    /// Signed with the key, fresh.
    Signed(SignatureBlock),
    /// Unsigned read under [`SigningPolicy::ReadsUnsigned`].
    UnsignedRead,
}

/// A key to store, or the stored key to erase (the host persists it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct KeyChange {
    /// The new key; `None`: signing off.
    pub key: Option<SecretKey>,
    /// The signing clock when it changed [10 µs since 2015-01-01].
    pub timestamp_10us: u64,
}

/// Why a SETUP_SIGNING was not taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SetupRefused {
    /// Neither on a trusted link nor signed with the current key.
    Untrusted,
    /// The vehicle is armed.
    Armed,
    /// An all-zero key with a timestamp (only timestamp 0 clears), a key with timestamp 0, or a
    /// timestamp beyond 48 bits.
    Malformed(&'static str),
}

impl core::fmt::Display for SetupRefused {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SetupRefused::Untrusted => {
                f.write_str("not on a trusted link and not signed with the current key")
            }
            SetupRefused::Armed => f.write_str("armed"),
            SetupRefused::Malformed(why) => f.write_str(why),
        }
    }
}

/// The endpoint's signing state (module docs).
#[derive(Clone, Debug, Default)]
pub struct Signing {
    key: Option<SecretKey>,
    policy: SigningPolicy,
    verifier: Verifier<SIGNING_STREAMS>,
    clock: SigningClock,
    counters: SigningCounters,
    change: Option<KeyChange>,
    last_text_at: Option<TimeUs>,
    unsaid: u32,
    reply_window_at: Option<TimeUs>,
    replies_in_window: u32,
}

impl Signing {
    /// No key yet, under `policy`.
    pub fn new(policy: SigningPolicy) -> Self {
        Self { policy, ..Self::default() }
    }

    /// Installs a stored key at boot (no [`KeyChange`] is reported for it); `timestamp_10us` is
    /// the stored clock.
    pub fn provision(&mut self, key: Option<SecretKey>, timestamp_10us: u64) {
        self.key = key.filter(|k| !k.is_zero());
        self.verifier.clear();
        self.clock.observe(timestamp_10us);
    }

    /// The key, when signing is on.
    pub fn key(&self) -> Option<&SecretKey> {
        self.key.as_ref()
    }

    /// The policy for unsigned frames.
    pub fn policy(&self) -> SigningPolicy {
        self.policy
    }

    /// Moves the signing clock forward to the host's time [10 µs since 2015-01-01].
    pub fn observe_clock(&mut self, t_10us: u64) {
        self.clock.observe(t_10us);
    }

    /// The signing clock [10 µs since 2015-01-01].
    pub fn clock_10us(&self) -> u64 {
        self.clock.now()
    }

    /// What became of received frames.
    pub fn counters(&self) -> SigningCounters {
        self.counters
    }

    /// The key change a SETUP_SIGNING made since the last call, for the host to store and to sign
    /// with.
    pub fn take_key_change(&mut self) -> Option<KeyChange> {
        self.change.take()
    }

    /// Whether the frame `raw` (as received; `None` when the host has no bytes, taken as
    /// unsigned) from `system`/`component` carrying `msg` may be handled.
    pub fn admit(
        &mut self,
        raw: Option<&[u8]>,
        system: u32,
        component: u8,
        msg: &MavMessage,
    ) -> Result<Admitted, Rejected> {
        let Some(key) = self.key else {
            return Ok(Admitted::Open);
        };
        let signed = raw.filter(|r| signature_block(r).is_some());
        match signed {
            Some(raw) => match self.verifier.check(&key, raw, system, component, &mut self.clock) {
                Ok(block) => {
                    self.counters.accepted_signed = self.counters.accepted_signed.saturating_add(1);
                    Ok(Admitted::Signed(block))
                }
                Err(why) => {
                    let c = &mut self.counters;
                    let n = match why {
                        Rejected::BadSignature => &mut c.refused_bad_signature,
                        Rejected::StreamsFull => &mut c.refused_streams_full,
                        Rejected::Unsigned => &mut c.refused_unsigned,
                        Rejected::Replayed | Rejected::TooOld | Rejected::TooFarAhead => {
                            &mut c.refused_timestamp
                        }
                    };
                    *n = n.saturating_add(1);
                    Err(why)
                }
            },
            None if self.policy == SigningPolicy::ReadsUnsigned && access_of(msg) == Access::Read => {
                self.counters.accepted_unsigned_reads =
                    self.counters.accepted_unsigned_reads.saturating_add(1);
                Ok(Admitted::UnsignedRead)
            }
            // SETUP_SIGNING on a trusted link is the way back in after a lost key; its own rules
            // decide (`setup`).
            None if matches!(msg, MavMessage::SETUP_SIGNING(_)) => Ok(Admitted::UnsignedRead),
            None => {
                self.counters.refused_unsigned = self.counters.refused_unsigned.saturating_add(1);
                Err(Rejected::Unsigned)
            }
        }
    }

    /// SETUP_SIGNING: sets, rotates or clears the key (module docs). `admitted` is how its frame
    /// passed [`Signing::admit`].
    pub fn setup(
        &mut self,
        m: &SETUP_SIGNING_DATA,
        admitted: Admitted,
        trusted_link: bool,
        armed: bool,
    ) -> Result<KeyChange, SetupRefused> {
        let r = self.check_setup(m, admitted, trusted_link, armed);
        match r {
            Ok(change) => {
                self.key = change.key;
                self.verifier.clear();
                self.change = Some(change);
                self.counters.setups = self.counters.setups.saturating_add(1);
            }
            Err(_) => self.counters.setups_refused = self.counters.setups_refused.saturating_add(1),
        }
        r
    }

    fn check_setup(
        &mut self,
        m: &SETUP_SIGNING_DATA,
        admitted: Admitted,
        trusted_link: bool,
        armed: bool,
    ) -> Result<KeyChange, SetupRefused> {
        let by_key_holder = matches!(admitted, Admitted::Signed(_));
        if !trusted_link && !by_key_holder {
            return Err(SetupRefused::Untrusted);
        }
        if armed {
            return Err(SetupRefused::Armed);
        }
        let key = SecretKey::new(m.secret_key);
        let t = m.initial_timestamp;
        if t > TIMESTAMP_MAX {
            return Err(SetupRefused::Malformed("initial_timestamp beyond 48 bits"));
        }
        match (key.is_zero(), t == 0) {
            (true, true) => Ok(KeyChange { key: None, timestamp_10us: self.clock.now() }),
            (true, false) => {
                Err(SetupRefused::Malformed("an all-zero key clears signing only with initial_timestamp 0"))
            }
            (false, true) => {
                Err(SetupRefused::Malformed("initial_timestamp 0 with a key (the sender's clock is needed)"))
            }
            (false, false) => {
                self.clock.observe(t);
                Ok(KeyChange { key: Some(key), timestamp_10us: self.clock.now() })
            }
        }
    }

    /// Whether a refusal may be said now; when it may, also the number of refusals not said since
    /// the last text. Counts the ones it keeps quiet about.
    pub fn may_say_refusal(&mut self, now: TimeUs) -> Option<u32> {
        let due = self.last_text_at.is_none_or(|t| now.0.saturating_sub(t.0) >= REFUSAL_TEXT_INTERVAL_US);
        if due {
            self.last_text_at = Some(now);
            Some(core::mem::take(&mut self.unsaid))
        } else {
            self.unsaid = self.unsaid.saturating_add(1);
            None
        }
    }

    /// Whether a refused frame may still get its reply in this interval (counts it).
    pub fn may_reply_to_refusal(&mut self, now: TimeUs) -> bool {
        let new_window =
            self.reply_window_at.is_none_or(|t| now.0.saturating_sub(t.0) >= REFUSAL_TEXT_INTERVAL_US);
        if new_window {
            self.reply_window_at = Some(now);
            self.replies_in_window = 0;
        }
        self.replies_in_window = self.replies_in_window.saturating_add(1);
        self.replies_in_window <= REFUSAL_REPLIES_PER_INTERVAL
    }
}
