//! Arm, disarm, takeoff, land, fly, hold and kill: one command each, answered by the vehicle's
//! ACK, and for takeoff, land and fly optionally followed (`--wait`) until the vehicle is there.

use super::Global;
use super::error::{CliError, CliResult};
use super::output::{Output, Tone};
use super::session;
use super::status::{Snapshot, gather};
use crate::client::VehicleClient;
use crate::client::commands::CommandReply;
use cyb_protocol::conventions::FORCE_DISARM_MAGIC;
use cyb_protocol::dialect::MavCmd;
use serde_json::json;
use std::io::{BufRead, IsTerminal, Write};
use std::time::{Duration, Instant};

/// Longest `--wait` for a takeoff or a landing.
const WAIT_PHASE: Duration = Duration::from_secs(60);
/// Longest `fly --wait` (the longest trajectory is 600 s, plus the transfer to its start).
const WAIT_TRAJECTORY: Duration = Duration::from_secs(700);
/// A heartbeat older than this means the vehicle is gone.
const HEARTBEAT_LOST: Duration = Duration::from_secs(3);

/// Sends `cmd` and turns a refusal into exit code 1.
async fn command(
    client: &VehicleClient,
    out: &Output,
    what: &str,
    cmd: MavCmd,
    params: [f32; 7],
) -> CliResult<CommandReply> {
    let reply = client.command(cmd, params).await?;
    if !reply.accepted() {
        let hint = client.signing_hint().map(|h| format!("; {h}")).unwrap_or_default();
        return Err(CliError::refused(format!("{what} refused: {}{hint}", reply.describe())));
    }
    for t in &reply.texts {
        out.note(format!("vehicle: {}", t.text));
    }
    Ok(reply)
}

fn report(out: &Output, what: &str, reply: &CommandReply, extra: serde_json::Value) {
    if out.json {
        let mut v = json!({
            "ok": true,
            "command": what,
            "result": crate::client::commands::result_name(reply.result),
            "attempts": reply.attempts,
            "round_trip_ms": reply.round_trip.as_secs_f64() * 1e3,
        });
        if let (Some(v), serde_json::Value::Object(e)) = (v.as_object_mut(), extra) {
            v.extend(e);
        }
        out.json_value(&v);
    } else {
        out.note(format!("{what}: {}", out.tone(Tone::Good, "accepted")));
    }
}

/// `cyb arm`.
pub async fn arm(g: &Global, out: &Output) -> CliResult {
    let c = session::connect(g, out).await?;
    let r =
        command(&c, out, "arm", MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
            .await?;
    report(out, "arm", &r, json!({}));
    Ok(())
}

/// `cyb disarm`.
pub async fn disarm(g: &Global, out: &Output, force: bool) -> CliResult {
    let c = session::connect(g, out).await?;
    let p2 = if force { FORCE_DISARM_MAGIC } else { 0.0 };
    let r =
        command(&c, out, "disarm", MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, [0.0, p2, 0.0, 0.0, 0.0, 0.0, 0.0])
            .await?;
    report(out, "disarm", &r, json!({ "forced": force }));
    Ok(())
}

/// `cyb takeoff [ALT]`.
pub async fn takeoff(g: &Global, out: &Output, alt: Option<f32>, wait: bool) -> CliResult {
    if let Some(a) = alt
        && !(a.is_finite() && a > 0.0)
    {
        return Err(CliError::input(format!("takeoff height {a}: must be a positive number of metres")));
    }
    let c = session::connect(g, out).await?;
    let p7 = alt.unwrap_or(f32::NAN);
    let r =
        command(&c, out, "takeoff", MavCmd::MAV_CMD_NAV_TAKEOFF, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, p7]).await?;
    if wait {
        let s = wait_phase(&c, out, "taking off", |s| s.phase() != "takeoff", WAIT_PHASE).await?;
        if s.phase() != "hover" {
            return Err(CliError::refused(format!("takeoff ended in phase {}, not hover", s.phase())));
        }
    }
    report(out, "takeoff", &r, json!({ "waited": wait }));
    Ok(())
}

/// `cyb land`.
pub async fn land(g: &Global, out: &Output, wait: bool) -> CliResult {
    let c = session::connect(g, out).await?;
    let r = command(&c, out, "land", MavCmd::MAV_CMD_NAV_LAND, [0.0; 7]).await?;
    if wait {
        wait_phase(&c, out, "landing", |s| s.phase() == "disarmed", WAIT_PHASE).await?;
    }
    report(out, "land", &r, json!({ "waited": wait }));
    Ok(())
}

/// `cyb hold`.
pub async fn hold(g: &Global, out: &Output) -> CliResult {
    let c = session::connect(g, out).await?;
    let r = command(&c, out, "hold", MavCmd::MAV_CMD_DO_PAUSE_CONTINUE, [0.0; 7]).await?;
    report(out, "hold", &r, json!({}));
    Ok(())
}

/// `cyb fly`: starts the loaded trajectory.
pub async fn fly(g: &Global, out: &Output, wait: bool) -> CliResult {
    let c = session::connect(g, out).await?;
    let r = command(&c, out, "fly", MavCmd::MAV_CMD_MISSION_START, [0.0; 7]).await?;
    if wait {
        let s = follow_trajectory(&c, out).await?;
        if s.trajectory_state().as_deref() != Some("finished") {
            return Err(CliError::refused(format!(
                "the trajectory did not finish: phase {}, trajectory {}",
                s.phase(),
                s.trajectory_state().unwrap_or_else(|| "unknown".into())
            )));
        }
    }
    report(out, "fly", &r, json!({ "waited": wait }));
    Ok(())
}

/// `cyb kill`: asks first on a terminal unless `--yes`; refuses to guess off a terminal.
pub async fn kill(g: &Global, out: &Output, yes: bool) -> CliResult {
    if !yes {
        if !std::io::stdin().is_terminal() {
            return Err(CliError::input(
                "kill stops the motors at once: confirm with --yes (stdin is not a terminal)",
            ));
        }
        eprint!("kill: stop the motors now, in any state? The vehicle falls if it is flying. [y/N] ");
        let _ = std::io::stderr().flush();
        let mut answer = String::new();
        let _ = std::io::stdin().lock().read_line(&mut answer);
        if !matches!(answer.trim(), "y" | "Y" | "yes") {
            return Err(CliError::input("kill not confirmed"));
        }
    }
    let c = session::connect(g, out).await?;
    let r =
        command(&c, out, "kill", MavCmd::MAV_CMD_DO_FLIGHTTERMINATION, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
            .await?;
    report(out, "kill", &r, json!({}));
    Ok(())
}

/// Fails when the vehicle's heartbeat stopped.
fn alive(s: &Snapshot) -> CliResult {
    match s.link.heartbeat_age(Instant::now()) {
        Some(age) if age < HEARTBEAT_LOST => Ok(()),
        age => Err(CliError::link(format!(
            "lost the vehicle: no heartbeat for {:.1} s",
            age.unwrap_or(HEARTBEAT_LOST).as_secs_f64()
        ))),
    }
}

/// Whether the snapshot's heartbeat came after `since` (the ACK): the vehicle changes mode before
/// it acknowledges and sends a heartbeat on every change, so only a later heartbeat tells the new
/// mode for sure.
fn fresh(s: &Snapshot, since: Instant) -> bool {
    s.link.heartbeat.as_ref().is_some_and(|h| h.at >= since)
}

/// Polls the snapshot until `done` (judged on a fresh heartbeat), at most `limit`.
async fn wait_phase(
    c: &VehicleClient,
    out: &Output,
    what: &str,
    done: impl Fn(&Snapshot) -> bool,
    limit: Duration,
) -> CliResult<Snapshot> {
    let spinner = out.spinner(what);
    let since = Instant::now();
    let deadline = tokio::time::Instant::now() + limit;
    loop {
        let s = gather(c, Duration::from_millis(400)).await?;
        alive(&s)?;
        spinner.set_message(format!("{what}: {}", s.phase()));
        if fresh(&s, since) && done(&s) {
            spinner.finish_and_clear();
            return Ok(s);
        }
        if tokio::time::Instant::now() > deadline {
            spinner.finish_and_clear();
            return Err(CliError::refused(format!(
                "{what}: still {} after {} s",
                s.phase(),
                limit.as_secs()
            )));
        }
    }
}

/// Follows a trajectory with a progress bar until it is no longer being flown.
async fn follow_trajectory(c: &VehicleClient, out: &Output) -> CliResult<Snapshot> {
    let bar = out.bar(1000, "trajectory");
    let since = Instant::now();
    let deadline = tokio::time::Instant::now() + WAIT_TRAJECTORY;
    loop {
        let s = gather(c, Duration::from_millis(400)).await?;
        alive(&s)?;
        if tokio::time::Instant::now() > deadline {
            return Err(CliError::refused(format!("still flying after {} s", WAIT_TRAJECTORY.as_secs())));
        }
        if !fresh(&s, since) {
            continue;
        }
        if let Some(p) = &s.progress {
            if p.duration > 0.0 {
                bar.set_position((1000.0 * (p.time / p.duration).clamp(0.0, 1.0)) as u64);
            }
            bar.set_message(format!("{:.1}/{:.1} s", p.time, p.duration));
        }
        if s.phase() != "trajectory" {
            bar.finish_and_clear();
            return Ok(s);
        }
    }
}
