//! `cyb params load` through a parameter transaction (`MAV_CMD_PARAM_TRANSACTION`): START, every
//! changed value staged with PARAM_SET (each confirmed by its echo), COMMIT. The vehicle applies
//! the whole file in one step or nothing, so any failure before the commit leaves its table as
//! it was: the load CANCELs (one best-effort send; a vehicle that misses it drops the transaction
//! after 10 s of silence) and says that nothing changed.
//!
//! The load first CANCELs (acknowledged) whatever transaction of ours the vehicle may still hold
//! from a load that was cut, so its staged values never join this one's (the vehicle keeps an
//! open transaction on a repeated START). A vehicle that answers UNSUPPORTED gets the one by one
//! load.

use super::super::error::{CliError, CliResult};
use super::super::output::Output;
use crate::client::VehicleClient;
use crate::client::params::wire_type;
use cyb_params::file::ParamEntry;
use cyb_protocol::MavMessage;
use cyb_protocol::dialect::{COMMAND_LONG_DATA, MavCmd, MavResult, ParamTransactionAction};
use std::path::Path;

/// What a transactional load did.
pub enum TxLoad {
    /// The vehicle does not serve transactions (ACK UNSUPPORTED): nothing was sent but START.
    Unsupported,
    /// Every value was staged and the commit accepted.
    Committed,
}

fn params(action: ParamTransactionAction) -> [f32; 7] {
    // param2 = PARAM_TRANSACTION_TRANSPORT_PARAM (0).
    [action as u32 as f32, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
}

/// Sends CANCEL once, without waiting for its ACK (module docs).
async fn cancel(client: &VehicleClient) {
    let Ok(target) = client.target() else { return };
    let p = params(ParamTransactionAction::PARAM_TRANSACTION_ACTION_CANCEL);
    let _ = client
        .send(MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
            param1: p[0],
            command: MavCmd::MAV_CMD_PARAM_TRANSACTION,
            target_system: target.system,
            target_component: target.component,
            ..COMMAND_LONG_DATA::default()
        }))
        .await;
}

/// Loads `order` in one transaction (module docs).
pub async fn load(
    client: &VehicleClient,
    out: &Output,
    path: &Path,
    order: &[ParamEntry],
) -> CliResult<TxLoad> {
    let file = path.display();
    let clear = client
        .command(
            MavCmd::MAV_CMD_PARAM_TRANSACTION,
            params(ParamTransactionAction::PARAM_TRANSACTION_ACTION_CANCEL),
        )
        .await
        .map_err(|e| {
            CliError::link(format!(
                "{file}: nothing changed on the vehicle: no answer to the transaction: {e}"
            ))
        })?;
    match clear.result {
        MavResult::MAV_RESULT_ACCEPTED => {}
        MavResult::MAV_RESULT_UNSUPPORTED => return Ok(TxLoad::Unsupported),
        _ => {
            return Err(CliError::refused(format!(
                "{file}: nothing changed on the vehicle: it refused the transaction ({})",
                clear.describe()
            )));
        }
    }
    let start = client
        .command(
            MavCmd::MAV_CMD_PARAM_TRANSACTION,
            params(ParamTransactionAction::PARAM_TRANSACTION_ACTION_START),
        )
        .await
        .map_err(|e| {
            CliError::link(format!(
                "{file}: nothing changed on the vehicle: the transaction did not start: {e}"
            ))
        })?;
    match start.result {
        MavResult::MAV_RESULT_ACCEPTED => {}
        MavResult::MAV_RESULT_UNSUPPORTED => return Ok(TxLoad::Unsupported),
        _ => {
            return Err(CliError::refused(format!(
                "{file}: nothing changed on the vehicle: it refused the transaction ({})",
                start.describe()
            )));
        }
    }
    let bar = out.bar(order.len() as u64, "staging");
    for e in order {
        let meta = e.id.meta();
        let r = match client.param_set(meta.name, e.value, wire_type(meta.ty.is_integer())).await {
            Ok(r) => r,
            Err(err) => {
                bar.finish_and_clear();
                cancel(client).await;
                return Err(CliError::link(format!(
                    "{file}: nothing changed on the vehicle: the load stopped at {} ({err}) before the commit; \
                     the staged values are dropped (cancelled, or by the vehicle after 10 s without us)",
                    meta.name
                )));
            }
        };
        if !r.accepted {
            bar.finish_and_clear();
            cancel(client).await;
            let why = r.texts.last().map_or("no reason given".to_string(), |t| t.text.clone());
            return Err(CliError::refused(format!(
                "{file}: nothing changed on the vehicle: it refused {} ({why}); the transaction is cancelled",
                meta.name
            )));
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    let commit = client
        .command(
            MavCmd::MAV_CMD_PARAM_TRANSACTION,
            params(ParamTransactionAction::PARAM_TRANSACTION_ACTION_COMMIT),
        )
        .await
        .map_err(|e| {
            CliError::link(format!(
                "{file}: the commit got no answer ({e}): the vehicle holds either every value of the file or \
                 none of them, never a mix; `cyb params diff {file}` tells which"
            ))
        })?;
    if !commit.accepted() {
        cancel(client).await;
        return Err(CliError::refused(format!(
            "{file}: nothing changed on the vehicle: it refused the commit ({})",
            commit.describe()
        )));
    }
    Ok(TxLoad::Committed)
}
