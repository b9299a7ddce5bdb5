//! `cyb-robust`: INDI against PID under unmodelled plant errors.
//!
//! Flies each mission on the nominal plant and under each model error of the INDI issue (plus a
//! ten times larger torque) with five stacks: geometric + PID on the standard gains (PID as
//! shipped), geometric + INDI on the same standard gains, geometric + INDI on the agile gains
//! (INDI as shipped), and two PID variants PID does not ship with: the agile gains, and the
//! standard gains with the motor-lag lead. It prints the RMS tracking errors with the ratios to PID
//! as shipped. The same-gains ratio isolates the inner loop; the agile ratio compares the stacks as
//! shipped; the last two columns are PID's best alternatives (the lead helps PID on these missions
//! but crashes it on the time-optimal slalom, `docs/control.md`).
//!
//! `--check` exits 1 when INDI fails to complete a mission that PID completes (either gain set),
//! or when the as-shipped ratio under a model error exceeds 0.5.

use clap::Parser;
use cyb_core::control::outer::GeometricGains;
use cyb_core::variants::InnerKind;
use cyb_sim::PlantErrors;
use cyb_sitl::model_errors::model_error_cases;
use cyb_sitl::{FlightOptions, fly_file};
use cyb_tools::missions_or_indoor_mid;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "cyb-robust", about = "INDI against PID under unmodelled plant errors")]
struct Args {
    /// Missions (default: the four indoor mid missions).
    missions: Vec<PathBuf>,
    /// Master seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Exit 1 when INDI fails where PID completes, or the as-shipped ratio under a model error exceeds 0.5.
    #[arg(long)]
    check: bool,
}

/// The nominal plant, then the model errors of the INDI issue, each labelled with its flag.
fn cases() -> Vec<(&'static str, PlantErrors)> {
    let errors = model_error_cases().map(|case| (case.flag, case.errors));
    core::iter::once(("nominal", PlantErrors::NONE)).chain(errors).collect()
}

fn main() -> ExitCode {
    let args = Args::parse();
    let missions = missions_or_indoor_mid(&args.missions);
    println!("RMS tracking error [cm], ESKF on MoCap, seed {}; INDI/PID ratios in brackets", args.seed);
    println!(
        "| mission | plant error | PID (standard) | INDI, same gains | INDI (agile) | PID on agile | PID + lead | done (PID/INDI/INDI agile) | INDI ≤ 0.5 × PID |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---|---|");
    let mut pass = true;
    let runs = [
        (InnerKind::Pid, GeometricGains::matched_to(InnerKind::Pid)),
        (InnerKind::Indi, GeometricGains::matched_to(InnerKind::Pid)),
        (InnerKind::Indi, GeometricGains::matched_to(InnerKind::Indi)),
        (InnerKind::Pid, GeometricGains::agile()),
        (InnerKind::Pid, GeometricGains { thrust_lag_compensation: 1.0, ..GeometricGains::default() }),
    ];
    for m in &missions {
        let name = m.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_default();
        for (label, errors) in cases() {
            let mut out = Vec::new();
            for (inner, gains) in runs {
                let mut options =
                    FlightOptions { seed: args.seed, plant_errors: errors, ..FlightOptions::default() };
                options.selection.inner = inner;
                options.stack.geometric_gains = Some(gains);
                match fly_file(m, &options) {
                    Ok(o) => out.push((o.report.rms_error_m, o.report.completed)),
                    Err(e) => {
                        eprintln!("error: {e}");
                        return ExitCode::from(2);
                    }
                }
            }
            let ((pid, pid_done), (same, same_done), (agile, agile_done)) = (out[0], out[1], out[2]);
            let (pid_agile, pid_agile_done) = out[3];
            let (pid_lead, pid_lead_done) = out[4];
            let not_done = |d: bool| if d { "" } else { " (not done)" };
            pass &= !pid_done || (same_done && agile_done);
            let bar = if label == "nominal" {
                "–"
            } else if agile_done && agile <= 0.5 * pid {
                "met"
            } else {
                pass = false;
                "MISSED"
            };
            let yes = |d: bool| if d { "yes" } else { "no" };
            println!(
                "| {name} | {label} | {:.2} | {:.2} ({:.2}) | {:.2} ({:.2}) | {:.2}{} | {:.2}{} | {}/{}/{} | {bar} |",
                pid * 100.0,
                same * 100.0,
                same / pid,
                agile * 100.0,
                agile / pid,
                pid_agile * 100.0,
                not_done(pid_agile_done),
                pid_lead * 100.0,
                not_done(pid_lead_done),
                yes(pid_done),
                yes(same_done),
                yes(agile_done),
            );
        }
    }
    if args.check && !pass { ExitCode::from(1) } else { ExitCode::SUCCESS }
}
