//! `cyb-bench-inner`: host cost of one inner-loop step plus allocation, as medians.
//!
//! Each row runs one controller (and its WLS allocation) through `cyb_bench_scenarios::inner`'s
//! slowly varying 1 kHz hover manoeuvre (the Cortex-M7 counts use the same inputs). The rows are
//! INDI + WLS (spin-up term off, the default, and on), PID + WLS, and WLS alone on an unsaturated
//! request, on a slow saturated sweep (large
//! roll and yaw at high thrust, warm-started from the previous step) and on the same sweep from a cold
//! start every call. Inputs are computed before each batch and read through `black_box`, so only the
//! step is timed. One untimed batch warms up; the table gives the median over batches of the mean
//! cost per step, the spread, and the WLS iterations per call (median/max over every timed call).
//! Run it in release mode; the machine is shared, so read ratios rather than absolutes.

use clap::Parser;
use cyb_bench_scenarios::inner::{DT_S, flight, saturated, unsaturated};
use cyb_core::allocation::{WlsAllocation, WlsConfig};
use cyb_core::control::inner::{IndiConfig, IndiController, PidGains, PidRateController};
use cyb_core::graph::{Allocated, Allocation, InnerController};
use cyb_core::vehicle::VehicleParams;
use cyb_tools::median;
use std::hint::black_box;
use std::time::Instant;

#[derive(Parser)]
#[command(name = "cyb-bench-inner", about = "Host cost of inner loop + allocation (medians)")]
struct Args {
    /// Timed batches per row.
    #[arg(long, default_value_t = 15)]
    batches: usize,
    /// Steps per batch.
    #[arg(long, default_value_t = 2000)]
    per_batch: usize,
}

/// Nanoseconds per step (median, min, max over batches) and WLS iterations per call (median, max).
struct Row {
    ns: (f64, f64, f64),
    iterations: (f64, u8),
}

/// Runs `step` on `input(k)` for one untimed batch, then `args.batches` timed ones; `k` keeps counting.
fn bench<T>(args: &Args, input: impl Fn(u64) -> T, mut step: impl FnMut(&T) -> Allocated) -> Row {
    let mut per_step_ns = Vec::with_capacity(args.batches);
    let mut iterations = Vec::with_capacity(args.batches * args.per_batch);
    let mut k = 0;
    for batch in 0..=args.batches {
        let inputs: Vec<T> = (k..k + args.per_batch as u64).map(&input).collect();
        k += args.per_batch as u64;
        let start = iterations.len();
        let t = Instant::now();
        for x in &inputs {
            let out = black_box(step(black_box(x)));
            iterations.push(out.iterations);
        }
        let elapsed_ns = t.elapsed().as_nanos() as f64;
        if batch == 0 {
            iterations.truncate(start); // the warm-up batch
        } else {
            per_step_ns.push(elapsed_ns / args.per_batch as f64);
        }
    }
    let min = per_step_ns.iter().copied().fold(f64::INFINITY, f64::min);
    let max = per_step_ns.iter().copied().fold(0.0, f64::max);
    let it: Vec<f64> = iterations.iter().map(|&i| f64::from(i)).collect();
    Row {
        ns: (median(&per_step_ns), min, max),
        iterations: (median(&it), iterations.iter().copied().max().unwrap_or(0)),
    }
}

/// One inner-loop step and its allocation, on the flight inputs.
fn inner_with_wls(
    args: &Args,
    v: &VehicleParams,
    mut inner: impl InnerController,
    mut wls: WlsAllocation,
) -> Row {
    bench(
        args,
        |k| flight(v, k),
        |x| {
            let out = inner.update(&x.command, &x.state, &x.inputs, DT_S).expect("finite inputs");
            wls.allocate(&out.wrench, out.spin_up.as_ref())
        },
    )
}

fn main() {
    let args = Args::parse();
    if cfg!(debug_assertions) {
        eprintln!("warning: debug build; use --release");
    }
    let v = VehicleParams::reference();
    let wls = || WlsAllocation::new(&v, WlsConfig::default()).expect("reference vehicle allocates");

    let indi = IndiController::new(&v, IndiConfig::default()).expect("reference INDI config");
    let indi_row = inner_with_wls(&args, &v, indi, wls());
    let spin_up = IndiConfig { spin_up: true, ..IndiConfig::default() };
    let indi_g2 = IndiController::new(&v, spin_up).expect("reference INDI config");
    let indi_g2_row = inner_with_wls(&args, &v, indi_g2, wls());
    let pid_row = inner_with_wls(&args, &v, PidRateController::new(&v, PidGains::default()), wls());
    let mut a = wls();
    let unsaturated_row = bench(&args, |k| unsaturated(&v, k), |w| a.allocate(w, None));
    let mut a = wls();
    let saturated_row = bench(&args, saturated, |w| a.allocate(w, None));
    let mut a = wls();
    let cold_row = bench(&args, saturated, |w| {
        a.reset();
        a.allocate(w, None)
    });

    println!(
        "host ({}, release): µs per 1 kHz step; Cortex-M7 instruction counts: `cyb-m7-count`.",
        std::env::consts::ARCH
    );
    println!();
    println!("| step | median [µs] | min [µs] | max [µs] | vs PID+WLS | WLS iterations (median/max) |");
    println!("|---|---:|---:|---:|---:|---:|");
    let pid_ns = pid_row.ns.0;
    for (name, row) in [
        ("INDI + WLS (default, spin-up off)", &indi_row),
        ("INDI + WLS (spin-up on)", &indi_g2_row),
        ("PID + WLS", &pid_row),
        ("WLS alone, unsaturated", &unsaturated_row),
        ("WLS alone, saturated sweep (warm start)", &saturated_row),
        ("WLS alone, saturated sweep (cold start each call)", &cold_row),
    ] {
        let (med, min, max) = row.ns;
        println!(
            "| {name} | {:.3} | {:.3} | {:.3} | {:.2}× | {}/{} |",
            med / 1e3,
            min / 1e3,
            max / 1e3,
            med / pid_ns,
            row.iterations.0,
            row.iterations.1
        );
    }
}
