//! `cyb-mpc-sweep`: fly the indoor reference missions with MPCTC (and a baseline outer loop) over
//! several seeds, and print the tracking table beside the paper's; `--ablation` prints the paper's
//! controller ablation on the figure-8 instead.
//!
//! Every flight is a full SITL flight (INDI, the ESKF on MoCap, the SITL's emulated solve delay). The
//! error is the paper's contour error: the distance from the estimated position to the nearest point
//! of the planned path, over the mission segment. With `--check` it exits 1 unless every flight
//! completes without a crash, the time-optimal missions' mean RMS is at most `--timeopt-max-m`, the
//! mid missions' at most `--mid-max-m`, and (with a baseline) MPCTC's time-optimal RMS is at most
//! `1/--min-ratio` of the baseline's on every time-optimal mission, and every MPCTC flight reaches
//! `--min-vmax-mps`.

use clap::Parser;
use cyb_core::control::outer::MpcTuning;
use cyb_core::variants::OuterKind;
use cyb_sitl::{FlightOptions, FlightReport, fly_file};
use cyb_tools::parallel::par_map;
use cyb_tools::{paper, workspace_root};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "cyb-mpc-sweep", about = "MPCTC on the indoor reference missions, over seeds")]
struct Args {
    /// Mission files (default: the twelve indoor missions of the paper, slow, mid and time-optimal).
    missions: Vec<PathBuf>,
    /// Seeds 1..=N.
    #[arg(long, default_value_t = 5)]
    seeds: u64,
    /// Baseline outer loop flown beside MPCTC ("none" for none).
    #[arg(long, default_value = "geometric")]
    baseline: String,
    /// MPC tuning, `FIELD=VALUE`, repeatable: contour, lag, velocity, tilt, yaw, thrust, rate_xy,
    /// rate_z, terminal, bound, horizon, iterations, drag (0/1), solve_us, lag_comp, phase, mpc_hz,
    /// max_lag.
    #[arg(long = "tune", value_name = "FIELD=VALUE")]
    tune: Vec<String>,
    /// Print the controller ablation on the figure-8 (mid and time-optimal) instead.
    #[arg(long)]
    ablation: bool,
    /// Flights run at once.
    #[arg(long, default_value_t = 2)]
    jobs: usize,
    /// Enforce the acceptance bar.
    #[arg(long)]
    check: bool,
    /// Largest mean RMS on a time-optimal mission with --check [m].
    #[arg(long, default_value_t = 0.10)]
    timeopt_max_m: f64,
    /// Largest mean RMS on a mid mission with --check [m].
    #[arg(long, default_value_t = 0.07)]
    mid_max_m: f64,
    /// Smallest baseline/MPCTC RMS ratio on the time-optimal missions with --check.
    #[arg(long, default_value_t = 2.0)]
    min_ratio: f64,
    /// With --check, every MPCTC flight must reach at least this speed [m/s] (0: no check).
    #[arg(long, default_value_t = 0.0)]
    min_vmax_mps: f64,
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("cyb-mpc-sweep: {e}");
            ExitCode::from(2)
        }
    }
}

/// The stack options a `--tune` list asks for.
fn tuned(base: &FlightOptions, tune: &[String]) -> Result<FlightOptions, String> {
    let mut o = base.clone();
    let t: &mut MpcTuning = &mut o.stack.mpc;
    for item in tune {
        let (key, value) =
            item.split_once('=').ok_or_else(|| format!("--tune '{item}': expected FIELD=VALUE"))?;
        let v: f32 =
            value.trim().parse().map_err(|_| format!("--tune '{item}': '{value}' is not a number"))?;
        let w = &mut t.weights;
        match key.trim() {
            "contour" => w.contour = v,
            "lag" => w.lag = v,
            "velocity" => w.velocity = v,
            "tilt" => w.tilt = v,
            "yaw" => w.yaw = v,
            "thrust" => w.thrust = v,
            "rate_xy" => {
                w.rate.x = v;
                w.rate.y = v;
            }
            "rate_z" => w.rate.z = v,
            "terminal" => w.terminal_scale = v,
            "bound" => t.bound_penalty = v,
            "horizon" => t.horizon = v as usize,
            "iterations" => t.iterations = v as u8,
            "drag" => t.drag = v != 0.0,
            "solve_us" => t.solve_delay_us = v as u32,
            "lag_comp" => t.thrust_lag_compensation = v,
            "phase" => t.command_phase = v,
            "accel_ff" => t.accel_feedforward = v,
            "mpc_hz" => o.stack.mpc_rate_hz = v,
            "max_lag" => o.stack.spatial_sampler.max_lag_s = v,
            other => return Err(format!("--tune '{item}': no field '{other}'")),
        }
    }
    Ok(o)
}

/// The paper's twelve indoor missions.
fn default_missions(root: &Path) -> Vec<PathBuf> {
    let mut v = Vec::new();
    for shape in ["circle", "figure8", "slalom", "splits"] {
        for speed in ["slow", "mid", "timeopt"] {
            v.push(root.join(format!("missions/data/indoor_{shape}_{speed}.toml")));
        }
    }
    v
}

/// Flies every (mission, options) job on `jobs` threads, in order.
fn fly_all(jobs: &[(PathBuf, FlightOptions)], threads: usize) -> Result<Vec<FlightReport>, String> {
    par_map(jobs, threads, |(path, options)| {
        fly_file(path, options).map(|o| o.report).map_err(|e| e.to_string())
    })
    .into_iter()
    .collect()
}

fn name_of(path: &Path) -> String {
    path.file_stem().and_then(|s| s.to_str()).unwrap_or("?").to_string()
}

fn speed_of(name: &str) -> &str {
    name.rsplit('_').next().unwrap_or("")
}

/// Mean, max of a list.
fn mean_max(v: &[f64]) -> (f64, f64) {
    let mean = v.iter().sum::<f64>() / v.len().max(1) as f64;
    (mean, v.iter().cloned().fold(f64::NEG_INFINITY, f64::max))
}

fn run(args: Args) -> Result<bool, String> {
    let root = workspace_root();
    let mut base = FlightOptions::default();
    base.selection.outer = OuterKind::Mpctc;
    let mpctc = tuned(&base, &args.tune)?;
    if args.ablation {
        return ablation(&root, &mpctc, args.jobs);
    }
    let missions = if args.missions.is_empty() { default_missions(&root) } else { args.missions.clone() };
    let baseline = match args.baseline.as_str() {
        "none" => None,
        name => Some(
            OuterKind::from_name(name)
                .map_err(|_| format!("--baseline '{name}': not an outer loop of this build"))?,
        ),
    };
    let mut jobs = Vec::new();
    for m in &missions {
        for seed in 1..=args.seeds {
            jobs.push((m.clone(), FlightOptions { seed, ..mpctc.clone() }));
            if let Some(kind) = baseline {
                let mut o = FlightOptions { seed, ..FlightOptions::default() };
                o.selection.outer = kind;
                jobs.push((m.clone(), o));
            }
        }
    }
    let reports = fly_all(&jobs, args.jobs)?;
    let paper = paper::load(&root.join("missions/reference/paper/metrics.json")).unwrap_or_default();

    let per = if baseline.is_some() { 2 } else { 1 };
    let mut ok = true;
    let mut failures = Vec::new();
    println!(
        "MPCTC over INDI and the ESKF (MoCap indoors, RTK GNSS outdoors), seeds 1–{}; contour RMS in cm, mean over seeds (worst seed){}\n",
        args.seeds,
        baseline.map_or(String::new(), |b| format!("; baseline {}", b.name()))
    );
    let b_name = baseline.map_or("–", |b| b.name());
    println!(
        "| mission | v_max [m/s] | MPCTC RMS | MPCTC max | lag rms [ms] | crashes | {b_name} RMS | {b_name} lag [ms] | {b_name}/MPCTC | paper real RMS |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for (mi, m) in missions.iter().enumerate() {
        let name = name_of(m);
        let rows: Vec<&FlightReport> =
            (0..args.seeds as usize).map(|s| &reports[(mi * args.seeds as usize + s) * per]).collect();
        let base_rows: Vec<&FlightReport> = if baseline.is_some() {
            (0..args.seeds as usize).map(|s| &reports[(mi * args.seeds as usize + s) * per + 1]).collect()
        } else {
            Vec::new()
        };
        let rms: Vec<f64> = rows.iter().map(|r| r.rms_error_m).collect();
        let (mean, worst) = mean_max(&rms);
        let max_err = rows.iter().map(|r| r.max_error_m).fold(0.0, f64::max);
        let bad = rows.iter().filter(|r| r.crashed || !r.completed).count();
        let v_max = rows.iter().map(|r| r.max_speed_mps).fold(0.0, f64::max);
        let lag = mean_max(&rows.iter().map(|r| r.lag_rms_s).collect::<Vec<_>>()).0;
        let (b_mean, b_lag, ratio) = if base_rows.is_empty() {
            ("–".to_string(), "–".to_string(), "–".to_string())
        } else {
            let b: Vec<f64> = base_rows.iter().map(|r| r.rms_error_m).collect();
            let (bm, _) = mean_max(&b);
            let bl = mean_max(&base_rows.iter().map(|r| r.lag_rms_s).collect::<Vec<_>>()).0;
            (format!("{:.1}", bm * 100.0), format!("{:.0}", bl * 1e3), format!("{:.2}", bm / mean))
        };
        let body = name.trim_start_matches("indoor_");
        let key = body.replace("_timeopt", "/timeopt").replace("_slow", "/slow").replace("_mid", "/mid")
            + "/nominal";
        let paper_rms =
            paper.get(&key).map_or("–".to_string(), |p| format!("{:.1}", p.contour_rmse_m * 100.0));
        println!(
            "| {name} | {v_max:.1} | {:.1} ({:.1}) | {:.1} | {:.0} | {bad} | {b_mean} | {b_lag} | {ratio} | {paper_rms} |",
            mean * 100.0,
            worst * 100.0,
            max_err * 100.0,
            lag * 1e3
        );
        if bad > 0 {
            failures.push(format!("{name}: {bad} of {} flights crashed or did not complete", args.seeds));
        }
        let slowest = rows.iter().map(|r| r.max_speed_mps).fold(f64::INFINITY, f64::min);
        if slowest < args.min_vmax_mps {
            failures.push(format!("{name}: top speed {slowest:.1} m/s < {} m/s", args.min_vmax_mps));
        }
        match speed_of(&name) {
            "timeopt" if mean > args.timeopt_max_m => {
                failures.push(format!("{name}: mean RMS {:.3} m > {:.3} m", mean, args.timeopt_max_m))
            }
            "mid" if mean > args.mid_max_m => {
                failures.push(format!("{name}: mean RMS {:.3} m > {:.3} m", mean, args.mid_max_m))
            }
            _ => {}
        }
        if speed_of(&name) == "timeopt" && !base_rows.is_empty() {
            let b: Vec<f64> = base_rows.iter().map(|r| r.rms_error_m).collect();
            let r = mean_max(&b).0 / mean;
            if r < args.min_ratio {
                failures.push(format!("{name}: {b_name}/MPCTC RMS ratio {r:.2} < {}", args.min_ratio));
            }
        }
    }
    if !failures.is_empty() {
        println!("\nbelow the acceptance bar:");
        for f in &failures {
            println!("- {f}");
        }
        ok = false;
    }
    Ok(ok || !args.check)
}

/// The paper's ablation on the figure-8: one change per row off nominal MPCTC.
fn ablation(root: &Path, mpctc: &FlightOptions, jobs: usize) -> Result<bool, String> {
    let mut nmpc = mpctc.clone();
    nmpc.selection.outer = OuterKind::Nmpc;
    let mut two = mpctc.clone();
    two.stack.mpc.iterations = 2;
    let mut payload = mpctc.clone();
    payload.plant_errors.payload_kg = 0.3 * payload.sim.vehicle.mass_kg as f64;
    let mut geometric = FlightOptions::default();
    geometric.selection.outer = OuterKind::Geometric;
    let variants = [
        ("MPCTC (contour cost, spatial sampler, 1 RTI iteration)", mpctc.clone()),
        ("→ time-sampled quadratic cost (NMPC)", nmpc),
        ("→ 2 Gauss–Newton iterations", two),
        ("→ unknown payload, +30 % of the mass", payload),
        ("geometric + INDI (for reference)", geometric),
    ];
    let mut job_list = Vec::new();
    for speed in ["mid", "timeopt"] {
        let m = root.join(format!("missions/data/indoor_figure8_{speed}.toml"));
        for (_, o) in &variants {
            job_list.push((m.clone(), o.clone()));
        }
    }
    let reports = fly_all(&job_list, jobs)?;
    println!("Controller ablation on the figure-8 (seed 1), contour error in cm\n");
    println!(
        "| configuration | RMS | Δ | p95 | max | lag rms [ms] | completed | saturated allocations (whole flight) |"
    );
    println!("|---|---:|---:|---:|---:|---:|---|---:|");
    for (si, speed) in ["mid", "timeopt"].iter().enumerate() {
        println!("| *{speed}* | | | | | | | |");
        let nominal = reports[si * variants.len()].rms_error_m;
        for (vi, (label, _)) in variants.iter().enumerate() {
            let r = &reports[si * variants.len() + vi];
            let delta = if vi == 0 {
                "—".to_string()
            } else {
                format!("{:+.0} %", (r.rms_error_m / nominal - 1.0) * 100.0)
            };
            println!(
                "| {label} | {:.1} | {delta} | {:.1} | {:.1} | {:.0} | {} | {} |",
                r.rms_error_m * 100.0,
                r.p95_error_m * 100.0,
                r.max_error_m * 100.0,
                r.lag_rms_s * 1e3,
                if r.crashed {
                    "crash"
                } else if r.completed {
                    "yes"
                } else {
                    "no"
                },
                r.saturated_allocations
            );
        }
    }
    Ok(true)
}
