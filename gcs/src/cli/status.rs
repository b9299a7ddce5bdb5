//! `cyb status`, and the vehicle snapshot other commands wait on.
//!
//! The phase is the one word a script needs, by the rule of [`crate::client::phase`].

use super::Global;
use super::error::CliResult;
use super::output::{Output, Tone};
use super::session;
use crate::client::phase;
use crate::client::{Filter, LinkState, VehicleClient};
use cyb_core::supervisor::FlightMode;
use cyb_protocol::dialect::{
    COMMAND_LONG_DATA, CYB_CONTROLLER_STATUS_DATA, CYB_ESTIMATOR_STATUS_DATA, CYB_TRAJECTORY_PROGRESS_DATA,
    EXTENDED_SYS_STATE_DATA, LOCAL_POSITION_NED_DATA, MavCmd,
};
use cyb_protocol::{MavMessage, MessageData};
use serde_json::json;
use std::time::{Duration, Instant};

/// What `status` shows, gathered from one short listen.
#[derive(Clone, Debug, Default)]
pub struct Snapshot {
    /// The link, including the last heartbeat.
    pub link: LinkState,
    /// Landed state.
    pub ext: Option<EXTENDED_SYS_STATE_DATA>,
    /// Position and velocity (NED).
    pub position: Option<LOCAL_POSITION_NED_DATA>,
    /// The loaded trajectory.
    pub progress: Option<CYB_TRAJECTORY_PROGRESS_DATA>,
    /// The controllers.
    pub controller: Option<CYB_CONTROLLER_STATUS_DATA>,
    /// The estimator.
    pub estimator: Option<CYB_ESTIMATOR_STATUS_DATA>,
}

/// The enum's variant name without its prefix, lower case: `CYB_TRAJECTORY_STATE_ACTIVE` → `active`.
pub fn short_name(debug: impl std::fmt::Debug, prefix: &str) -> String {
    let s = format!("{debug:?}");
    s.strip_prefix(prefix).unwrap_or(&s).to_ascii_lowercase()
}

impl Snapshot {
    /// The flight mode, from the heartbeat's custom mode.
    pub fn mode(&self) -> Option<FlightMode> {
        phase::mode(&self.link.heartbeat.as_ref()?.data)
    }

    /// The mode's name.
    pub fn mode_name(&self) -> &'static str {
        match self.mode() {
            Some(FlightMode::Disarmed) => "disarmed",
            Some(FlightMode::Idle) => "idle",
            Some(FlightMode::Takeoff) => "takeoff",
            Some(FlightMode::Hold) => "hold",
            Some(FlightMode::Trajectory) => "trajectory",
            Some(FlightMode::Land) => "land",
            None => "unknown",
        }
    }

    /// Armed, by the heartbeat.
    pub fn armed(&self) -> bool {
        self.link.heartbeat.as_ref().is_some_and(|h| h.armed())
    }

    /// The phase ([`crate::client::phase`]).
    pub fn phase(&self) -> &'static str {
        let h = self.link.heartbeat.as_ref().map(|h| &h.data);
        phase::phase(h, self.ext.as_ref().map(|e| e.landed_state)).name()
    }

    /// The trajectory state's name (`none`, `loaded`, `active`, `finished`).
    pub fn trajectory_state(&self) -> Option<String> {
        self.progress.as_ref().map(|p| short_name(p.state, "CYB_TRAJECTORY_STATE_"))
    }

    /// The stable JSON of `status --json` (`docs/cli.md`).
    pub fn to_json(&self, link: &str) -> serde_json::Value {
        let now = Instant::now();
        let l = &self.link;
        json!({
            "system_id": l.target.map(|t| t.system),
            "armed": self.armed(),
            "mode": self.mode_name(),
            "phase": self.phase(),
            "system_status": l.heartbeat.as_ref().map(|h| short_name(h.data.system_status, "MAV_STATE_")),
            "landed_state": self.ext.as_ref().map(|e| short_name(e.landed_state, "MAV_LANDED_STATE_")),
            "position_ned_m": self.position.as_ref().map(|p| [p.x, p.y, p.z]),
            "velocity_ned_mps": self.position.as_ref().map(|p| [p.vx, p.vy, p.vz]),
            "trajectory": self.progress.as_ref().map(|p| json!({
                "id": p.trajectory_id,
                "crc32": p.crc32,
                "state": short_name(p.state, "CYB_TRAJECTORY_STATE_"),
                "segment": p.segment,
                "segment_count": p.segment_count,
                "time_s": p.time,
                "duration_s": p.duration,
            })),
            "controller": self.controller.as_ref().map(|c| json!({
                "outer": short_name(c.outer, "CYB_OUTER_CONTROLLER_"),
                "inner": short_name(c.inner, "CYB_INNER_CONTROLLER_"),
                "fallback": short_name(c.fallback, "CYB_FALLBACK_REASON_"),
                "tracking_error_m": c.tracking_error,
            })),
            "estimator": self.estimator.as_ref().map(|e| json!({
                "estimator": short_name(e.estimator, "CYB_ESTIMATOR_"),
                "healthy": e.healthy != 0,
            })),
            "link": link_json(l, link, now),
        })
    }
}

/// The link figures, as in `status --json`.
pub fn link_json(l: &LinkState, link: &str, now: Instant) -> serde_json::Value {
    json!({
        "link": link,
        "heartbeat_age_s": l.heartbeat_age(now).map(|d| d.as_secs_f64()),
        "loss_pct": l.loss_total_pct(),
        "loss_recent_pct": l.loss_recent_pct,
        "msgs_per_s": l.msgs_per_s_at(now),
        "received": l.received,
        "lost": l.lost,
        "parse_errors": l.parse_errors,
    })
}

/// Listens up to `within` until every part of the snapshot is in (asking for the 1 Hz landed
/// state at once instead of waiting for it).
pub async fn gather(client: &VehicleClient, within: Duration) -> CliResult<Snapshot> {
    let target = client.target()?;
    let ids = vec![
        EXTENDED_SYS_STATE_DATA::ID,
        LOCAL_POSITION_NED_DATA::ID,
        CYB_TRAJECTORY_PROGRESS_DATA::ID,
        CYB_CONTROLLER_STATUS_DATA::ID,
        CYB_ESTIMATOR_STATUS_DATA::ID,
    ];
    let mut sub = client.subscribe(Filter::Ids(ids), 256).await?;
    // Fire and forget: the ACK is not needed, the message is.
    let ask = MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
        param1: EXTENDED_SYS_STATE_DATA::ID as f32,
        command: MavCmd::MAV_CMD_REQUEST_MESSAGE,
        target_system: target.system,
        target_component: target.component,
        ..Default::default()
    });
    client.send(ask).await?;
    let mut s = Snapshot::default();
    let deadline = tokio::time::Instant::now() + within;
    while let Ok(Some(i)) = tokio::time::timeout_at(deadline, sub.recv()).await {
        match i.message {
            MavMessage::EXTENDED_SYS_STATE(m) => s.ext = Some(m),
            MavMessage::LOCAL_POSITION_NED(m) => s.position = Some(m),
            MavMessage::CYB_TRAJECTORY_PROGRESS(m) => s.progress = Some(m),
            MavMessage::CYB_CONTROLLER_STATUS(m) => s.controller = Some(m),
            MavMessage::CYB_ESTIMATOR_STATUS(m) => s.estimator = Some(m),
            _ => {}
        }
        let position_expected = s.estimator.as_ref().is_some_and(|e| e.healthy != 0);
        if s.ext.is_some()
            && s.progress.is_some()
            && s.controller.is_some()
            && s.estimator.is_some()
            && (s.position.is_some() || !position_expected)
        {
            break;
        }
    }
    s.link = client.link_state();
    Ok(s)
}

/// `cyb status`.
pub async fn run(g: &Global, out: &Output) -> CliResult {
    let client = session::connect(g, out).await?;
    let s = gather(&client, Duration::from_millis(1500)).await?;
    let link = g.link.to_string();
    if out.json {
        out.json_value(&s.to_json(&link));
        return Ok(());
    }
    let armed = if s.armed() { out.tone(Tone::Warn, "ARMED") } else { out.tone(Tone::Good, "disarmed") };
    let sys = s.link.target.map_or(0, |t| t.system);
    out.line(format!("vehicle {sys}: {armed}, mode {}, phase {}", s.mode_name(), s.phase()));
    if let Some(p) = &s.position {
        out.line(format!(
            "  position NED  {:8.3} {:8.3} {:8.3} m   velocity {:6.2} {:6.2} {:6.2} m/s",
            p.x, p.y, p.z, p.vx, p.vy, p.vz
        ));
    }
    if let Some(p) = &s.progress {
        out.line(format!(
            "  trajectory    {} (id {}, crc {:08x}), segment {}/{}, {:.1}/{:.1} s",
            short_name(p.state, "CYB_TRAJECTORY_STATE_"),
            p.trajectory_id,
            p.crc32,
            p.segment,
            p.segment_count,
            p.time,
            p.duration
        ));
    }
    if let Some(c) = &s.controller {
        let fallback = short_name(c.fallback, "CYB_FALLBACK_REASON_");
        let fb = if fallback == "none" {
            String::new()
        } else {
            out.tone(Tone::Bad, &format!(", fallback: {fallback}"))
        };
        out.line(format!(
            "  controllers   outer {}, inner {}{fb}; tracking error {:.3} m",
            short_name(c.outer, "CYB_OUTER_CONTROLLER_"),
            short_name(c.inner, "CYB_INNER_CONTROLLER_"),
            c.tracking_error
        ));
    }
    if let Some(e) = &s.estimator {
        let health =
            if e.healthy != 0 { out.tone(Tone::Good, "healthy") } else { out.tone(Tone::Bad, "not healthy") };
        out.line(format!("  estimator     {} {health}", short_name(e.estimator, "CYB_ESTIMATOR_")));
    }
    let l = &s.link;
    out.line(out.tone(
        Tone::Dim,
        &format!(
            "  link          {link}: heartbeat {:.1} s ago, {:.0} msg/s, loss {:.1} % ({:.1} % recent)",
            l.heartbeat_age(Instant::now()).unwrap_or_default().as_secs_f64(),
            l.msgs_per_s_at(Instant::now()),
            l.loss_total_pct(),
            l.loss_recent_pct
        ),
    ));
    Ok(())
}
