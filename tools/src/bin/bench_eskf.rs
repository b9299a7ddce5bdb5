//! `cyb-bench-eskf`: host cost of one ESKF predict step and of each update, as medians.
//!
//! A filter is aligned and initialised on a still vehicle, then each operation runs in batches on
//! fresh copies; the table gives the median over batches of the mean cost per operation, and the
//! spread. Delayed updates arrive at their sensor's rate (MoCap 200 Hz, 5 ms late; GNSS 10 Hz, 50 ms
//! late) with the IMU steps between them untimed, and include their replay.
//! Run it in release mode; the machine is shared, so read ratios rather than absolutes.

use clap::Parser;
use cyb_core::estimation::{Eskf, EskfConfig};
use cyb_core::frames::{Attitude, Vec3};
use cyb_core::graph::Estimator;
use cyb_core::time::TimeUs;
use cyb_core::types::{BaroSample, ImuSample, MagSample, Odometry, OdometrySource};
use cyb_tools::median;
use std::hint::black_box;
use std::time::Instant;

#[derive(Parser)]
#[command(name = "cyb-bench-eskf", about = "Host cost of ESKF predict and updates (medians)")]
struct Args {
    /// Batches per operation.
    #[arg(long, default_value_t = 15)]
    batches: usize,
    /// Operations per batch.
    #[arg(long, default_value_t = 200)]
    per_batch: usize,
}

fn imu(k: u64) -> ImuSample {
    // A still vehicle with a little deterministic jitter so nothing is exactly zero.
    let j = ((k * 2654435761) % 1000) as f32 * 1e-6;
    ImuSample {
        time: TimeUs(k * 1000),
        gyro_radps: Vec3::new(j, -j, 0.5 * j),
        accel_mps2: Vec3::new(j, j, 9.81 + j),
    }
}

fn mocap(k: u64) -> Odometry {
    Odometry {
        time: TimeUs(k * 1000),
        source: OdometrySource::MoCap,
        position_m: Vec3::new(0.0, 0.0, 1.0),
        position_std_m: 0.001,
        attitude: Some(Attitude::identity()),
        attitude_std_rad: 0.0087,
        velocity_mps: None,
        velocity_std_mps: 0.0,
    }
}

fn gnss(k: u64) -> Odometry {
    Odometry {
        source: OdometrySource::Gnss,
        attitude: None,
        position_std_m: 0.02,
        velocity_mps: Some(Vec3::zeros()),
        velocity_std_mps: 0.05,
        ..mocap(k)
    }
}

/// A filter that has aligned, initialised and run 2 s with MoCap; the next IMU step is `k`.
fn converged() -> (Eskf, u64) {
    let mut f = Eskf::new(EskfConfig::default());
    let mut k = 0;
    while k < 2300 {
        f.on_imu(&imu(k));
        if k >= 300 && k % 5 == 0 {
            f.on_odometry(&mocap(k));
        }
        k += 1;
    }
    (f, k)
}

/// Median over batches of the mean nanoseconds of `op(filter, step)`; `prepare` runs untimed first.
fn bench(
    args: &Args,
    mut prepare: impl FnMut(&mut Eskf, u64),
    mut op: impl FnMut(&mut Eskf, u64),
) -> (f64, f64, f64) {
    let (base, k0) = converged();
    let mut per_op = Vec::new();
    for _ in 0..args.batches {
        let mut f = base.clone();
        let mut total = 0.0;
        for i in 0..args.per_batch as u64 {
            let k = k0 + i;
            prepare(&mut f, k);
            let t = Instant::now();
            op(&mut f, k);
            total += t.elapsed().as_nanos() as f64;
        }
        per_op.push(total / args.per_batch as f64);
        black_box(&f);
    }
    let min = per_op.iter().copied().fold(f64::INFINITY, f64::min);
    let max = per_op.iter().copied().fold(0.0, f64::max);
    (median(&per_op), min, max)
}

/// Like [`bench`] for a measurement that arrives every `period` IMU steps: the `period` IMU steps
/// before each call run untimed, so each timed call replays what it would at that rate.
fn bench_every(args: &Args, period: u64, mut op: impl FnMut(&mut Eskf, u64)) -> (f64, f64, f64) {
    let k0 = converged().1;
    // The i-th call of a batch happens after IMU steps k0 + i·period ..= k0 + (i + 1)·period − 1.
    let newest = move |k: u64| k0 + (k - k0 + 1) * period - 1;
    bench(
        args,
        |f, k| {
            let first = k0 + (k - k0) * period;
            for j in first..=newest(k) {
                f.on_imu(&imu(j));
            }
        },
        |f, k| op(f, newest(k)),
    )
}

fn main() {
    let args = Args::parse();
    if cfg!(debug_assertions) {
        eprintln!("warning: debug build; use --release");
    }
    println!("| operation | median [µs] | min [µs] | max [µs] | vs predict |");
    println!("|---|---:|---:|---:|---:|");
    let rows: Vec<(&str, (f64, f64, f64))> = vec![
        (
            "predict (one 1 kHz IMU step)",
            bench(
                &args,
                |_, _| {},
                |f, k| {
                    f.on_imu(&imu(k));
                },
            ),
        ),
        (
            "MoCap pose, on time",
            bench(
                &args,
                |f, k| {
                    f.on_imu(&imu(k));
                },
                |f, k| {
                    f.on_odometry(&mocap(k));
                },
            ),
        ),
        (
            "MoCap pose, 5 ms late at 200 Hz (with replay)",
            bench_every(&args, 5, |f, k| {
                f.on_odometry(&mocap(k - 5));
            }),
        ),
        (
            "GNSS pos+vel, on time",
            bench(
                &args,
                |f, k| {
                    f.on_imu(&imu(k));
                },
                |f, k| {
                    f.on_odometry(&gnss(k));
                },
            ),
        ),
        (
            "GNSS pos+vel, 50 ms late at 10 Hz (with replay)",
            bench_every(&args, 100, |f, k| {
                f.on_odometry(&gnss(k - 50));
            }),
        ),
        (
            "barometer",
            bench(
                &args,
                |f, k| {
                    f.on_imu(&imu(k));
                },
                |f, k| {
                    f.on_baro(&BaroSample { time: TimeUs(k * 1000), altitude_m: 1.0 });
                },
            ),
        ),
        (
            "magnetometer heading",
            bench(
                &args,
                |f, k| {
                    f.on_imu(&imu(k));
                },
                |f, k| {
                    f.on_mag(&MagSample { time: TimeUs(k * 1000), field_gauss: Vec3::new(0.0, 0.21, -0.43) });
                },
            ),
        ),
    ];
    let predict = rows[0].1.0;
    for (name, (med, min, max)) in &rows {
        println!(
            "| {name} | {:.2} | {:.2} | {:.2} | {:.1}× |",
            med / 1e3,
            min / 1e3,
            max / 1e3,
            med / predict
        );
    }
}
