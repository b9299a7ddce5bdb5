//! `cyb-bench-mpc`: host solve time of the onboard MPC solver, side by side in one run with the same
//! problem in CasADi (IPOPT to convergence, and `sqpmethod` limited to one iteration), on problem
//! instances recorded from a SITL flight (`tools/mpc-instances/`).
//!
//! Our solver is timed per `solve` call (set-up outside the timed region), every instance
//! `--repeats` times after one untimed call; CasADi's times come from `tools/casadi/bench_casadi.py
//! --json` run on the same file. The table gives medians and p90 over every timed solve, and the
//! ratio to our real-time iteration. It also compares the cost our solver converges to with IPOPT's
//! optimum, instance by instance (the same problem posed twice, independently). With `--check` it
//! exits 1 when CasADi's one-iteration SQP is less than `--min-ratio` times slower than our
//! real-time iteration, or when our converged cost is more than 1 % above IPOPT's on an instance.
//! The machine is shared: read the ratios, not the absolutes.

use clap::Parser;
use cyb_core::control::mpc::{MAX_HORIZON, Solver, SolverSettings};
use cyb_tools::mpc_instances::InstanceFile;
use cyb_tools::{median, workspace_root};
use std::hint::black_box;
use std::path::PathBuf;
use std::process::{Command, ExitCode};
use std::time::Instant;

#[derive(Parser)]
#[command(name = "cyb-bench-mpc", about = "MPC solve time on the host, against CasADi")]
struct Args {
    /// Instance file (drag off: the CasADi problem has no drag).
    #[arg(long, default_value = "tools/mpc-instances/figure8_timeopt_nodrag.json")]
    instances: PathBuf,
    /// Instance file flown with drag, timed for our solver only (empty: skip).
    #[arg(long, default_value = "tools/mpc-instances/figure8_timeopt.json")]
    drag_instances: PathBuf,
    /// Timed solves per instance for our solver.
    #[arg(long, default_value_t = 50)]
    repeats: usize,
    /// Python with CasADi installed (e.g. target/casadi-venv/bin/python); none skips CasADi.
    #[arg(long)]
    python: Option<PathBuf>,
    /// Timed solves per instance for CasADi.
    #[arg(long, default_value_t = 3)]
    casadi_repeats: usize,
    /// Enforce the target and the cost agreement.
    #[arg(long)]
    check: bool,
    /// Smallest speed-up over CasADi's one-iteration SQP accepted with --check.
    #[arg(long, default_value_t = 10.0)]
    min_ratio: f64,
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("cyb-bench-mpc: {e}");
            ExitCode::from(2)
        }
    }
}

/// Timed solves of every instance: (µs per solve, final cost per instance, iterations per instance).
fn time_ours(file: &InstanceFile, iterations: u8, repeats: usize) -> (Vec<f64>, Vec<f64>, Vec<u8>) {
    let h = file.model.horizon;
    let dynamics = file.dynamics();
    let mut settings: SolverSettings = file.settings(h, iterations);
    settings.kkt_tolerance = 1e-4;
    let mut times = Vec::new();
    let mut costs = Vec::new();
    let mut iters = Vec::new();
    for i in 0..file.instances.len() {
        let cost = file.cost(i, h);
        let x0 = file.x0(i);
        let mut last = None;
        for r in 0..=repeats {
            let mut solver = Solver::<MAX_HORIZON>::new(settings).expect("instance settings are valid");
            solver.set_inputs(|k| file.warm(i, k));
            let start = Instant::now();
            let report = black_box(&mut solver).solve(black_box(&x0), &dynamics, &cost);
            let us = start.elapsed().as_secs_f64() * 1e6;
            if r > 0 {
                times.push(us);
            }
            last = Some(report);
        }
        let report = last.expect("at least one solve");
        costs.push(report.cost as f64);
        iters.push(report.iterations);
    }
    (times, costs, iters)
}

fn p90(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.total_cmp(b));
    s.get(((s.len() as f64 * 0.9) as usize).min(s.len().saturating_sub(1))).copied().unwrap_or(f64::NAN)
}

/// What the CasADi script reports for one solver.
struct CasadiRow {
    median_us: f64,
    p90_us: f64,
    costs: Vec<f64>,
    iterations: f64,
}

fn run_casadi(
    python: &PathBuf,
    file: &PathBuf,
    repeats: usize,
) -> Result<(String, CasadiRow, CasadiRow), String> {
    let script = workspace_root().join("tools/casadi/bench_casadi.py");
    let out = Command::new(python)
        .arg(&script)
        .arg(file)
        .args(["--json", "--repeats", &repeats.to_string()])
        .output()
        .map_err(|e| format!("{}: {e}", python.display()))?;
    if !out.status.success() {
        return Err(format!("bench_casadi.py failed: {}", String::from_utf8_lossy(&out.stderr)));
    }
    let v: serde_json::Value =
        serde_json::from_slice(&out.stdout).map_err(|e| format!("bench_casadi.py output: {e}"))?;
    let row = |name: &str| -> Result<CasadiRow, String> {
        let s = &v["solvers"][name];
        let num = |k: &str| s[k].as_f64().ok_or(format!("bench_casadi.py: solvers.{name}.{k} missing"));
        let costs = s["rollout_costs"]
            .as_array()
            .or_else(|| s["costs"].as_array())
            .ok_or(format!("bench_casadi.py: solvers.{name}.costs missing"))?
            .iter()
            .filter_map(|c| c.as_f64())
            .collect();
        Ok(CasadiRow {
            median_us: num("median_us")?,
            p90_us: num("p90_us")?,
            costs,
            iterations: num("iterations_median")?,
        })
    };
    let version = v["casadi_version"].as_str().unwrap_or("?").to_string();
    Ok((version, row("ipopt")?, row("sqp1")?))
}

fn run(args: Args) -> Result<bool, String> {
    let root = workspace_root();
    let resolve = |p: &PathBuf| if p.is_absolute() { p.clone() } else { root.join(p) };
    let path = resolve(&args.instances);
    let file = InstanceFile::read(&path)?;
    if file.model.drag.is_some() {
        return Err(format!("{}: has drag; CasADi poses the drag-free problem", path.display()));
    }
    let n = file.instances.len();
    println!(
        "MPC solve time on the host: {} instances of {} (N = {}, dt = {} s), {} timed solves each\n",
        n,
        path.file_name().and_then(|s| s.to_str()).unwrap_or("?"),
        file.model.horizon,
        file.model.dt_s,
        args.repeats
    );

    let (rti, _, _) = time_ours(&file, 1, args.repeats);
    let (conv, conv_costs, conv_iters) = time_ours(&file, 20, args.repeats.div_ceil(5));
    let rti_median = median(&rti);
    let mut rows: Vec<(String, f64, f64, String)> = vec![
        ("cyb, real-time iteration (1 GN iteration)".into(), rti_median, p90(&rti), "1".into()),
        (
            "cyb, to convergence (≤ 20 iterations, line search)".into(),
            median(&conv),
            p90(&conv),
            format!("{}", median(&conv_iters.iter().map(|&i| i as f64).collect::<Vec<_>>())),
        ),
    ];
    let drag_path = resolve(&args.drag_instances);
    if !args.drag_instances.as_os_str().is_empty() {
        let drag = InstanceFile::read(&drag_path)?;
        let (t, _, _) = time_ours(&drag, 1, args.repeats);
        rows.push((
            "cyb, real-time iteration, drag model (as flown)".into(),
            median(&t),
            p90(&t),
            "1".into(),
        ));
    }

    let mut ok = true;
    let mut notes = Vec::new();
    if let Some(python) = &args.python {
        let (version, ipopt, sqp1) = run_casadi(python, &path, args.casadi_repeats)?;
        rows.push((
            format!("CasADi {version} IPOPT, to convergence"),
            ipopt.median_us,
            ipopt.p90_us,
            format!("{}", ipopt.iterations),
        ));
        rows.push((
            format!("CasADi {version} sqpmethod, 1 iteration (qrqp)"),
            sqp1.median_us,
            sqp1.p90_us,
            "1".into(),
        ));
        let ratio = sqp1.median_us / rti_median;
        let pass = ratio >= args.min_ratio;
        notes.push(format!(
            "target: ≥ {}× faster than CasADi's one-iteration SQP: {:.0}× — {}",
            args.min_ratio,
            ratio,
            if pass { "PASS" } else { "MISS" }
        ));
        ok &= pass;
        // Our converged cost against IPOPT's optimum, instance by instance.
        let rel: Vec<f64> = conv_costs
            .iter()
            .zip(&ipopt.costs)
            .map(|(ours, theirs)| (ours - theirs) / theirs.abs().max(1e-9))
            .collect();
        let worst = rel.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        notes.push(format!(
            "converged cost against IPOPT's optimum, (ours − IPOPT)/IPOPT: median {:+.2e}, worst {:+.2e} over {} instances",
            median(&rel),
            worst,
            rel.len()
        ));
        if rel.len() != n || worst > 0.01 {
            notes.push("  our solver ends more than 1 % above IPOPT's optimum on some instance".into());
            ok = false;
        }
    } else {
        notes.push("CasADi skipped (no --python)".into());
        ok &= !args.check;
    }

    println!("| solver | median µs/solve | p90 µs | iterations | × our RTI |");
    println!("|---|---:|---:|---:|---:|");
    for (name, med, p, iters) in &rows {
        println!("| {name} | {med:.1} | {p:.1} | {iters} | {:.1} |", med / rti_median);
    }
    println!();
    for n in notes {
        println!("{n}");
    }
    Ok(ok || !args.check)
}
