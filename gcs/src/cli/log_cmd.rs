//! `cyb log info|summary|recover|plot|rerun`: what a flight log holds, its summary, a log cut
//! short rewritten whole, its figures (`plot`, in [`super::plot_cmd`]), and the flight in the
//! Rerun viewer.

use super::error::{CliError, CliResult};
use super::output::Output;
use clap::Subcommand;
use cyb_flightlog::{FlightSummary, Stats, read_file, recover};
use serde_json::json;
use std::path::{Path, PathBuf};

/// `cyb log …`
#[derive(Debug, Subcommand)]
pub enum LogCommand {
    /// Channels (topic, encoding, schema, messages), metadata, attachments, the time span, and
    /// whether the file was closed properly.
    Info {
        /// The log.
        file: PathBuf,
    },
    /// The paper's table columns: duration, max speed, tracking RMS/p95/max, solve time
    /// mean/p50/p99/max with iterations, rotor saturation, estimator rejections.
    Summary {
        /// The log.
        file: PathBuf,
    },
    /// Rewrite a log cut short (a recorder killed, a full disk) whole: every record that reads,
    /// then a new summary. In place unless -o is given; the original is kept as FILE.orig.
    Recover {
        /// The log.
        file: PathBuf,
        /// Write the recovered log here instead.
        #[arg(short = 'o', long = "output")]
        output: Option<PathBuf>,
    },
    /// The paper's Fig. 4 for one log (planned and executed path coloured by speed, tracking
    /// error over time with its mean), or with --envelope Fig. 5a over several (average speed
    /// against RMS tracking error). PNG or SVG by the output's extension.
    Plot {
        /// The log (with --envelope: the logs).
        files: Vec<PathBuf>,
        /// Write the figure here (.png or .svg).
        #[arg(short = 'o', long = "output")]
        output: PathBuf,
        /// Fig. 5a over the logs instead of Fig. 4 of one.
        #[arg(long)]
        envelope: bool,
    },
    /// The flight in Rerun: the planned, reference and executed paths in 3-D (ENU, Z up), the
    /// vehicle's pose over time, and time series (tracking error, solve time, iterations, speed,
    /// motor commands) on the log's time. To a viewer (started from PATH, or the one at
    /// --connect), or to an .rrd file with --save. Needs a cyb built with the `rerun` feature.
    Rerun {
        /// The log.
        file: PathBuf,
        /// Write the recording to this .rrd file instead of a viewer.
        #[arg(long, value_name = "OUT.rrd", conflicts_with = "connect")]
        save: Option<PathBuf>,
        /// Send it to the viewer at this gRPC URL (e.g. rerun+http://127.0.0.1:9876/proxy)
        /// instead of starting one.
        #[arg(long, value_name = "URL")]
        connect: Option<String>,
    },
}

/// `cyb log …`.
pub fn run(out: &Output, c: &LogCommand) -> CliResult {
    match c {
        LogCommand::Info { file } => info(out, file),
        LogCommand::Summary { file } => summary(out, file),
        LogCommand::Recover { file, output } => recover_cmd(out, file, output.as_deref()),
        LogCommand::Plot { files, output, envelope } => super::plot_cmd::run(out, files, output, *envelope),
        LogCommand::Rerun { file, save, connect } => {
            rerun_cmd(out, file, save.as_deref(), connect.as_deref())
        }
    }
}

#[cfg(not(feature = "rerun"))]
fn rerun_cmd(_out: &Output, _file: &Path, _save: Option<&Path>, _connect: Option<&str>) -> CliResult {
    Err(CliError::input(crate::rerun::missing_feature("cyb log rerun")))
}

#[cfg(feature = "rerun")]
fn rerun_cmd(out: &Output, file: &Path, save: Option<&Path>, connect: Option<&str>) -> CliResult {
    use crate::rerun::export::{Target, export};
    let target = match (save, connect) {
        (Some(p), _) => Target::Save(p.to_path_buf()),
        (None, Some(url)) => Target::Connect(url.to_string()),
        (None, None) => Target::Spawn,
    };
    // On a thread of its own: the SDK's blocking flush must not run inside the async runtime.
    let t = target.clone();
    let r = std::thread::scope(|s| s.spawn(|| export(file, &t)).join())
        .map_err(|_| CliError::input(format!("{}: the Rerun export stopped unexpectedly", file.display())))?;
    let e = r.map_err(CliError::input)?;
    let bytes = save.and_then(|p| std::fs::metadata(p).ok()).map(|m| m.len());
    if out.json {
        out.json_value(&json!({
            "ok": true, "file": file.display().to_string(),
            "saved": save.map(|p| p.display().to_string()), "bytes": bytes,
            "connect": connect, "frames": e.frames, "messages": e.messages, "poses": e.poses,
            "plans": e.plans, "truncated": e.truncated,
        }));
        return Ok(());
    }
    if let Some(t) = &e.truncated {
        out.warn(format!("reading stopped early: {t}"));
    }
    let to = match &target {
        Target::Save(p) => format!("{} ({} bytes)", p.display(), bytes.unwrap_or(0)),
        Target::Connect(url) => url.clone(),
        Target::Spawn => "the Rerun viewer".into(),
    };
    out.note(format!(
        "{}: {} messages ({} poses, {} plans) to {to}",
        file.display(),
        e.messages,
        e.poses,
        e.plans
    ));
    Ok(())
}

fn with_suffix(path: &Path, suffix: &str) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(suffix);
    PathBuf::from(s)
}

fn info(out: &Output, file: &Path) -> CliResult {
    let log = read_file(file).map_err(|e| CliError::input(e.to_string()))?;
    let (first, last) = (log.frames.first().map(|f| f.log_time_ns), log.frames.last().map(|f| f.log_time_ns));
    let span_s = match (first, last) {
        (Some(a), Some(b)) => b.saturating_sub(a) as f64 * 1e-9,
        _ => 0.0,
    };
    if out.json {
        let channels: serde_json::Map<String, serde_json::Value> = log
            .channels
            .iter()
            .map(|(t, c)| {
                (
                    t.clone(),
                    json!({"encoding": c.message_encoding, "schema": c.schema, "messages": c.messages}),
                )
            })
            .collect();
        out.json_value(&json!({
            "file": file.display().to_string(),
            "closed": log.has_summary,
            "truncated": log.truncated,
            "frames": log.frames.len(),
            "first_ns": first, "last_ns": last, "span_s": span_s,
            "channels": channels,
            "metadata": log.metadata,
            "attachments": log.attachments.iter().map(|(n, m, s)| json!({"name": n, "media_type": m, "bytes": s})).collect::<Vec<_>>(),
        }));
        return Ok(());
    }
    out.line(format!(
        "{}: {} frames over {span_s:.1} s, {}",
        file.display(),
        log.frames.len(),
        if log.has_summary {
            "closed properly".to_string()
        } else {
            "NOT closed (cyb log recover rewrites it)".to_string()
        }
    ));
    if let Some(t) = &log.truncated {
        out.warn(format!("reading stopped early: {t}"));
    }
    for (topic, c) in &log.channels {
        let schema = if c.schema.is_empty() { "-" } else { c.schema.as_str() };
        out.line(format!("  {topic:<22} {:<9} {schema:<24} {:>8} messages", c.message_encoding, c.messages));
    }
    for (name, values) in &log.metadata {
        out.line(format!("  metadata {name}: {} entries", values.len()));
    }
    for (name, media, size) in &log.attachments {
        out.line(format!("  attachment {name} ({media}, {size} bytes)"));
    }
    Ok(())
}

fn summary(out: &Output, file: &Path) -> CliResult {
    let log = read_file(file).map_err(|e| CliError::input(e.to_string()))?;
    if log.frames.is_empty() {
        return Err(CliError::input(format!("{}: no MAVLink frames in the log", file.display())));
    }
    let s = FlightSummary::of(&log.frames);
    if out.json {
        let mut v = serde_json::to_value(&s).map_err(|e| CliError::input(e.to_string()))?;
        v["file"] = json!(file.display().to_string());
        v["closed"] = json!(log.has_summary);
        out.json_value(&v);
        return Ok(());
    }
    let stats = |x: &Option<Stats>, scale: f64, unit: &str| match x {
        Some(s) => format!(
            "mean {:.2} · p50 {:.2} · p95 {:.2} · p99 {:.2} · max {:.2} {unit} ({} samples)",
            s.mean * scale,
            s.p50 * scale,
            s.p95 * scale,
            s.p99 * scale,
            s.max * scale,
            s.samples
        ),
        None => "–".into(),
    };
    out.line(format!(
        "{}: {:.1} s, {} frames{}",
        file.display(),
        s.duration_s,
        s.frames,
        if log.has_summary { "" } else { " (not closed)" }
    ));
    out.line(format!("  trajectory active  {:.1} s", s.trajectory_s));
    out.line(format!("  max speed          {:.2} m/s", s.max_speed_mps));
    let rms = s.tracking_m.map_or("–".into(), |t| format!("RMS {:.2} cm · ", t.rms * 100.0));
    out.line(format!("  tracking error     {rms}{}", stats(&s.tracking_m, 100.0, "cm")));
    out.line(format!("  solve time         {}", stats(&s.solve_time_us, 1.0, "µs")));
    out.line(format!("  iterations         {}", stats(&s.iterations, 1.0, "")));
    out.line(format!(
        "  rotors at a limit  {}",
        s.saturation_pct.map_or("–".into(), |p| format!("{p:.2} %"))
    ));
    out.line(format!(
        "  rejected           {} position, {} barometer, {} magnetometer",
        s.position_rejected, s.baro_rejected, s.mag_rejected
    ));
    Ok(())
}

fn recover_cmd(out: &Output, file: &Path, output: Option<&Path>) -> CliResult {
    let orig = with_suffix(file, ".orig");
    if output.is_none() && orig.exists() {
        return Err(CliError::input(format!(
            "{} exists (an earlier recovery's original): move it away, or give -o",
            orig.display()
        )));
    }
    let target = output.map_or_else(|| with_suffix(file, ".recovering"), Path::to_path_buf);
    let r = match recover(file, &target) {
        Ok(r) => r,
        Err(e) => {
            if output.is_none() {
                let _ = std::fs::remove_file(&target);
            }
            return Err(CliError::input(e.to_string()));
        }
    };
    let written = if output.is_some() {
        target
    } else {
        std::fs::rename(file, &orig)
            .map_err(|e| CliError::input(format!("{} → {}: {e}", file.display(), orig.display())))?;
        std::fs::rename(&target, file)
            .map_err(|e| CliError::input(format!("{} → {}: {e}", target.display(), file.display())))?;
        out.note(format!("the original is kept as {}", orig.display()));
        file.to_path_buf()
    };
    if out.json {
        out.json_value(&json!({
            "ok": true, "file": written.display().to_string(), "messages": r.messages,
            "skipped": r.skipped, "truncated": r.truncated,
        }));
    } else {
        out.note(format!(
            "{}: {} messages kept{}",
            written.display(),
            r.messages,
            r.truncated.map_or(String::new(), |t| format!(" (the rest did not read: {t})"))
        ));
    }
    Ok(())
}
