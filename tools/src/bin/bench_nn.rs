//! `cyb-bench-nn`: host cost of one `nn` outer update, side by side with the geometric and the
//! MPCTC updates on the same states, as medians.
//!
//! Every row flies `cyb_bench_scenarios::outer`'s circle (the Cortex-M7 `nn` rows of `cyb-m7-count`
//! use the same inputs): the geometric update, the `nn` update with the baked policy (its features,
//! the MLP and its geometric prior), the MLP forward pass alone, the features alone, and one
//! MPCTC update (N = 20, one SQP iteration, warm-started along the circle). Inputs are built before
//! each batch and read through `black_box`, so only the update is timed. One untimed batch warms up;
//! the table gives the median over batches of the mean cost per call and the spread. Run it in
//! release mode; the machine is shared, so read the ratios rather than the absolutes.

use clap::Parser;
use cyb_bench_scenarios::outer::{Circle, step};
use cyb_core::control::mpc::PositionCost;
use cyb_core::control::outer::nn::features::features;
use cyb_core::control::outer::{GeometricController, GeometricGains, MpcController, MpcTuning, NnController};
use cyb_core::graph::OuterController;
use cyb_core::types::{Reference, VehicleState};
use cyb_core::vehicle::VehicleParams;
use cyb_tools::median;
use std::hint::black_box;
use std::time::Instant;

#[derive(Parser)]
#[command(
    name = "cyb-bench-nn",
    about = "Host cost of the nn outer update beside geometric and MPCTC (medians)"
)]
struct Args {
    /// Timed batches per row.
    #[arg(long, default_value_t = 15)]
    batches: usize,
    /// Calls per batch (the MPCTC row makes a tenth as many).
    #[arg(long, default_value_t = 2000)]
    per_batch: usize,
}

/// Nanoseconds per call: median, min, max over batches.
fn bench(args: &Args, per_batch: usize, mut call: impl FnMut(&(VehicleState, Reference))) -> (f64, f64, f64) {
    let mut per_call_ns = Vec::with_capacity(args.batches);
    let mut k = 0;
    for batch in 0..=args.batches {
        let inputs: Vec<(VehicleState, Reference)> = (k..k + per_batch as u64).map(step).collect();
        k += per_batch as u64;
        let t = Instant::now();
        for x in &inputs {
            call(black_box(x));
        }
        if batch > 0 {
            per_call_ns.push(t.elapsed().as_nanos() as f64 / per_batch as f64);
        }
    }
    let min = per_call_ns.iter().copied().fold(f64::INFINITY, f64::min);
    let max = per_call_ns.iter().copied().fold(0.0, f64::max);
    (median(&per_call_ns), min, max)
}

fn main() -> std::process::ExitCode {
    let args = Args::parse();
    if cfg!(debug_assertions) {
        eprintln!("warning: debug build; use --release");
    }
    let v = VehicleParams::reference();
    let gains = GeometricGains::agile();
    let mut nn = match NnController::baked(v, gains) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("cyb-bench-nn: the baked policy: {e}");
            return std::process::ExitCode::from(2);
        }
    };
    let mut faults = 0u32;
    let mut count = |r: Result<cyb_core::types::ThrustRates, _>| {
        if black_box(r).is_err() {
            faults += 1;
        }
    };
    let mut geo = GeometricController::new(v, gains);
    let geometric = bench(&args, args.per_batch, |(s, r)| count(geo.update(s, r, &Circle)));
    let update = bench(&args, args.per_batch, |(s, r)| count(nn.update(s, r, &Circle)));
    let policy = nn.policy().clone();
    let forward = bench(&args, args.per_batch, |(s, r)| {
        black_box(policy.infer(&features(s, r, &Circle)));
    });
    let feature_row = bench(&args, args.per_batch, |(s, r)| {
        black_box(features(s, r, &Circle));
    });
    let tuning = MpcTuning { solve_delay_us: 0, ..MpcTuning::default() };
    let mut mpc = match MpcController::new(v, tuning, PositionCost::Contour) {
        Ok(c) => c,
        Err(field) => {
            eprintln!("cyb-bench-nn: MPCTC tuning field {field} refused");
            return std::process::ExitCode::from(2);
        }
    };
    let mpctc = bench(&args, (args.per_batch / 10).max(1), |(s, r)| count(mpc.update(s, r, &Circle)));
    // The features are part of the forward row: the MLP alone is their difference.
    println!(
        "host ({}, release): µs per outer update on the circle; Cortex-M7 instruction counts: `cyb-m7-count`.",
        std::env::consts::ARCH
    );
    println!();
    println!("| update | median [µs] | min [µs] | max [µs] | vs nn update |");
    println!("|---|---:|---:|---:|---:|");
    for (name, (med, min, max)) in [
        ("geometric", geometric),
        ("nn (features + MLP 62-64-64-4 + geometric prior)", update),
        ("nn features + MLP forward", forward),
        ("nn features alone", feature_row),
        ("MPCTC (N = 20, one SQP iteration)", mpctc),
    ] {
        println!(
            "| {name} | {:.3} | {:.3} | {:.3} | {:.2}× |",
            med / 1e3,
            min / 1e3,
            max / 1e3,
            med / update.0
        );
    }
    if faults > 0 {
        println!("\n{faults} updates returned a fault (their cost is not a normal update's)");
    }
    std::process::ExitCode::SUCCESS
}
