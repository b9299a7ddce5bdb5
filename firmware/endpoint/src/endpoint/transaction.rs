//! The endpoint's side of parameter transactions ([`crate::services::param_transaction`]): the
//! command, the staged PARAM_SETs and the timeout, each refusal said in a STATUSTEXT.

use super::{Endpoint, Out};
use crate::services::param_transaction::{Action, Outcome, Refused};
use crate::services::params::value_of;
use crate::services::upload::Peer;
use crate::vehicle::Vehicle;
use cyb_core::time::TimeUs;
use cyb_params::{ParamId, SetRefused};
use cyb_protocol::MavMessage;
use cyb_protocol::dialect::{MavResult, MavSeverity, ParamTransactionTransport};

impl Endpoint {
    /// MAV_CMD_PARAM_TRANSACTION from `peer`: param1 the action, param2 the transport.
    pub(super) fn param_transaction(
        &mut self,
        now: TimeUs,
        peer: Peer,
        p: &[f32; 7],
        v: &mut Vehicle,
    ) -> MavResult {
        use MavResult as R;
        let Some(action) = Action::from_param(p[0]) else {
            self.say(
                MavSeverity::MAV_SEVERITY_WARNING,
                format_args!("param transaction: action {} is not 0 start, 1 commit or 2 cancel", p[0]),
            );
            return R::MAV_RESULT_DENIED;
        };
        if action == Action::Start
            && p[1] != ParamTransactionTransport::PARAM_TRANSACTION_TRANSPORT_PARAM as u32 as f32
        {
            self.say(
                MavSeverity::MAV_SEVERITY_WARNING,
                format_args!("param transaction: transport {} not served (only 0, PARAM_SET)", p[1]),
            );
            return R::MAV_RESULT_DENIED;
        }
        match self.transaction.act(now, peer, action, v.params_mut()) {
            Ok(Outcome::Opened) => {
                self.say(
                    MavSeverity::MAV_SEVERITY_INFO,
                    format_args!("param transaction open: sets staged until commit, reads show live values"),
                );
                R::MAV_RESULT_ACCEPTED
            }
            Ok(Outcome::Kept { .. }) | Ok(Outcome::AlreadyCommitted) => R::MAV_RESULT_ACCEPTED,
            Ok(Outcome::Committed(c)) => {
                self.say(
                    MavSeverity::MAV_SEVERITY_INFO,
                    format_args!(
                        "param transaction committed: {} changed (version {})",
                        c.changed, c.version
                    ),
                );
                if c.at_reboot > 0 {
                    self.say(
                        MavSeverity::MAV_SEVERITY_NOTICE,
                        format_args!("{} of them take effect after a reboot", c.at_reboot),
                    );
                }
                R::MAV_RESULT_ACCEPTED
            }
            Ok(Outcome::Cancelled { staged }) => {
                if staged > 0 {
                    self.say(
                        MavSeverity::MAV_SEVERITY_INFO,
                        format_args!("param transaction cancelled: {staged} staged dropped, nothing applied"),
                    );
                }
                R::MAV_RESULT_ACCEPTED
            }
            Err(Refused::Busy(owner)) => {
                self.say(
                    MavSeverity::MAV_SEVERITY_WARNING,
                    format_args!("param transaction busy: {}/{} has one open", owner.system, owner.component),
                );
                R::MAV_RESULT_TEMPORARILY_REJECTED
            }
            Err(Refused::NotOpen) => {
                self.say(
                    MavSeverity::MAV_SEVERITY_WARNING,
                    format_args!("param commit: no transaction open"),
                );
                R::MAV_RESULT_DENIED
            }
            Err(Refused::Conflict(c)) => {
                let name = c.blamed().map_or("?", ParamId::name);
                self.say(
                    MavSeverity::MAV_SEVERITY_ERROR,
                    format_args!("param commit refused, nothing applied: {name}: {c}"),
                );
                R::MAV_RESULT_DENIED
            }
        }
    }

    /// A PARAM_SET of the transaction's owner: staged, echoed with the staged value (the value it
    /// had staged, or the live one, when refused).
    pub(super) fn param_stage(&mut self, peer: Peer, name: &str, value: f32, v: &Vehicle, out: Out<'_>) {
        let Some(id) = ParamId::from_name(name) else {
            self.counters.param_refusals = self.counters.param_refusals.saturating_add(1);
            self.say(MavSeverity::MAV_SEVERITY_WARNING, format_args!("{}", SetRefused::unknown_name(name)));
            return;
        };
        if let Some(Err(refused)) = self.transaction.stage(peer, id, value) {
            self.counters.param_refusals = self.counters.param_refusals.saturating_add(1);
            self.say(MavSeverity::MAV_SEVERITY_ERROR, format_args!("{refused}"));
        }
        let mut echo = value_of(v.params(), id);
        echo.param_value = self.transaction.value_for(peer, id, v.params());
        out(&MavMessage::PARAM_VALUE(echo));
    }

    /// Drops a transaction whose owner went silent, and says so.
    pub(super) fn expire_transaction(&mut self, now: TimeUs) {
        if let Some((owner, staged)) = self.transaction.expire(now) {
            self.say(
                MavSeverity::MAV_SEVERITY_WARNING,
                format_args!(
                    "param transaction of {}/{} timed out: {staged} staged dropped, nothing applied",
                    owner.system, owner.component
                ),
            );
        }
    }
}
