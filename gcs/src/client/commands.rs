//! Commands: COMMAND_LONG with retries, answered by one COMMAND_ACK.
//!
//! The client waits [`COMMAND_TIMEOUT`] for the ACK of the command it sent, and sends it again
//! with `confirmation` + 1 up to [`COMMAND_ATTEMPTS`] times; the vehicle answers a retry of a
//! command it accepted with the first ACK and does not run it again. `IN_PROGRESS` ACKs extend the
//! wait. A refusal comes with the vehicle's STATUSTEXT saying why, which is collected for
//! [`TEXT_GRACE`](super::status_text::TEXT_GRACE) after the ACK.
//!
//! With a loss `p` each way an attempt (command out, ACK back) fails with probability
//! `1 − (1 − p)²`, `0.51` at 30 %, so all [`COMMAND_ATTEMPTS`]` = 24` fail with probability
//! `0.51^24 ≈ 10⁻⁷`; on a dead link the command ends with a timeout after `24 × 0.4 s = 9.6 s`.
//! A clean link answers the first attempt, as before.

use super::status_text::{Assembler, StatusText, collect_texts};
use super::subscription::Filter;
use super::{ClientError, VehicleClient};
use cyb_protocol::dialect::{COMMAND_LONG_DATA, MavCmd, MavResult};
use cyb_protocol::{MavMessage, MessageData};
use std::time::{Duration, Instant};

/// Wait for an ACK before a retry.
pub const COMMAND_TIMEOUT: Duration = Duration::from_millis(400);
/// Sends of one command before giving up (module docs).
pub const COMMAND_ATTEMPTS: u32 = 24;

/// The vehicle's answer to a command.
#[derive(Clone, Debug)]
pub struct CommandReply {
    /// The command.
    pub command: MavCmd,
    /// The result.
    pub result: MavResult,
    /// Texts the vehicle sent meanwhile (why it refused, what it did).
    pub texts: Vec<StatusText>,
    /// How many sends it took.
    pub attempts: u32,
    /// From the first send to the ACK.
    pub round_trip: Duration,
}

impl CommandReply {
    /// Whether the vehicle accepted it.
    pub fn accepted(&self) -> bool {
        self.result == MavResult::MAV_RESULT_ACCEPTED
    }
    /// The result in words, with the vehicle's reason when it gave one.
    pub fn describe(&self) -> String {
        let result = result_name(self.result);
        match self.texts.last() {
            Some(t) => format!("{result}: {}", t.text),
            None => result.to_string(),
        }
    }
}

/// A result's short name, e.g. `DENIED`.
pub fn result_name(r: MavResult) -> &'static str {
    match r {
        MavResult::MAV_RESULT_ACCEPTED => "ACCEPTED",
        MavResult::MAV_RESULT_TEMPORARILY_REJECTED => "TEMPORARILY_REJECTED",
        MavResult::MAV_RESULT_DENIED => "DENIED",
        MavResult::MAV_RESULT_UNSUPPORTED => "UNSUPPORTED",
        MavResult::MAV_RESULT_FAILED => "FAILED",
        MavResult::MAV_RESULT_IN_PROGRESS => "IN_PROGRESS",
        MavResult::MAV_RESULT_CANCELLED => "CANCELLED",
        MavResult::MAV_RESULT_COMMAND_LONG_ONLY => "COMMAND_LONG_ONLY",
        MavResult::MAV_RESULT_COMMAND_INT_ONLY => "COMMAND_INT_ONLY",
        MavResult::MAV_RESULT_COMMAND_UNSUPPORTED_MAV_FRAME => "COMMAND_UNSUPPORTED_MAV_FRAME",
        MavResult::MAV_RESULT_NOT_IN_CONTROL => "NOT_IN_CONTROL",
    }
}

impl VehicleClient {
    /// Sends `command` with `params` (1–7) and waits for its ACK (module docs).
    pub async fn command(&self, command: MavCmd, params: [f32; 7]) -> Result<CommandReply, ClientError> {
        let target = self.target()?;
        let ids =
            vec![cyb_protocol::dialect::COMMAND_ACK_DATA::ID, cyb_protocol::dialect::STATUSTEXT_DATA::ID];
        let mut sub = self.subscribe(Filter::Ids(ids), 64).await?;
        let mut texts = Assembler::default();
        let mut collected = Vec::new();
        let start = Instant::now();
        for attempt in 0..COMMAND_ATTEMPTS {
            let m = MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
                param1: params[0],
                param2: params[1],
                param3: params[2],
                param4: params[3],
                param5: params[4],
                param6: params[5],
                param7: params[6],
                command,
                target_system: target.system,
                target_component: target.component,
                confirmation: attempt as u8,
            });
            self.send(m).await?;
            let mut deadline = tokio::time::Instant::now() + COMMAND_TIMEOUT;
            loop {
                let Ok(got) = tokio::time::timeout_at(deadline, sub.recv()).await else { break };
                let Some(incoming) = got else {
                    return Err(ClientError::Closed(self.link_state().closed.unwrap_or_default()));
                };
                match incoming.message {
                    MavMessage::STATUSTEXT(t) => collected.extend(texts.push(&t)),
                    MavMessage::COMMAND_ACK(ack) if ack.command == command => {
                        if ack.result == MavResult::MAV_RESULT_IN_PROGRESS {
                            deadline = tokio::time::Instant::now() + COMMAND_TIMEOUT;
                            continue;
                        }
                        let round_trip = start.elapsed();
                        if ack.result != MavResult::MAV_RESULT_ACCEPTED {
                            collect_texts(&mut sub, &mut texts, &mut collected).await;
                        }
                        return Ok(CommandReply {
                            command,
                            result: ack.result,
                            texts: collected,
                            attempts: attempt + 1,
                            round_trip,
                        });
                    }
                    _ => {}
                }
            }
        }
        Err(ClientError::Timeout {
            what: format!("{command:?}"),
            attempts: COMMAND_ATTEMPTS,
            waited: start.elapsed(),
        })
    }
}
