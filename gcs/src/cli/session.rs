//! Connecting: open the link, start the client, wait for the vehicle's heartbeat (with a spinner),
//! and the few reads most commands share.

use super::Global;
use super::error::{CliError, CliResult};
use super::output::Output;
use crate::client::{ClientConfig, VehicleClient};
use cyb_protocol::dialect::{COMMAND_LONG_DATA, HEARTBEAT_DATA, MavCmd};
use cyb_protocol::{MavMessage, MessageData};
use std::time::Duration;

/// How long to listen for other vehicles after the first one answered.
const OTHERS_GRACE: Duration = Duration::from_millis(100);

/// A connected client (the vehicle has sent a heartbeat).
pub async fn connect(g: &Global, out: &Output) -> CliResult<VehicleClient> {
    connect_with(g, out, true).await
}

/// As [`connect`]; with `verify` and `--key`, the vehicle's frames must be signed with the key
/// (without `verify` they are only signed by us, for `cyb signing setup`).
pub async fn connect_with(g: &Global, out: &Output, verify: bool) -> CliResult<VehicleClient> {
    let mut config = ClientConfig::new(g.link.clone());
    config.system_id = g.sysid;
    config.key = g.key.as_ref().map(|k| k.key);
    config.verify = if verify { config.key } else { None };
    let timeout = Duration::from_secs_f64(g.timeout);
    let link = g.link.to_string();
    let spinner = out.spinner(&format!("waiting for a heartbeat on {link}"));
    let start = tokio::time::Instant::now();
    let opened = tokio::time::timeout(timeout, VehicleClient::connect(config)).await;
    let client = match opened {
        Ok(Ok(c)) => c,
        Ok(Err(e)) => return Err(CliError::link(e.to_string())),
        Err(_) => return Err(CliError::link(format!("link '{link}': not open after {:.1} s", g.timeout))),
    };
    // One budget for opening the link and hearing the vehicle.
    let target = client.wait_vehicle(timeout.saturating_sub(start.elapsed())).await;
    spinner.finish_and_clear();
    let target = target.map_err(|e| {
        let state = client.link_state();
        let others = state.other_systems;
        if let Some(k) = g.key.as_ref().filter(|_| state.unauthenticated > 0 && verify) {
            return CliError::link(format!(
                "{e}; {} frames were not signed with the key in {} (is signing on at the vehicle? `cyb signing setup`)",
                state.unauthenticated,
                k.path.display()
            ));
        }
        match (g.sysid, others.is_empty()) {
            (Some(s), false) => CliError::link(format!(
                "{e}; heard system(s) {}, but not --sysid {s}",
                others.iter().map(u32::to_string).collect::<Vec<_>>().join(", ")
            )),
            _ => CliError::from(e),
        }
    })?;
    if g.sysid.is_none() {
        // Any other vehicle on the link answers a broadcast request within a few milliseconds.
        let ask = MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
            command: MavCmd::MAV_CMD_REQUEST_MESSAGE,
            param1: HEARTBEAT_DATA::ID as f32,
            ..Default::default()
        });
        client.send(ask).await?;
        tokio::time::sleep(OTHERS_GRACE).await;
    }
    let others = client.link_state().other_systems;
    if g.sysid.is_none() && !others.is_empty() {
        out.warn(format!(
            "several systems on the link ({} and {}); talking to {} (pick one with --sysid)",
            target.system,
            others.iter().map(u32::to_string).collect::<Vec<_>>().join(", "),
            target.system
        ));
    }
    Ok(client)
}
