//! `cyb log plot FILE -o OUT` (the paper's Fig. 4 for one log) and
//! `cyb log plot --envelope FILE… -o OUT` (Fig. 5a over logs): the logs read, their tracks taken
//! ([`FlightTrack`]), the figure drawn by [`crate::plot`] in the format of OUT's extension.

use super::error::{CliError, CliResult};
use super::output::Output;
use crate::plot::envelope_figure::{self, EnvelopePoint};
use crate::plot::{Format, track_figure};
use cyb_flightlog::{FlightTrack, read_file};
use serde_json::json;
use std::path::{Path, PathBuf};

/// The track of the log at `file`; every error names the file.
fn track_of(file: &Path) -> Result<FlightTrack, CliError> {
    let log = read_file(file).map_err(|e| CliError::input(e.to_string()))?;
    FlightTrack::of(&log).map_err(|e| CliError::input(format!("{}: {e}", file.display())))
}

fn file_name(file: &Path) -> String {
    file.file_name().map_or_else(|| file.display().to_string(), |n| n.to_string_lossy().into_owned())
}

fn stem(file: &Path) -> String {
    file.file_stem().map_or_else(|| file.display().to_string(), |n| n.to_string_lossy().into_owned())
}

/// The figures of a track, as the JSON report and the title give them.
fn track_json(file: &Path, t: &FlightTrack) -> serde_json::Value {
    let s = t.error_stats();
    json!({
        "file": file.display().to_string(),
        "plan_source": t.plan_source,
        "planned_points": t.planned_enu_m.len(),
        "planned_length_m": t.planned_length_m(),
        "executed_samples": t.executed.len(),
        "error_samples": t.errors.len(),
        "trajectory_s": t.trajectory_s,
        "mean_speed_mps": t.mean_speed_mps(),
        "max_speed_mps": t.max_speed_mps(),
        "mean_error_m": s.map(|s| s.mean),
        "rms_error_m": s.map(|s| s.rms),
    })
}

/// `cyb log plot …`.
pub fn run(out: &Output, files: &[PathBuf], output: &Path, envelope: bool) -> CliResult {
    // The output's format first: a wrong extension is refused before any log is read.
    let format = Format::of(output).map_err(|e| CliError::input(e.to_string()))?;
    let figure_err = |e: crate::plot::PlotError| CliError::input(e.to_string());
    let (figure, tracks) = if envelope {
        if files.is_empty() {
            return Err(CliError::input(
                "--envelope needs at least one log (cyb log plot --envelope A.mcap B.mcap … -o OUT.png)",
            ));
        }
        let mut points = Vec::new();
        let mut tracks = Vec::new();
        for f in files {
            let t = track_of(f)?;
            let rms = t
                .error_stats()
                .ok_or_else(|| {
                    CliError::input(format!(
                        "{}: no tracking error (CYB_CONTROLLER_STATUS) while the trajectory was active",
                        f.display()
                    ))
                })?
                .rms;
            points.push(EnvelopePoint {
                label: stem(f),
                group: String::new(),
                mean_speed_mps: t.mean_speed_mps(),
                rms_error_m: rms,
                colour_rgb: [0; 3],
            });
            tracks.push(track_json(f, &t));
        }
        let labels: Vec<String> = points.iter().map(|p| p.label.clone()).collect();
        for (p, g) in points.iter_mut().zip(envelope_figure::groups(&labels)) {
            p.group = g;
        }
        let colours = envelope_figure::colours(&points);
        for (p, c) in points.iter_mut().zip(colours) {
            p.colour_rgb = [c.0, c.1, c.2];
        }
        let title =
            format!("Operating envelope: {} log{}", points.len(), if points.len() == 1 { "" } else { "s" });
        let fig = envelope_figure::write(output, &points, &title).map_err(figure_err)?;
        for (t, p) in tracks.iter_mut().zip(&points) {
            t["label"] = json!(p.label);
            t["group"] = json!(p.group);
            t["colour_rgb"] = json!(p.colour_rgb);
        }
        (fig, tracks)
    } else {
        let [file] = files else {
            return Err(CliError::input(format!(
                "give one log (got {}); --envelope plots several",
                files.len()
            )));
        };
        let t = track_of(file)?;
        let rms = t.error_stats().map_or("–".into(), |s| format!("{:.3} m", s.rms));
        let title = format!(
            "{}: path {:.1} m, max {:.2} m/s, RMS tracking error {rms}",
            file_name(file),
            t.planned_length_m(),
            t.max_speed_mps()
        );
        let fig = track_figure::write(output, &t, &title).map_err(figure_err)?;
        (fig, vec![track_json(file, &t)])
    };
    if out.json {
        out.json_value(&json!({
            "ok": true,
            "output": output.display().to_string(),
            "format": match format { Format::Png => "png", Format::Svg => "svg" },
            "figure": figure,
            "logs": tracks,
        }));
    } else {
        out.note(format!("{}: {}×{} px", output.display(), figure.width_px, figure.height_px));
        for t in &tracks {
            out.line(format!(
                "  {}: mean speed {:.2} m/s, max {:.2} m/s, tracking mean {} m, RMS {} m (plan from {})",
                t["file"].as_str().unwrap_or(""),
                t["mean_speed_mps"].as_f64().unwrap_or(0.0),
                t["max_speed_mps"].as_f64().unwrap_or(0.0),
                t["mean_error_m"].as_f64().map_or("–".into(), |v| format!("{v:.3}")),
                t["rms_error_m"].as_f64().map_or("–".into(), |v| format!("{v:.3}")),
                t["plan_source"].as_str().unwrap_or("")
            ));
        }
    }
    Ok(())
}
