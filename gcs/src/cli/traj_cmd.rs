//! `cyb traj check|upload|show`.
//!
//! A file is a mission (timed waypoints: our TOML or the paper's YAML), planned on the laptop into
//! minimum-snap segments, or a polynomial file flown as written (`cyb_missions::upload`). Before an
//! upload the trajectory is checked here with the vehicle's own rules and the limits read from its
//! parameters (`TRJ_THRUST_FRAC`, `TRJ_MAX_TILT`, `TRJ_RATE_FRAC`), so a refusal is explained
//! before anything is sent. The vehicle is assumed to be the reference vehicle of `cyb-core` (the
//! airframe is not a parameter).
//!
//! `--frame relative` (the default) moves the trajectory so that it starts where the vehicle is
//! now; `--frame absolute` flies the file's coordinates in the vehicle's local frame.

use super::error::{CliError, CliResult};
use super::output::{Output, Tone};
use super::status::{gather, short_name};
use super::{Frame, Global, TrajCommand, session};
use crate::client::VehicleClient;
use crate::client::upload::result_name;
use cyb_core::trajectory::PiecewisePolynomial;
use cyb_core::trajectory::feasibility::FeasibilityLimits;
use cyb_core::vehicle::VehicleParams;
use cyb_missions::upload::{
    Placement, TrajectoryFile, VehicleVerdict, check_for_upload, load_trajectory, summarize, to_poly_toml,
};
use cyb_params::{ParamId, ParamTable};
use cyb_protocol::ned::Ned;
use cyb_protocol::trajectory_wire::WireSegment;
use serde_json::json;
use std::path::Path;
use std::time::Duration;

/// `cyb traj …`.
pub async fn run(g: &Global, out: &Output, c: &TrajCommand) -> CliResult {
    match c {
        TrajCommand::Check { file, offline, write_poly } => {
            check(g, out, file, *offline, write_poly.as_deref()).await
        }
        TrajCommand::Upload { file, frame, start } => upload(g, out, file, *frame, *start).await,
        TrajCommand::Show { file: Some(file) } => show_file(out, file),
        TrajCommand::Show { file: None } => show_vehicle(g, out).await,
    }
}

fn load(path: &Path) -> CliResult<TrajectoryFile> {
    load_trajectory(path).map_err(|e| CliError::input(e.to_string()))
}

/// The limits as a firmware with default parameters has them.
fn default_limits() -> FeasibilityLimits {
    ParamTable::new(&VehicleParams::reference()).snapshot().feasibility_limits()
}

/// The vehicle's limits, read from its parameters (the vehicle's own values are in range, so the
/// table takes them).
async fn vehicle_limits(c: &VehicleClient) -> CliResult<FeasibilityLimits> {
    let mut table = ParamTable::new(&VehicleParams::reference());
    for id in [ParamId::TrjThrustFrac, ParamId::TrjMaxTilt, ParamId::TrjRateFrac] {
        let v = c.param_read(id.name()).await?.value;
        table.set(id, v).map_err(|e| CliError::link(format!("the vehicle reports {e}")))?;
    }
    Ok(table.snapshot().feasibility_limits())
}

fn limits_json(l: &FeasibilityLimits) -> serde_json::Value {
    json!({
        "thrust_fraction": l.thrust_fraction,
        "max_tilt_deg": l.max_tilt_rad.to_degrees(),
        "rate_fraction": l.rate_fraction,
    })
}

/// The local check, as an input error naming the file and saying what the vehicle would answer.
fn local_check(
    path: &Path,
    segs: &[cyb_core::trajectory::PolySegment],
    limits: &FeasibilityLimits,
) -> CliResult {
    check_for_upload(segs, &VehicleParams::reference(), limits).map_err(|e| {
        let verdict = match e.vehicle_verdict() {
            VehicleVerdict::Infeasible => "infeasible",
            VehicleVerdict::Invalid => "invalid",
            VehicleVerdict::TooManySegments => "too many segments",
        };
        CliError::input(format!("{}: {verdict}, the vehicle would refuse it: {e}", path.display()))
    })
}

fn trajectory_of(path: &Path, segs: &[cyb_core::trajectory::PolySegment]) -> CliResult<PiecewisePolynomial> {
    PiecewisePolynomial::from_segments(segs)
        .map_err(|e| CliError::input(format!("{}: {e:?}", path.display())))
}

fn summary_lines(out: &Output, f: &TrajectoryFile, traj: &PiecewisePolynomial) {
    let s = summarize(traj, &VehicleParams::reference());
    out.line(format!("{}: {} segments, {:.2} s", f.kind, s.segment_count, s.duration_s));
    let v = |a: [f32; 3]| format!("({:.2}, {:.2}, {:.2})", a[0], a[1], a[2]);
    out.line(format!("  start {} → end {} m ENU", v(s.start_enu_m), v(s.end_enu_m)));
    out.line(format!("  extent {} … {} m", v(s.bbox_min_enu_m), v(s.bbox_max_enu_m)));
    out.line(format!(
        "  peak speed {:.2} m/s, acceleration {:.2} m/s², thrust {:.2} of {:.2} N, tilt {:.1}°",
        s.peak_speed_mps,
        s.peak_acceleration_mps2,
        s.peak_thrust_n,
        s.max_collective_thrust_n,
        s.peak_tilt_deg
    ));
    let r = s.peak_body_rate_radps;
    out.line(format!("  peak body rates roll {:.2}, pitch {:.2}, yaw {:.2} rad/s", r[0], r[1], r[2]));
}

async fn check(g: &Global, out: &Output, path: &Path, offline: bool, write_poly: Option<&Path>) -> CliResult {
    let f = load(path)?;
    let limits = if offline {
        default_limits()
    } else {
        let c = session::connect(g, out).await?;
        vehicle_limits(&c).await?
    };
    let traj = trajectory_of(path, &f.segments);
    let checked = local_check(path, &f.segments, &limits);
    if let Some(p) = write_poly {
        std::fs::write(p, to_poly_toml(&f.segments, None))
            .map_err(|e| CliError::input(format!("{}: {e}", p.display())))?;
        out.note(format!("wrote the polynomial to {}", p.display()));
    }
    if out.json {
        let summary = traj.as_ref().ok().map(|t| summarize(t, &VehicleParams::reference()));
        out.json_value(&json!({
            "ok": checked.is_ok(),
            "file": path.display().to_string(),
            "kind": f.kind.to_string(),
            "segments": f.segments.len(),
            "limits": limits_json(&limits),
            "limits_source": if offline { "defaults" } else { "vehicle" },
            "summary": summary,
            "error": checked.as_ref().err().map(|e| e.message.clone()),
        }));
    } else if let Ok(t) = &traj {
        summary_lines(out, &f, t);
    }
    checked?;
    out.note(format!(
        "{}: {} (limits from the {})",
        path.display(),
        out.tone(Tone::Good, "feasible"),
        if offline { "firmware defaults" } else { "vehicle" }
    ));
    Ok(())
}

/// A fresh upload id (the vehicle tells uploads apart by id, count and CRC).
fn upload_id() -> u32 {
    let nanos =
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(1, |d| d.subsec_nanos());
    nanos.max(1)
}

async fn upload(g: &Global, out: &Output, path: &Path, frame: Frame, start: bool) -> CliResult {
    let f = load(path)?;
    let c = session::connect(g, out).await?;
    let limits = vehicle_limits(&c).await?;
    let placement = match frame {
        Frame::Absolute => Placement::Absolute,
        Frame::Relative => {
            let s = gather(&c, Duration::from_millis(500)).await?;
            let Some(p) = s.position.as_ref() else {
                return Err(CliError::refused(
                    "--frame relative needs the vehicle's position, and it reports none (estimator not ready?)",
                ));
            };
            if s.phase() == "disarmed" || s.phase() == "idle" {
                out.warn(
                    "the vehicle is on the ground: a relative trajectory starts (and stays) at its height",
                );
            }
            let enu = Ned([p.x, p.y, p.z]).to_world();
            Placement::Relative { vehicle_enu_m: [enu.x(), enu.y(), enu.z()] }
        }
    };
    let offset = placement.offset_m(&f.segments);
    let segs = placement.placed(&f.segments);
    local_check(path, &segs, &limits)?;
    let wire: Vec<WireSegment> = segs.iter().map(WireSegment::from_segment).collect();
    let bar = out.bar(wire.len() as u64, "uploading");
    let r = c.upload_trajectory(&wire, upload_id(), start, |p| bar.set_position(p.requested as u64)).await?;
    bar.finish_and_clear();
    let accepted = r.accepted();
    if out.json {
        out.json_value(&json!({
            "ok": accepted,
            "file": path.display().to_string(),
            "kind": f.kind.to_string(),
            "id": r.id,
            "result": result_name(r.result),
            "failed_segment": r.failed_segment,
            "crc32": r.crc32,
            "vehicle_crc32": r.vehicle_crc32,
            "segments": wire.len(),
            "frame": match frame { Frame::Relative => "relative", Frame::Absolute => "absolute" },
            "offset_enu_m": offset,
            "started": start && accepted,
            "segments_sent": r.segments_sent,
            "resends": r.resends,
            "elapsed_ms": r.elapsed.as_secs_f64() * 1e3,
            "texts": r.texts.iter().map(|t| t.text.clone()).collect::<Vec<_>>(),
        }));
    }
    if !accepted {
        let why = r.texts.last().map_or(String::new(), |t| format!(": {}", t.text));
        let seg = r.failed_segment.map_or(String::new(), |s| format!(" at segment {s}"));
        if r.result == cyb_protocol::dialect::CybTrajectoryResult::CYB_TRAJECTORY_RESULT_ACCEPTED {
            return Err(CliError::refused(format!(
                "the vehicle accepted a different trajectory: CRC {:08x}, ours {:08x}",
                r.vehicle_crc32, r.crc32
            )));
        }
        return Err(CliError::refused(format!("upload refused: {}{seg}{why}", result_name(r.result))));
    }
    out.note(format!(
        "{}: {} segments uploaded in {:.0} ms, CRC {:08x} confirmed{} ({}, offset {:.2}, {:.2}, {:.2} m ENU)",
        f.kind,
        wire.len(),
        r.elapsed.as_secs_f64() * 1e3,
        r.crc32,
        if start { ", flying" } else { "; start it with: cyb fly" },
        match frame {
            Frame::Relative => "relative to the vehicle",
            Frame::Absolute => "absolute",
        },
        offset[0],
        offset[1],
        offset[2]
    ));
    Ok(())
}

fn show_file(out: &Output, path: &Path) -> CliResult {
    let f = load(path)?;
    let traj = trajectory_of(path, &f.segments)?;
    if out.json {
        out.json_value(&json!({
            "file": path.display().to_string(),
            "kind": f.kind.to_string(),
            "summary": summarize(&traj, &VehicleParams::reference()),
        }));
    } else {
        summary_lines(out, &f, &traj);
    }
    Ok(())
}

async fn show_vehicle(g: &Global, out: &Output) -> CliResult {
    let c = session::connect(g, out).await?;
    let s = gather(&c, Duration::from_millis(800)).await?;
    let Some(p) = s.progress.as_ref() else {
        return Err(CliError::link("the vehicle sent no CYB_TRAJECTORY_PROGRESS"));
    };
    let state = short_name(p.state, "CYB_TRAJECTORY_STATE_");
    if out.json {
        out.json_value(&json!({
            "id": p.trajectory_id, "crc32": p.crc32, "state": state, "segment": p.segment,
            "segment_count": p.segment_count, "time_s": p.time, "duration_s": p.duration,
        }));
    } else {
        out.line(format!(
            "loaded trajectory: {state}, id {}, CRC {:08x}, {} segments, {:.2} s; at segment {}, {:.2} s",
            p.trajectory_id, p.crc32, p.segment_count, p.duration, p.segment, p.time
        ));
    }
    Ok(())
}
