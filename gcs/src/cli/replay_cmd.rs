//! `cyb replay FILE [--speed X] [--start S] [--to LINK]`.
//!
//! Without `--to`, the log plays in the TUI ([`super::replay_tui`]), with pause, seek and speed.
//! With `--to`, its MAVLink frames are sent again, byte for byte, with their original spacing
//! (scaled by `--speed`), so any ground station (QGroundControl, MAVProxy, `cyb tui`) can watch
//! the flight as it happened.
//!
//! The frames' times come from the log (arrival times); the replay paces them against its own
//! monotonic clock, so a slow send never makes the replay drift: a late frame is sent at once and
//! the next is due by the log again.

use super::error::{CliError, CliResult};
use super::output::Output;
use crate::link::LinkSpec;
use crate::link::Transport;
use cyb_flightlog::read_file;
use serde_json::json;
use std::path::PathBuf;
use std::time::Duration;

/// `cyb replay`'s flags.
#[derive(Clone, Debug, clap::Args)]
pub struct ReplayArgs {
    /// The log.
    pub file: PathBuf,
    /// Send the frames to a ground station instead of playing them in the TUI: udpout:HOST:PORT
    /// (one listening, QGroundControl's 14550 for one), udpin:, tcpin:, tcpout: or serial:.
    #[arg(long, value_parser = LinkSpec::parse)]
    pub to: Option<LinkSpec>,
    /// Speed: 1 is real time, 2 twice as fast; from 0.01 to 1000.
    #[arg(long, default_value_t = 1.0, value_parser = speed)]
    pub speed: f64,
    /// Start this many seconds into the log.
    #[arg(long, default_value_t = 0.0, value_parser = start)]
    pub start: f64,
}

fn speed(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if (0.01..=1000.0).contains(&v) => Ok(v),
        _ => Err(format!("'{s}': expected a speed from 0.01 to 1000")),
    }
}

fn start(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("'{s}': expected seconds from 0")),
    }
}

/// `cyb replay` (module docs).
pub async fn run(out: &Output, a: &ReplayArgs) -> CliResult {
    match &a.to {
        Some(to) => send(out, a, to).await,
        None => super::replay_tui::run(a).await,
    }
}

/// `cyb replay --to`: the frames sent to `to`.
async fn send(out: &Output, a: &ReplayArgs, to: &LinkSpec) -> CliResult {
    let log = read_file(&a.file).map_err(|e| CliError::input(e.to_string()))?;
    let Some(first) = log.frames.first().map(|f| f.log_time_ns) else {
        return Err(CliError::input(format!("{}: no MAVLink frames to replay", a.file.display())));
    };
    if let Some(t) = &log.truncated {
        out.warn(format!("{}: read up to where it was cut short ({t})", a.file.display()));
    }
    let from_ns = first.saturating_add((a.start * 1e9) as u64);
    let frames: Vec<_> = log.frames.iter().filter(|f| f.log_time_ns >= from_ns).collect();
    if frames.is_empty() {
        let span = log.frames.last().map_or(0, |f| f.log_time_ns - first) as f64 * 1e-9;
        return Err(CliError::input(format!("--start {}: the log is {span:.1} s long", a.start)));
    }
    let mut link = Transport::open(to).await.map_err(|e| CliError::link(format!("--to {to}: {e}")))?;
    out.note(format!("replaying {} frames of {} to {} at {}×", frames.len(), a.file.display(), to, a.speed));
    let t0 = tokio::time::Instant::now();
    let base = frames[0].log_time_ns;
    let (mut sent, mut unsent) = (0u64, 0u64);
    let mut term = tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate())
        .map_err(|e| CliError::link(format!("cannot watch for signals: {e}")))?;
    for f in &frames {
        let due = t0 + Duration::from_secs_f64((f.log_time_ns - base) as f64 * 1e-9 / a.speed);
        tokio::select! {
            _ = tokio::time::sleep_until(due) => {}
            _ = tokio::signal::ctrl_c() => break,
            _ = term.recv() => break,
        }
        match link.send(&f.raw).await {
            Ok(true) => sent += 1,
            Ok(false) => unsent += 1,
            Err(e) => return Err(CliError::link(format!("--to {to}: {e}"))),
        }
    }
    let elapsed = t0.elapsed().as_secs_f64();
    if out.json {
        out.json_value(&json!({"ok": true, "frames": sent, "unsent": unsent, "elapsed_s": elapsed}));
    } else {
        let nowhere =
            if unsent > 0 { format!(", {unsent} with nowhere to go (no peer yet)") } else { String::new() };
        out.note(format!("sent {sent} frames in {elapsed:.1} s{nowhere}"));
    }
    Ok(())
}
