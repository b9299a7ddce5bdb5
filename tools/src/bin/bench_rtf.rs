//! `cyb-bench-rtf`: the headless SITL real-time factor, as a table of medians.
//!
//! Each configuration flies the same mission `--runs` times on one thread; the table gives the median
//! real-time factor (simulated seconds per wall-clock second of the flight loop), its spread, and the
//! median cost of one simulated millisecond. Run it in release mode.

use clap::Parser;
use cyb_core::variants::EstimatorKind;
use cyb_sitl::{FlightOptions, fly_file};
use cyb_tools::{median, workspace_root};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "cyb-bench-rtf", about = "Headless SITL real-time factor (medians over repeated flights)")]
struct Args {
    /// Mission to fly (default: missions/data/indoor_circle_slow.toml).
    #[arg(long)]
    mission: Option<PathBuf>,
    /// Flights per configuration.
    #[arg(long, default_value_t = 5)]
    runs: usize,
    /// Fail (exit 1) when the geometric+pid+truth median at 1 kHz is below this factor.
    #[arg(long)]
    min_rtf: Option<f64>,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let mission =
        args.mission.unwrap_or_else(|| workspace_root().join("missions/data/indoor_circle_slow.toml"));
    if cfg!(debug_assertions) {
        eprintln!("warning: a debug build measures the compiler, not the stack; use --release");
    }
    println!("mission: {}", mission.file_name().map(|n| n.to_string_lossy()).unwrap_or_default());
    println!("| physics [Hz] | stack | runs | median RTF | min RTF | max RTF | µs per sim ms |");
    println!("|---:|---|---:|---:|---:|---:|---:|");
    let mut baseline = None;
    let configs =
        [(1000.0, EstimatorKind::Truth), (2000.0, EstimatorKind::Truth), (1000.0, EstimatorKind::Eskf)];
    for (rate, estimator) in configs {
        let mut options = FlightOptions::default();
        options.sim.physics_rate_hz = rate;
        options.selection.estimator = estimator;
        let mut rtf = Vec::new();
        for run in 0..args.runs.max(1) {
            options.seed = 1 + run as u64;
            match fly_file(&mission, &options) {
                Ok(o) => rtf.push(o.report.realtime_factor),
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            }
        }
        let med = median(&rtf);
        let min = rtf.iter().copied().fold(f64::INFINITY, f64::min);
        let max = rtf.iter().copied().fold(0.0, f64::max);
        println!(
            "| {rate:.0} | geometric+pid+{} | {} | {med:.0}x | {min:.0}x | {max:.0}x | {:.1} |",
            estimator.name(),
            rtf.len(),
            1000.0 / med
        );
        if rate == 1000.0 && estimator == EstimatorKind::Truth {
            baseline = Some(med);
        }
    }
    if let (Some(min), Some(b)) = (args.min_rtf, baseline)
        && b < min
    {
        eprintln!("median real-time factor {b:.0}x is below the required {min:.0}x");
        return ExitCode::from(1);
    }
    ExitCode::SUCCESS
}
