//! Parameter transactions (`MAV_CMD_PARAM_TRANSACTION`): a table is loaded all or nothing.
//!
//! - START (param1 = 0, param2 = transport PARAM) opens a transaction for the sender. Only one is
//!   open at a time: a START from another peer is refused while one is. A repeated START from the
//!   owner keeps the transaction and what it staged (a lossy link repeats commands).
//! - While open, the owner's PARAM_SETs are checked alone (finite, range, integer) and staged
//!   ([`StagedValues`]), not applied; each is echoed with a PARAM_VALUE of the staged value. Other
//!   peers' sets, and every read (PARAM_REQUEST_READ / LIST), see the live table.
//! - COMMIT checks the live table with every staged value laid over it as a whole and applies it
//!   in one version step, or refuses all of it naming the parameter in conflict. Either way the
//!   transaction is closed. A repeated COMMIT from the peer whose commit succeeded, within
//!   [`REPEAT_WINDOW_US`], is accepted again without doing anything.
//! - CANCEL drops what was staged. With nothing open from the sender it is accepted (nothing to
//!   drop); it is refused for another peer's transaction.
//! - A transaction whose owner sent nothing (any message) for [`TRANSACTION_TIMEOUT_US`] is dropped.

use crate::services::command_cache::REPEAT_WINDOW_US;
use crate::services::upload::Peer;
use cyb_core::time::TimeUs;
use cyb_params::{Committed, Conflict, ParamId, ParamTable, SetRefused, StagedValues};

/// Silence from the owner after which its transaction is dropped [µs]: longer than the ground
/// station's retry span of one message (`cyb` retries a set for about 5 s).
pub const TRANSACTION_TIMEOUT_US: u64 = 10_000_000;

/// PARAM_TRANSACTION_ACTION, from a command's param1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// Open a transaction.
    Start,
    /// Apply what was staged.
    Commit,
    /// Drop what was staged.
    Cancel,
}

impl Action {
    /// The action whose number `p` is (exactly 0, 1 or 2).
    pub fn from_param(p: f32) -> Option<Self> {
        match p {
            0.0 => Some(Self::Start),
            1.0 => Some(Self::Commit),
            2.0 => Some(Self::Cancel),
            _ => None,
        }
    }
}

/// What an action did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Outcome {
    /// A transaction was opened.
    Opened,
    /// A repeated START: the open transaction was kept, with `staged` values.
    Kept {
        /// Values staged so far.
        staged: usize,
    },
    /// The staged values were applied.
    Committed(Committed),
    /// A repeated COMMIT of one that succeeded: nothing done.
    AlreadyCommitted,
    /// The staged values were dropped (`staged` of them; 0 when nothing was open).
    Cancelled {
        /// Values dropped.
        staged: usize,
    },
}

/// Why an action was refused.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Refused {
    /// Another peer's transaction is open.
    Busy(Peer),
    /// COMMIT with no transaction open from this peer.
    NotOpen,
    /// The staged values conflict; nothing was applied and the transaction is closed.
    Conflict(Conflict),
}

#[derive(Clone, Debug)]
struct Open {
    owner: Peer,
    staged: StagedValues,
    heard: TimeUs,
}

/// The transaction state (module docs).
#[derive(Clone, Debug, Default)]
pub struct ParamTransaction {
    open: Option<Open>,
    last_commit: Option<(Peer, TimeUs)>,
}

impl ParamTransaction {
    /// The peer whose transaction is open.
    pub fn owner(&self) -> Option<Peer> {
        self.open.as_ref().map(|o| o.owner)
    }

    /// True when `peer` has a transaction open (its PARAM_SETs are staged).
    pub fn owned_by(&self, peer: Peer) -> bool {
        self.owner() == Some(peer)
    }

    /// Notes a message from `peer`: the owner's keep its transaction alive.
    pub fn heard(&mut self, now: TimeUs, peer: Peer) {
        if let Some(o) = self.open.as_mut().filter(|o| o.owner == peer) {
            o.heard = now;
        }
    }

    /// Drops a transaction whose owner has been silent too long; returns its owner and how many
    /// values it had staged.
    pub fn expire(&mut self, now: TimeUs) -> Option<(Peer, usize)> {
        let o = self.open.as_ref()?;
        if now.0.saturating_sub(o.heard.0) <= TRANSACTION_TIMEOUT_US {
            return None;
        }
        let o = self.open.take()?;
        Some((o.owner, o.staged.len()))
    }

    /// Stages a set of the owner's (see [`StagedValues::stage`]); `None` when `peer` owns no
    /// transaction.
    pub fn stage(&mut self, peer: Peer, id: ParamId, value: f32) -> Option<Result<f32, SetRefused>> {
        let o = self.open.as_mut().filter(|o| o.owner == peer)?;
        Some(o.staged.stage(id, value))
    }

    /// The value `peer` sees for `id` in its transaction: staged, else live.
    pub fn value_for(&self, peer: Peer, id: ParamId, table: &ParamTable) -> f32 {
        self.open
            .as_ref()
            .filter(|o| o.owner == peer)
            .and_then(|o| o.staged.get(id))
            .unwrap_or_else(|| table.get(id))
    }

    /// Runs `action` for `peer` (module docs).
    pub fn act(
        &mut self,
        now: TimeUs,
        peer: Peer,
        action: Action,
        table: &mut ParamTable,
    ) -> Result<Outcome, Refused> {
        if let Some(o) = self.open.as_ref()
            && o.owner != peer
        {
            return Err(Refused::Busy(o.owner));
        }
        match action {
            Action::Start => {
                self.last_commit = None;
                if let Some(o) = self.open.as_ref() {
                    return Ok(Outcome::Kept { staged: o.staged.len() });
                }
                self.open = Some(Open { owner: peer, staged: StagedValues::default(), heard: now });
                Ok(Outcome::Opened)
            }
            Action::Commit => {
                let Some(o) = self.open.take() else {
                    let repeat = self
                        .last_commit
                        .is_some_and(|(p, at)| p == peer && now.0.saturating_sub(at.0) <= REPEAT_WINDOW_US);
                    return if repeat { Ok(Outcome::AlreadyCommitted) } else { Err(Refused::NotOpen) };
                };
                let done = table.commit(&o.staged).map_err(Refused::Conflict)?;
                self.last_commit = Some((peer, now));
                Ok(Outcome::Committed(done))
            }
            Action::Cancel => {
                Ok(Outcome::Cancelled { staged: self.open.take().map_or(0, |o| o.staged.len()) })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cyb_core::vehicle::VehicleParams;
    use cyb_params::ParamId as P;

    const GCS: Peer = Peer { system: 255, component: 190 };
    const OTHER: Peer = Peer { system: 254, component: 190 };

    fn table() -> ParamTable {
        ParamTable::new(&VehicleParams::reference())
    }

    #[test]
    fn staged_sets_change_nothing_live_until_the_commit_applies_them_all() {
        let (mut t, mut x) = (table(), ParamTransaction::default());
        assert_eq!(x.act(TimeUs(0), GCS, Action::Start, &mut t), Ok(Outcome::Opened));
        assert_eq!(x.stage(GCS, P::IndiRateKx, 100.0), Some(Ok(100.0)));
        assert_eq!(x.stage(GCS, P::PidRatePx, 12.0), Some(Ok(12.0)));
        assert_eq!(x.stage(OTHER, P::PidRatePx, 13.0), None, "another peer's sets are not staged");
        assert_eq!((t.get(P::IndiRateKx), t.version()), (120.0, 0));
        assert_eq!(x.value_for(GCS, P::IndiRateKx, &t), 100.0);
        assert_eq!(x.value_for(OTHER, P::IndiRateKx, &t), 120.0);
        let r = x.act(TimeUs(1), GCS, Action::Commit, &mut t);
        assert!(matches!(r, Ok(Outcome::Committed(Committed { changed: 2, version: 1, .. }))), "{r:?}");
        assert_eq!((t.get(P::IndiRateKx), t.get(P::PidRatePx)), (100.0, 12.0));
        assert_eq!(x.owner(), None);
    }

    #[test]
    fn a_conflicting_commit_applies_nothing_and_closes() {
        let (mut t, mut x) = (table(), ParamTransaction::default());
        t.set(P::IndiSyncHz, 200.0).unwrap();
        let before = t.clone();
        x.act(TimeUs(0), GCS, Action::Start, &mut t).unwrap();
        x.stage(GCS, P::PidRatePx, 12.0);
        x.stage(GCS, P::LoopInnerHz, 250.0);
        let r = x.act(TimeUs(1), GCS, Action::Commit, &mut t);
        assert!(matches!(r, Err(Refused::Conflict(c)) if c.blamed() == Some(P::IndiSyncHz)), "{r:?}");
        assert_eq!(t, before);
        assert_eq!(x.act(TimeUs(2), GCS, Action::Commit, &mut t), Err(Refused::NotOpen));
    }

    #[test]
    fn cancel_and_timeout_drop_the_staged_values() {
        let (mut t, mut x) = (table(), ParamTransaction::default());
        let before = t.clone();
        x.act(TimeUs(0), GCS, Action::Start, &mut t).unwrap();
        x.stage(GCS, P::PidRatePx, 12.0);
        assert_eq!(x.act(TimeUs(1), GCS, Action::Cancel, &mut t), Ok(Outcome::Cancelled { staged: 1 }));
        assert_eq!(x.act(TimeUs(2), GCS, Action::Commit, &mut t), Err(Refused::NotOpen));
        x.act(TimeUs(10), GCS, Action::Start, &mut t).unwrap();
        x.stage(GCS, P::PidRatePx, 12.0);
        x.heard(TimeUs(5_000_000), GCS);
        x.heard(TimeUs(14_000_000), OTHER);
        assert_eq!(x.expire(TimeUs(15_000_000)), None, "the owner was heard at 5 s");
        assert_eq!(x.expire(TimeUs(15_000_001)), Some((GCS, 1)));
        assert_eq!(x.act(TimeUs(15_000_002), GCS, Action::Commit, &mut t), Err(Refused::NotOpen));
        assert_eq!(t, before);
    }

    #[test]
    fn another_peer_is_refused_while_one_is_open() {
        let (mut t, mut x) = (table(), ParamTransaction::default());
        x.act(TimeUs(0), GCS, Action::Start, &mut t).unwrap();
        for a in [Action::Start, Action::Commit, Action::Cancel] {
            assert_eq!(x.act(TimeUs(1), OTHER, a, &mut t), Err(Refused::Busy(GCS)), "{a:?}");
        }
        assert_eq!(x.owner(), Some(GCS));
    }

    #[test]
    fn repeated_start_and_commit_are_idempotent() {
        let (mut t, mut x) = (table(), ParamTransaction::default());
        x.act(TimeUs(0), GCS, Action::Start, &mut t).unwrap();
        x.stage(GCS, P::PidRatePx, 12.0);
        assert_eq!(x.act(TimeUs(1), GCS, Action::Start, &mut t), Ok(Outcome::Kept { staged: 1 }));
        assert!(matches!(x.act(TimeUs(2), GCS, Action::Commit, &mut t), Ok(Outcome::Committed(_))));
        assert_eq!(x.act(TimeUs(3), GCS, Action::Commit, &mut t), Ok(Outcome::AlreadyCommitted));
        assert_eq!(t.version(), 1, "applied once");
        assert_eq!(x.act(TimeUs(3), OTHER, Action::Commit, &mut t), Err(Refused::NotOpen));
        let late = TimeUs(3 + REPEAT_WINDOW_US);
        assert_eq!(x.act(late, GCS, Action::Commit, &mut t), Err(Refused::NotOpen));
    }

    #[test]
    fn only_exact_action_numbers_are_actions() {
        assert_eq!(Action::from_param(1.0), Some(Action::Commit));
        assert_eq!(Action::from_param(0.5), None);
        assert_eq!(Action::from_param(f32::NAN), None);
    }
}
