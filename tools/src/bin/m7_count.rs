//! `cyb-m7-count`: Cortex-M7 instructions per call of flight-core operations, counted under QEMU.
//!
//! Builds the `cyb-m7-bench` firmware for `thumbv7em-none-eabihf` (release, `-C
//! target-cpu=cortex-m7`), runs it on QEMU's `mps2-an500` (a Cortex-M7) with `-icount shift=0`, so
//! the virtual clock advances 1 ns per instruction and SysTick counts instructions (see the
//! firmware's `counter` module), and prints markdown tables:
//!
//! - instructions per call of the ESKF, inner-loop and MPCTC operations (median, min and max over
//!   50 samples of 4 calls, or over the MPC instances, one call each);
//! - one MPCTC solve (real-time iteration) per horizon `N` = 2 … 20 on the instances of
//!   `tools/mpc-instances/figure8_timeopt.json`, beside the paper's published time, with the issue's
//!   target of [`MPCTC_TARGET`] instructions per `N` = 20 solve (PASS/MISS, informational);
//! - each component's RAM (`size_of` of its state, reported by the firmware) and flash (the sizes
//!   of its functions in the firmware's ELF, see [`flash`]).
//!
//! The run fails (exit 1) when the calibration loop's count is off by more than
//! [`CALIBRATION_TOLERANCE`] or its slope is not two instructions per iteration, when a row reports
//! controller, estimator or solver faults, when the firmware panics, or (`--check-baseline`) when a
//! baselined row's median exceeds its baseline by more than [`BASELINE_TOLERANCE`]; exit 2 means it
//! could not run (no QEMU, a failed build, a timeout, an unreadable baseline). These are
//! instructions, not cycles.

use clap::Parser;
use cyb_tools::workspace_root;
use object::{Object, ObjectSection, ObjectSymbol, SymbolKind};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};
use std::time::{Duration, Instant};

/// The firmware's target triple.
const TARGET: &str = "thumbv7em-none-eabihf";

/// The firmware's code-generation flags, as `CARGO_ENCODED_RUSTFLAGS` (arguments separated by
/// 0x1f). The same list as `.cargo/config.toml`'s for the target, so this build and a plain `cargo
/// build` of the firmware share their artifacts; passing it here keeps a `RUSTFLAGS` in the
/// environment from changing what is measured.
const RUSTFLAGS: &str = "-C\x1ftarget-cpu=cortex-m7";

/// What to say when QEMU is missing.
const NO_QEMU: &str = "qemu-system-arm is not installed: `apt-get install qemu-system-arm`";

/// Largest relative error of a calibration count accepted.
const CALIBRATION_TOLERANCE: f64 = 0.03;

/// Instructions per iteration of the calibration loop (`subs`, `bne`).
const CALIBRATION_SLOPE: f64 = 2.0;

/// A baselined row fails `--check-baseline` when its median exceeds the baseline by more than this
/// fraction.
const BASELINE_TOLERANCE: f64 = 0.10;

/// The target for one MPCTC solve at `N` = 20 [instructions].
const MPCTC_TARGET: u64 = 600_000;

/// The clock of the paper's board (STM32H7) [MHz].
const PAPER_CLOCK_MHZ: f64 = 480.0;

/// The paper's published MPCTC solve times at 480 MHz: `(N, µs)`. Only the two endpoints are
/// published; the table interpolates linearly between them.
const PAPER_ENDPOINTS_US: [(u64, f64); 2] = [(2, 579.0), (20, 4302.0)];

/// The clock the budget is held against [Hz]: the STM32H743's 480 MHz.
const BUDGET_CLOCK_HZ: f64 = 480.0e6;

/// The baseline name of the `N` = 20 solve row.
const N20_ROW: &str = "MPCTC solve (N=20)";

#[derive(Parser)]
#[command(name = "cyb-m7-count", about = "Cortex-M7 instruction counts under QEMU mps2-an500")]
struct Args {
    /// Run this firmware ELF instead of building `cyb-m7-bench`.
    #[arg(long)]
    elf: Option<PathBuf>,
    /// Give up on QEMU after this many seconds.
    #[arg(long, default_value_t = 120)]
    timeout_s: u64,
    /// Fail (exit 1) when a row of this baseline file grew by more than 10 %.
    #[arg(long)]
    check_baseline: Option<PathBuf>,
    /// Write the medians of this run to this baseline file.
    #[arg(long)]
    write_baseline: Option<PathBuf>,
    /// List every function of the image with where its flash was counted.
    #[arg(long)]
    functions: bool,
}

/// A calibration record: a loop of known length and what the counter saw.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Calibration {
    iterations: u64,
    expected: u64,
    measured: u64,
}

/// An operation's instructions per call.
#[derive(Clone, Debug, PartialEq)]
struct Row {
    name: String,
    median: u64,
    min: u64,
    max: u64,
    faults: u64,
}

/// One horizon's MPCTC solves, over the instances.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Horizon {
    horizon: u64,
    median: u64,
    min: u64,
    max: u64,
    faults: u64,
}

/// `size_of` of a component's state on the target.
#[derive(Clone, Debug, PartialEq)]
struct Size {
    component: String,
    type_name: String,
    bytes: u64,
}

/// Everything the firmware reported.
#[derive(Debug, Default, PartialEq)]
struct Report {
    calibration: Vec<Calibration>,
    rows: Vec<Row>,
    /// The MPC instances: how many, and where they came from.
    instances: Option<(u64, String)>,
    horizons: Vec<Horizon>,
    sizes: Vec<Size>,
    /// The stack's high-water mark and the room it has, in bytes.
    stack: Option<(u64, u64)>,
    done: bool,
    panic: Option<String>,
}

impl Report {
    /// Every row the baseline can name, with its median: the operation rows and the `N` = 20 solve.
    fn medians(&self) -> Vec<(String, u64)> {
        let mut medians: Vec<(String, u64)> = self.rows.iter().map(|r| (r.name.clone(), r.median)).collect();
        if let Some(h) = self.horizons.iter().find(|h| h.horizon == 20) {
            medians.push((N20_ROW.to_string(), h.median));
        }
        medians
    }
}

fn number(field: Option<&str>, line: &str) -> Result<u64, String> {
    field.and_then(|f| f.trim().parse().ok()).ok_or_else(|| format!("malformed firmware record: {line:?}"))
}

fn text<'a>(field: Option<&'a str>, line: &str) -> Result<&'a str, String> {
    field.ok_or_else(|| format!("malformed firmware record: {line:?}"))
}

/// Parses the firmware's tab-separated records; lines that are not records (QEMU's own) are skipped.
fn parse(output: &str) -> Result<Report, String> {
    let mut report = Report::default();
    for line in output.lines() {
        let mut f = line.trim_end_matches('\r').split('\t');
        match f.next() {
            Some("calibration") => {
                let iterations = number(f.next(), line)?;
                let expected = number(f.next(), line)?;
                let measured = number(f.next(), line)?;
                report.calibration.push(Calibration { iterations, expected, measured });
            }
            Some("row") => {
                let name = text(f.next(), line)?;
                report.rows.push(Row {
                    name: name.to_string(),
                    median: number(f.next(), line)?,
                    min: number(f.next(), line)?,
                    max: number(f.next(), line)?,
                    faults: number(f.next(), line)?,
                });
            }
            Some("instances") => {
                let count = number(f.next(), line)?;
                report.instances = Some((count, text(f.next(), line)?.to_string()));
            }
            Some("horizon") => report.horizons.push(Horizon {
                horizon: number(f.next(), line)?,
                median: number(f.next(), line)?,
                min: number(f.next(), line)?,
                max: number(f.next(), line)?,
                faults: number(f.next(), line)?,
            }),
            Some("size") => {
                let component = text(f.next(), line)?.to_string();
                let type_name = text(f.next(), line)?.to_string();
                report.sizes.push(Size { component, type_name, bytes: number(f.next(), line)? });
            }
            Some("stack") => report.stack = Some((number(f.next(), line)?, number(f.next(), line)?)),
            Some("done") => report.done = true,
            Some("panic") => report.panic = Some(f.collect::<Vec<_>>().join("\t")),
            _ => {}
        }
    }
    Ok(report)
}

/// Checks each count against its loop's length and the slope between the two longest loops.
fn check_calibration(calibration: &[Calibration]) -> Result<f64, String> {
    if calibration.len() < 2 {
        return Err("the firmware reported fewer than two calibration loops".into());
    }
    for c in calibration {
        let error = (c.measured as f64 - c.expected as f64).abs() / c.expected as f64;
        if error > CALIBRATION_TOLERANCE {
            return Err(format!(
                "calibration loop of {} iterations: counted {} instructions, expected {} ({:.1} % off)",
                c.iterations,
                c.measured,
                c.expected,
                100.0 * error
            ));
        }
    }
    let (a, b) = (calibration[calibration.len() - 2], calibration[calibration.len() - 1]);
    let slope = (b.measured as f64 - a.measured as f64) / (b.iterations as f64 - a.iterations as f64);
    if (slope / CALIBRATION_SLOPE - 1.0).abs() > 0.01 {
        return Err(format!("calibration slope {slope:.4} instructions per iteration, expected 2"));
    }
    Ok(slope)
}

/// Fails with the install command when `qemu-system-arm` cannot be started.
fn check_qemu() -> Result<(), String> {
    match Command::new("qemu-system-arm").arg("--version").stdout(Stdio::null()).status() {
        Ok(status) if status.success() => Ok(()),
        Ok(status) => Err(format!("`qemu-system-arm --version` exited with {status}")),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(NO_QEMU.into()),
        Err(e) => Err(format!("cannot start qemu-system-arm: {e}")),
    }
}

/// Builds the firmware and returns its ELF.
fn build_firmware() -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let output = Command::new(cargo)
        .current_dir(workspace_root())
        .env("CARGO_ENCODED_RUSTFLAGS", RUSTFLAGS)
        .args(["build", "--quiet", "--release", "-p", "cyb-m7-bench", "--target", TARGET])
        .args(["--message-format=json-render-diagnostics"])
        .stderr(Stdio::inherit())
        .output()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !output.status.success() {
        return Err(format!(
            "building cyb-m7-bench for {TARGET} failed (is the target installed? `rustup target add {TARGET}`)"
        ));
    }
    String::from_utf8_lossy(&output.stdout)
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .filter(|m| m["reason"] == "compiler-artifact" && m["target"]["name"] == "cyb-m7-bench")
        .find_map(|m| m["executable"].as_str().map(PathBuf::from))
        .ok_or_else(|| "cargo built cyb-m7-bench but named no executable".into())
}

/// Runs `elf` on QEMU and returns what it printed, killing QEMU after `timeout`.
fn run_qemu(elf: &Path, timeout: Duration) -> Result<String, String> {
    let mut child = Command::new("qemu-system-arm")
        .args(["-M", "mps2-an500", "-cpu", "cortex-m7", "-nographic"])
        .args(["-semihosting-config", "enable=on,target=native", "-icount", "shift=0"])
        .arg("-kernel")
        .arg(elf)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .map_err(|e| {
            if e.kind() == std::io::ErrorKind::NotFound {
                NO_QEMU.to_string()
            } else {
                format!("cannot start qemu-system-arm: {e}")
            }
        })?;
    let mut stdout = child.stdout.take().ok_or("qemu-system-arm has no stdout pipe")?;
    let reader = std::thread::spawn(move || {
        let mut text = String::new();
        stdout.read_to_string(&mut text).map(|_| text)
    });
    let deadline = Instant::now() + timeout;
    let status = loop {
        match child.try_wait().map_err(|e| format!("waiting for qemu-system-arm: {e}"))? {
            Some(status) => break status,
            None if Instant::now() >= deadline => {
                // Best effort: QEMU may exit between the check and the kill.
                let _ = child.kill();
                let _ = child.wait();
                return Err(format!("qemu-system-arm ran past {} s; killed it", timeout.as_secs()));
            }
            None => std::thread::sleep(Duration::from_millis(50)),
        }
    };
    let text = reader
        .join()
        .map_err(|_| "the qemu output reader panicked".to_string())?
        .map_err(|e| format!("reading qemu output: {e}"))?;
    if !status.success() {
        return Err(format!("qemu-system-arm exited with {status}; it printed:\n{text}"));
    }
    Ok(text)
}

/// The paper's MPCTC solve time at horizon `n` [µs] and whether it was published (else it is the
/// linear interpolation between the two published endpoints).
fn paper_us(n: u64) -> (f64, bool) {
    let [(n0, t0), (n1, t1)] = PAPER_ENDPOINTS_US;
    let published = n == n0 || n == n1;
    (t0 + (t1 - t0) * (n as f64 - n0 as f64) / (n1 as f64 - n0 as f64), published)
}

/// `1234567` → `1,234,567`.
fn grouped(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

fn print_operations(report: &Report) {
    println!("| operation | instructions per call (median) | min | max |");
    println!("|---|---:|---:|---:|");
    for r in &report.rows {
        println!("| {} | {} | {} | {} |", r.name, grouped(r.median), grouped(r.min), grouped(r.max));
    }
}

fn print_horizons(report: &Report) {
    if report.horizons.is_empty() {
        return;
    }
    println!();
    match &report.instances {
        Some((count, source)) => println!(
            "MPCTC: one solve (real-time iteration: one Gauss–Newton iteration) per instance, {count} \
             instances per horizon ({source}):"
        ),
        None => println!("MPCTC: one solve (real-time iteration) per instance:"),
    }
    println!();
    println!(
        "| N | instructions per solve (median) | min | max | per stage | at 480 MHz, 1 instruction/cycle [µs] ¹ \
         | paper [µs] ² | paper [cycles at 480 MHz] ² | faults |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for h in &report.horizons {
        let (us, published) = paper_us(h.horizon);
        let mark = if published { "" } else { " *" };
        println!(
            "| {} | {} | {} | {} | {} | {:.0} | {:.0}{mark} | {}{mark} | {} |",
            h.horizon,
            grouped(h.median),
            grouped(h.min),
            grouped(h.max),
            grouped(h.median / h.horizon.max(1)),
            h.median as f64 / PAPER_CLOCK_MHZ,
            us,
            grouped((us * PAPER_CLOCK_MHZ).round() as u64),
            h.faults,
        );
    }
    println!();
    println!(
        "¹ Instructions stand in for cycles: QEMU counts instructions, and a Cortex-M7 dual-issues (fewer \
         cycles than instructions) and stalls (more); cache, TCM and flash wait states are not modelled."
    );
    println!(
        "² The paper publishes only N = 2 (579 µs) and N = 20 (4302 µs: 4.29 ms mean per solve, about 2.06 M \
         cycles, ~211 µs per stage) at 480 MHz; rows marked * are linear interpolation between the two \
         published endpoints, not published figures."
    );
    if let Some(h) = report.horizons.iter().find(|h| h.horizon == 20) {
        let verdict = if h.median <= MPCTC_TARGET { "PASS" } else { "MISS" };
        println!();
        println!(
            "target: at most {} instructions per N = 20 MPCTC solve: {} ({} counted, {:.2}× the target)",
            grouped(MPCTC_TARGET),
            verdict,
            grouped(h.median),
            h.median as f64 / MPCTC_TARGET as f64
        );
    }
}

fn print_report(report: &Report, slope: f64, flags: &str) {
    println!("Cortex-M7 (QEMU mps2-an500, -icount shift=0; {flags}): instructions per call, not cycles.");
    println!();
    print_operations(report);
    print_horizons(report);
    println!();
    let loops: Vec<String> = report
        .calibration
        .iter()
        .map(|c| format!("{} → {} (expected {})", c.iterations, c.measured, c.expected))
        .collect();
    println!("calibration, loop iterations → instructions counted: {}", loops.join(", "));
    println!("calibration slope: {slope:.4} instructions per iteration (expected 2)");
    if let Some((used, available)) = report.stack {
        println!("stack high-water mark: {used} of {available} bytes");
    }
}

/// The per-control-cycle budget: the counted operations at the rates the flight stack runs them,
/// against a 480 MHz Cortex-M7.
///
/// Assumption: one instruction per cycle. The M7 is dual-issue, so it can retire more than one,
/// but flash wait states, cache misses and FPU latencies cost cycles; an instruction count is an
/// estimate of the cycles, not a bound. Every operation is taken at its largest count (the `max`
/// column), at the rates of the simulator's default sensors (`cyb_sim::SensorsConfig`) and the
/// stack's default loops (`StackConfig`): ESKF predict at the IMU rate, each update at its sensor's
/// rate (the MoCap and GNSS updates arrive late and include their replay), INDI + WLS at the inner
/// rate, MPCTC (`N` = 20, the whole `MpcController::update`) at the MPC rate. Not counted: the
/// scheduler, supervisor and failsafe checks, the drivers and the MAVLink endpoint.
///
/// Three checks, indoors (MoCap) and outdoors (GNSS), each failing the run when over budget:
///
/// - the load per second, against 480 M instructions;
/// - the 1 kHz tick of the high-priority task, ESKF predict and INDI + WLS, against its 1 ms;
/// - the worst 10 ms period of the low-priority task, one MPCTC update and every late measurement
///   update that can arrive in it (`⌈rate · 10 ms⌉` of each), against the time the 1 kHz ticks
///   leave in it. The updates belong there, not in the 1 kHz tick: the GNSS update with its 50 ms
///   replay alone is about three ticks' worth.
mod budget {
    use super::*;
    use cyb_core::scheduler::StackConfig;
    use cyb_sim::SensorsConfig;

    /// One operation: what it is, its row, its calls per second, and whether it runs in the 1 kHz
    /// tick (else in the low-priority task).
    struct Line {
        what: &'static str,
        row: &'static str,
        rate_hz: f64,
        in_tick: bool,
    }

    /// The largest count of `row`.
    fn max_of(report: &Report, row: &str) -> Result<u64, String> {
        report
            .rows
            .iter()
            .find(|r| r.name == row)
            .map(|r| r.max)
            .ok_or_else(|| format!("no row `{row}` counted"))
    }

    /// `part` of `whole` as "P % (margin M %)".
    fn share(part: f64, whole: f64) -> String {
        let load = part / whole;
        format!("{:.1} % (margin {:.1} %)", 100.0 * load, 100.0 * (1.0 - load))
    }

    /// Prints the budget; returns what is over it.
    pub fn print(report: &Report) -> Result<Vec<String>, String> {
        let sensors = SensorsConfig::default();
        let stack = StackConfig::default();
        let lines = |what, row, rate_hz| {
            [
                Line {
                    what: "ESKF predict",
                    row: "ESKF predict (one 1 kHz IMU step)",
                    rate_hz: sensors.imu.timing.rate_hz,
                    in_tick: true,
                },
                Line {
                    what: "INDI + WLS",
                    row: "INDI + WLS (default, spin-up off)",
                    rate_hz: f64::from(stack.inner_rate_hz),
                    in_tick: true,
                },
                Line {
                    what: "MPCTC (N=20)",
                    row: "MPCTC update (N=20, whole MpcController::update)",
                    rate_hz: f64::from(stack.mpc_rate_hz),
                    in_tick: false,
                },
                Line { what, row, rate_hz, in_tick: false },
                Line {
                    what: "ESKF barometer",
                    row: "ESKF barometer",
                    rate_hz: sensors.baro.timing.rate_hz,
                    in_tick: false,
                },
                Line {
                    what: "ESKF magnetometer",
                    row: "ESKF magnetometer heading",
                    rate_hz: sensors.mag.timing.rate_hz,
                    in_tick: false,
                },
            ]
        };
        let views = [
            (
                "indoors (MoCap)",
                lines(
                    "ESKF MoCap pose (5 ms late, replay)",
                    "ESKF MoCap pose, 5 ms late at 200 Hz (with replay)",
                    sensors.mocap.timing.rate_hz,
                ),
            ),
            (
                "outdoors (GNSS)",
                lines(
                    "ESKF GNSS pos+vel (50 ms late, replay)",
                    "ESKF GNSS pos+vel, 50 ms late at 10 Hz (with replay)",
                    SensorsConfig::outdoor().gnss.timing.rate_hz,
                ),
            ),
        ];
        let tick_s = 1.0 / f64::from(stack.inner_rate_hz);
        let period_s = 1.0 / f64::from(stack.mpc_rate_hz);
        let mut over = Vec::new();
        println!();
        println!(
            "Per-control-cycle budget at {:.0} MHz, assuming 1 instruction per cycle (largest counts; the \
             scheduler, drivers and endpoint are not counted):",
            BUDGET_CLOCK_HZ / 1e6
        );
        for (name, lines) in &views {
            println!();
            println!("| {name} | task | instructions per call (max) | calls/s | instructions/s |");
            println!("|---|---|---:|---:|---:|");
            let (mut per_s, mut tick, mut period) = (0.0, 0.0, 0.0);
            for l in lines {
                let n = max_of(report, l.row)? as f64;
                per_s += n * l.rate_hz;
                if l.in_tick {
                    tick += n;
                } else {
                    // The most calls one period can hold.
                    period += n * (l.rate_hz * period_s - 1e-9).ceil();
                }
                let task = if l.in_tick { "1 kHz tick" } else { "low priority" };
                println!(
                    "| {} | {task} | {} | {} | {} |",
                    l.what,
                    grouped(n as u64),
                    l.rate_hz,
                    grouped((n * l.rate_hz).round() as u64)
                );
            }
            println!("| **total** | | | | **{}** |", grouped(per_s.round() as u64));
            let tick_budget = BUDGET_CLOCK_HZ * tick_s;
            let period_budget = BUDGET_CLOCK_HZ * period_s - tick * (period_s / tick_s);
            println!(
                "- per second: {} of {}: {}",
                grouped(per_s.round() as u64),
                grouped(BUDGET_CLOCK_HZ as u64),
                share(per_s, BUDGET_CLOCK_HZ)
            );
            println!(
                "- 1 kHz tick: {} of {}: {}",
                grouped(tick as u64),
                grouped(tick_budget as u64),
                share(tick, tick_budget)
            );
            println!(
                "- worst 10 ms period of the low-priority task: {} of the {} the ticks leave: {}",
                grouped(period as u64),
                grouped(period_budget.max(0.0) as u64),
                share(period, period_budget)
            );
            for (what, used, budget) in [
                ("per second", per_s, BUDGET_CLOCK_HZ),
                ("1 kHz tick", tick, tick_budget),
                ("10 ms period", period, period_budget),
            ] {
                if used > budget {
                    over.push(format!("{name}: the {what} is over budget ({})", share(used, budget)));
                }
            }
        }
        Ok(over)
    }
}

/// Flash of each component, from the firmware's ELF: its symbols, and the direct calls in its code.
///
/// - *Own functions*: the function symbols whose demangled path lies in one of the component's
///   modules ([`COMPONENTS`]; for a trait impl `<T as Trait>::f`, the path of `T`), monomorphised
///   generics included. Code the compiler inlined into a function of another path (the benchmark's,
///   say) is counted there, not here.
/// - *Exclusive callees*: the functions of no component (nalgebra, libm, core, other core modules)
///   that only this component reaches by direct calls (`bl`, `b.w` and branches that land on a
///   function's first instruction, decoded from its Thumb-2 code; literal pools, marked by `$d`
///   mapping symbols, are skipped), through functions that are its own or in no component. Calls
///   through function pointers and vtables are not followed.
/// - Functions reached from two or more components, or from a component and the benchmark harness
///   (`cyb_m7_bench`, `cyb_bench_scenarios`), are shared and counted in no component.
mod flash {
    use super::*;

    /// A component: its name, its module paths, and the paths of the functions its flash is counted
    /// from (`None`: all of its own).
    pub struct Component {
        pub name: &'static str,
        pub modules: &'static [&'static str],
        pub roots: Option<&'static [&'static str]>,
    }

    /// The components. MPCTC is counted from `MpcController`'s functions: the solver's generic
    /// functions are instantiated again by the benchmark itself (its horizon and step rows call
    /// `Solver::solve` and the steps directly), and those copies are no part of the controller.
    pub const COMPONENTS: [Component; 4] = [
        Component {
            name: "MPCTC",
            modules: &[
                "cyb_core::control::mpc::",
                "cyb_core::control::outer::mpc_controller::",
                "cyb_core::control::outer::mpc_tuning::",
            ],
            roots: Some(&["cyb_core::control::outer::mpc_controller::"]),
        },
        Component { name: "ESKF", modules: &["cyb_core::estimation::eskf::"], roots: None },
        Component { name: "INDI", modules: &["cyb_core::control::inner::indi::"], roots: None },
        Component { name: "WLS", modules: &["cyb_core::allocation::"], roots: None },
    ];

    /// The benchmark itself: it calls the components, and what it reaches besides is shared.
    const HARNESS: [&str; 2] = ["cyb_m7_bench::", "cyb_bench_scenarios::"];

    /// Group index of the harness (after the components).
    const HARNESS_GROUP: usize = COMPONENTS.len();

    /// Decodes one component of a legacy-mangled path (`$LT$` → `<`, `..` → `::`, …).
    fn unescape(part: &str) -> String {
        let part = if part.starts_with("_$") { &part[1..] } else { part };
        let mut out = String::new();
        let mut rest = part;
        while let Some(c) = rest.chars().next() {
            if let Some(r) = rest.strip_prefix("..") {
                out.push_str("::");
                rest = r;
                continue;
            }
            if c == '$'
                && let Some(end) = rest[1..].find('$')
            {
                let code = &rest[1..1 + end];
                let decoded = match code {
                    "SP" => Some('@'),
                    "BP" => Some('*'),
                    "RF" => Some('&'),
                    "LT" => Some('<'),
                    "GT" => Some('>'),
                    "LP" => Some('('),
                    "RP" => Some(')'),
                    "C" => Some(','),
                    _ => code
                        .strip_prefix('u')
                        .and_then(|hex| u32::from_str_radix(hex, 16).ok())
                        .and_then(char::from_u32),
                };
                if let Some(d) = decoded {
                    out.push(d);
                    rest = &rest[end + 2..];
                    continue;
                }
            }
            out.push(c);
            rest = &rest[c.len_utf8()..];
        }
        out
    }

    /// `<length><bytes>` runs of a mangled name, up to the first byte that is not a digit.
    fn length_prefixed(mut rest: &str) -> Option<(Vec<&str>, &str)> {
        let mut parts = Vec::new();
        loop {
            let digits = rest.bytes().take_while(u8::is_ascii_digit).count();
            if digits == 0 {
                return Some((parts, rest));
            }
            let len: usize = rest[..digits].parse().ok()?;
            parts.push(rest.get(digits..digits + len)?);
            rest = &rest[digits + len..];
        }
    }

    /// The demangled path of a symbol: Rust's legacy mangling (`_ZN…E`, the hash dropped), or for
    /// v0 (`_R…`, the precompiled core library's) the crate and the plain nested path, as far as it
    /// goes; any other name as it is.
    pub fn demangle(symbol: &str) -> String {
        let name = symbol.split(".llvm.").next().unwrap_or(symbol);
        if let Some(rest) = name.strip_prefix("_ZN")
            && let Some((mut parts, "E")) = length_prefixed(rest)
        {
            let is_hash = |p: &str| {
                p.len() == 17 && p.starts_with('h') && p[1..].bytes().all(|b| b.is_ascii_hexdigit())
            };
            if parts.len() > 1 && parts.last().is_some_and(|p| is_hash(p)) {
                parts.pop();
            }
            return parts.iter().map(|p| unescape(p)).collect::<Vec<_>>().join("::");
        }
        if let Some(rest) = name.strip_prefix("_R") {
            return demangle_v0(rest).unwrap_or_else(|| symbol.to_string());
        }
        symbol.to_string()
    }

    /// A v0 path made only of `N<namespace>` nestings over a crate root `C`: `crate::a::b`.
    fn demangle_v0(mut rest: &str) -> Option<String> {
        let mut depth = 0;
        while let Some(r) = rest.strip_prefix('N') {
            rest = r.get(1..)?;
            depth += 1;
        }
        rest = rest.strip_prefix('C')?;
        let mut parts = Vec::new();
        for _ in 0..=depth {
            if let Some(r) = rest.strip_prefix('s') {
                rest = &r[r.find('_')? + 1..];
            }
            let digits = rest.bytes().take_while(u8::is_ascii_digit).count();
            let len: usize = rest.get(..digits)?.parse().ok()?;
            rest = &rest[digits..];
            rest = rest.strip_prefix('_').unwrap_or(rest);
            parts.push(rest.get(..len)?);
            rest = &rest[len..];
        }
        Some(parts.join("::"))
    }

    /// The path that decides where a demangled name belongs: for `<T as Trait>::f` (or `<&T …`),
    /// the path of `T`.
    pub fn owner_path(name: &str) -> &str {
        name.trim_start_matches(['<', '&', '*']).trim_start_matches("mut ").trim_start_matches("const ")
    }

    fn group_of(name: &str) -> Option<usize> {
        let path = owner_path(name);
        if let Some(c) = COMPONENTS.iter().position(|c| c.modules.iter().any(|p| path.starts_with(p))) {
            return Some(c);
        }
        HARNESS.iter().any(|p| path.starts_with(p)).then_some(HARNESS_GROUP)
    }

    fn sign_extend(value: u32, bits: u32) -> i64 {
        let shift = 32 - bits;
        (((value << shift) as i32) >> shift) as i64
    }

    /// The branch target of the Thumb instruction `hw1` (`hw2`, if 32-bit) at `pc`, for `bl`, `b.w`
    /// (T3, T4) and the 16-bit `b` (T1, T2); `None` for any other instruction.
    pub fn branch_target(pc: u64, hw1: u16, hw2: Option<u16>) -> Option<u64> {
        let (hw1, base) = (u32::from(hw1), pc as i64 + 4);
        let offset = match hw2.map(u32::from) {
            Some(hw2) if hw1 >> 11 == 0b11110 && hw2 & 0x8000 != 0 => {
                let s = (hw1 >> 10) & 1;
                let (j1, j2) = ((hw2 >> 13) & 1, (hw2 >> 11) & 1);
                let imm11 = hw2 & 0x7ff;
                match hw2 & 0xd000 {
                    // BL (T1) and B.W (T4): S:I1:I2:imm10:imm11:0, I = !(J ^ S).
                    0xd000 | 0x9000 => {
                        let (i1, i2) = (!(j1 ^ s) & 1, !(j2 ^ s) & 1);
                        let imm = (s << 24) | (i1 << 23) | (i2 << 22) | ((hw1 & 0x3ff) << 12) | (imm11 << 1);
                        sign_extend(imm, 25)
                    }
                    // B<c>.W (T3): S:J2:J1:imm6:imm11:0; cond 111x is another instruction.
                    0x8000 if (hw1 >> 6) & 0xf < 0xe => {
                        let imm = (s << 20) | (j2 << 19) | (j1 << 18) | ((hw1 & 0x3f) << 12) | (imm11 << 1);
                        sign_extend(imm, 21)
                    }
                    _ => return None,
                }
            }
            Some(_) => return None,
            // B (T2): imm11:0.
            None if hw1 >> 11 == 0b11100 => sign_extend((hw1 & 0x7ff) << 1, 12),
            // B<c> (T1): imm8:0; cond 111x is UDF/SVC.
            None if hw1 >> 12 == 0b1101 && (hw1 >> 8) & 0xf < 0xe => sign_extend((hw1 & 0xff) << 1, 9),
            None => return None,
        };
        u64::try_from(base + offset).ok()
    }

    /// Whether the halfword `hw1` starts a 32-bit Thumb instruction.
    fn is_wide(hw1: u16) -> bool {
        matches!(hw1 >> 11, 0b11101..=0b11111)
    }

    /// The branch targets in `code` (the function at `start`), skipping the data ranges `data`
    /// (`[from, to)`, absolute addresses).
    pub fn branch_targets(start: u64, code: &[u8], data: &[(u64, u64)]) -> Vec<u64> {
        let half = |i: usize| code.get(i..i + 2).map(|b| u16::from_le_bytes([b[0], b[1]]));
        let mut targets = Vec::new();
        let mut i = 0;
        while let Some(hw1) = half(i) {
            let pc = start + i as u64;
            if let Some(&(_, to)) = data.iter().find(|(from, to)| (*from..*to).contains(&pc)) {
                i = (to - start) as usize;
                continue;
            }
            let hw2 = if is_wide(hw1) { half(i + 2) } else { None };
            targets.extend(branch_target(pc, hw1, hw2));
            i += if is_wide(hw1) { 4 } else { 2 };
        }
        targets
    }

    /// One function of the image.
    #[derive(Debug)]
    struct Function {
        name: String,
        size: u64,
        group: Option<usize>,
        calls: Vec<usize>,
    }

    /// One component's flash [bytes] and functions.
    #[derive(Clone, Copy, Debug, Default, PartialEq)]
    pub struct ComponentFlash {
        pub own: u64,
        pub own_functions: usize,
        pub callees: u64,
        pub callee_functions: usize,
        /// The part of `callees` in nalgebra.
        pub callees_nalgebra: u64,
        /// Functions of its modules that its roots do not reach (MPCTC: the benchmark's own
        /// instantiations of the solver), not counted in its flash.
        pub unrooted: u64,
        pub unrooted_functions: usize,
    }

    /// The whole image's split.
    #[derive(Debug, Default)]
    pub struct Flash {
        pub components: [ComponentFlash; COMPONENTS.len()],
        /// Functions reached from two or more groups (components, harness) [bytes, count].
        pub shared: (u64, usize),
        /// Functions of the harness, or reached from it alone.
        pub harness: (u64, usize),
        /// Functions no group reaches by a direct call (the reset handler, vtable targets, …).
        pub unreached: (u64, usize),
        /// Every function: where it was counted, its size and demangled name, largest first.
        pub functions: Vec<(String, u64, String)>,
        /// `.text`, `.rodata` sizes.
        pub text: u64,
        pub rodata: u64,
    }

    /// Splits the function bytes of the ELF `file` among the components (module docs).
    pub fn analyse(file: &object::File<'_>) -> Result<Flash, String> {
        // `$d` … next `$t` (or the next function) are data inside code (literal pools).
        let mut marks: Vec<(u64, bool)> = file
            .symbols()
            .filter_map(|s| {
                let name = s.name().ok()?;
                let data = name == "$d" || name.starts_with("$d.");
                let code = name == "$t" || name.starts_with("$t.");
                (data || code).then_some((s.address(), data))
            })
            .collect();
        marks.sort_unstable();

        let mut starts: HashMap<u64, usize> = HashMap::new();
        let mut functions = Vec::new();
        let mut bodies: Vec<(u64, Vec<u8>)> = Vec::new();
        for s in file.symbols() {
            if s.kind() != SymbolKind::Text || s.size() == 0 {
                continue;
            }
            let start = s.address() & !1;
            if starts.contains_key(&start) {
                continue; // an alias of a function already listed
            }
            let Some(section) = s.section_index().and_then(|i| file.section_by_index(i).ok()) else {
                continue;
            };
            let code = section
                .data_range(start, s.size())
                .map_err(|e| format!("reading function at {start:#x}: {e}"))?
                .unwrap_or(&[])
                .to_vec();
            let name = demangle(s.name().unwrap_or("?"));
            starts.insert(start, functions.len());
            functions.push(Function { group: group_of(&name), name, size: s.size(), calls: Vec::new() });
            bodies.push((start, code));
        }
        for (f, (start, code)) in functions.iter_mut().zip(&bodies) {
            let end = start + code.len() as u64;
            let data: Vec<(u64, u64)> = marks
                .iter()
                .enumerate()
                .filter(|(_, (at, is_data))| *is_data && (*start..end).contains(at))
                .map(|(i, (at, _))| {
                    let to = marks[i + 1..].iter().find(|(_, d)| !d).map_or(end, |(t, _)| (*t).min(end));
                    (*at, to)
                })
                .collect();
            let mut calls: Vec<usize> = branch_targets(*start, code, &data)
                .into_iter()
                .filter(|t| t != start)
                .filter_map(|t| starts.get(&t).copied())
                .collect();
            calls.sort_unstable();
            calls.dedup();
            f.calls = calls;
        }

        // Which groups reach each function, not passing through another group's own functions. The
        // components go first; the harness then also starts from (and passes through) the functions
        // of a component's modules that its roots did not reach: the benchmark's instantiations.
        let mut reached = vec![0u32; functions.len()];
        for g in 0..=HARNESS_GROUP {
            let unrooted = |i: usize| {
                functions[i].group.is_some_and(|c| c != HARNESS_GROUP && reached[i] & (1 << c) == 0)
            };
            let is_root = |i: usize| {
                let f = &functions[i];
                if g == HARNESS_GROUP {
                    return f.group == Some(g) || unrooted(i);
                }
                f.group == Some(g)
                    && COMPONENTS.get(g).and_then(|c| c.roots).is_none_or(|roots| {
                        let path = owner_path(&f.name);
                        roots.iter().any(|r| path.starts_with(r))
                    })
            };
            let may_enter = |i: usize| {
                let group = functions[i].group;
                group.is_none() || group == Some(g) || (g == HARNESS_GROUP && unrooted(i))
            };
            let mut stack: Vec<usize> = (0..functions.len()).filter(|&i| is_root(i)).collect();
            let mut seen = vec![false; functions.len()];
            let mut visited = Vec::new();
            while let Some(i) = stack.pop() {
                if std::mem::replace(&mut seen[i], true) {
                    continue;
                }
                visited.push(i);
                stack.extend(functions[i].calls.iter().filter(|&&c| !seen[c] && may_enter(c)));
            }
            for i in visited {
                reached[i] |= 1 << g;
            }
        }

        let mut flash = Flash::default();
        let add = |slot: &mut (u64, usize), size: u64| {
            slot.0 += size;
            slot.1 += 1;
        };
        for (f, mask) in functions.iter().zip(&reached) {
            let counted = match f.group {
                Some(HARNESS_GROUP) => {
                    add(&mut flash.harness, f.size);
                    "harness".to_string()
                }
                Some(c) if *mask & (1 << c) == 0 => {
                    flash.components[c].unrooted += f.size;
                    flash.components[c].unrooted_functions += 1;
                    format!("{} module, not reached from its roots", COMPONENTS[c].name)
                }
                Some(c) => {
                    flash.components[c].own += f.size;
                    flash.components[c].own_functions += 1;
                    format!("{} own", COMPONENTS[c].name)
                }
                None if *mask == 0 => {
                    add(&mut flash.unreached, f.size);
                    "unreached".to_string()
                }
                None if mask.count_ones() > 1 => {
                    add(&mut flash.shared, f.size);
                    "shared".to_string()
                }
                None if *mask == 1 << HARNESS_GROUP => {
                    add(&mut flash.harness, f.size);
                    "harness".to_string()
                }
                None => {
                    let c = mask.trailing_zeros() as usize;
                    let component = &mut flash.components[c];
                    component.callees += f.size;
                    component.callee_functions += 1;
                    if owner_path(&f.name).starts_with("nalgebra::") {
                        component.callees_nalgebra += f.size;
                    }
                    format!("{} callee", COMPONENTS[c].name)
                }
            };
            flash.functions.push((counted, f.size, f.name.clone()));
        }
        flash.functions.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.2.cmp(&b.2)));
        for s in file.sections() {
            match s.name() {
                Ok(".text") => flash.text = s.size(),
                Ok(".rodata") => flash.rodata = s.size(),
                _ => {}
            }
        }
        Ok(flash)
    }
}

/// Reads `elf` and splits its flash among the components.
fn analyse_elf(elf: &Path) -> Result<flash::Flash, String> {
    let data = std::fs::read(elf).map_err(|e| format!("reading {}: {e}", elf.display()))?;
    let file = object::File::parse(&*data).map_err(|e| format!("parsing {}: {e}", elf.display()))?;
    if file.architecture() != object::Architecture::Arm {
        return Err(format!("{} is not an ARM image", elf.display()));
    }
    flash::analyse(&file).map_err(|e| format!("{}: {e}", elf.display()))
}

fn print_components(report: &Report, flash: &flash::Flash) {
    println!();
    println!("Components on the Cortex-M7 (this firmware's image), bytes:");
    println!();
    println!(
        "| component | state kept between calls (size_of) | static RAM | flash: own functions | + exclusive callees \
         (of them nalgebra) | flash total |"
    );
    println!("|---|---|---:|---:|---:|---:|");
    for (c, component) in flash::COMPONENTS.iter().enumerate() {
        let name = component.name;
        let sizes: Vec<&Size> = report.sizes.iter().filter(|s| s.component == *name).collect();
        // The first size record of a component is its whole state; later ones are parts of it.
        let ram = sizes.first().map_or("?".to_string(), |s| grouped(s.bytes));
        let types: Vec<String> =
            sizes.iter().map(|s| format!("`{}` {}", s.type_name, grouped(s.bytes))).collect();
        let f = &flash.components[c];
        println!(
            "| {name} | {} | {ram} | {} ({} fns) | {} ({} fns; {}) | {} |",
            types.join(", of which "),
            grouped(f.own),
            f.own_functions,
            grouped(f.callees),
            f.callee_functions,
            grouped(f.callees_nalgebra),
            grouped(f.own + f.callees),
        );
    }
    println!();
    println!(
        "Static RAM: `size_of` of the component's state on the target (the static that holds it in a flight \
         image; the stack it uses while running is not counted). Flash: the function symbols of the \
         component's modules (MPCTC: cyb_core::control::mpc, ::outer::mpc_controller, ::outer::mpc_tuning; \
         ESKF: cyb_core::estimation::eskf; INDI: cyb_core::control::inner::indi; WLS: cyb_core::allocation), \
         monomorphised generics included, plus the functions of no component (nalgebra, libm, core) that only \
         it reaches by direct calls; MPCTC's are those reached from MpcController's functions. Not counted: \
         constants in .rodata, code inlined into other modules' functions, callees reached through function \
         pointers or vtables, and functions this image does not link because the benchmark never calls them."
    );
    for (c, component) in flash::COMPONENTS.iter().enumerate() {
        let f = &flash.components[c];
        if f.unrooted > 0 {
            println!(
                "{}: a further {} bytes in {} functions of its modules are not reached from its roots (the \
                 benchmark's own instantiations of the solver's generics, for the horizon and step rows): not \
                 counted.",
                component.name,
                grouped(f.unrooted),
                f.unrooted_functions
            );
        }
    }
    println!(
        ".text is {} bytes; besides the components' functions: shared by several components or with the \
         harness {} ({} fns), the harness {} ({} fns), reached by no direct call {} ({} fns). .rodata is {} \
         bytes (the embedded MPC instances among it). `--functions` lists every function.",
        grouped(flash.text),
        grouped(flash.shared.0),
        flash.shared.1,
        grouped(flash.harness.0),
        flash.harness.1,
        grouped(flash.unreached.0),
        flash.unreached.1,
        grouped(flash.rodata),
    );
}

/// A baseline file: the medians a later run is checked against.
#[derive(Debug, Serialize, Deserialize, PartialEq)]
struct Baseline {
    /// What the file is and how to rewrite it.
    about: String,
    /// `(row, median)`, in table order.
    rows: Vec<BaselineRow>,
}

#[derive(Debug, Serialize, Deserialize, PartialEq)]
struct BaselineRow {
    row: String,
    median: u64,
}

/// The rows of `baseline` that grew by more than [`BASELINE_TOLERANCE`] or were not measured, as
/// messages naming the row, the baseline, the count and the ratio.
fn check_baseline(baseline: &Baseline, medians: &[(String, u64)]) -> Vec<String> {
    let mut failures = Vec::new();
    println!();
    println!("| baselined row | baseline | median | ratio |");
    println!("|---|---:|---:|---:|");
    for b in &baseline.rows {
        match medians.iter().find(|(name, _)| *name == b.row) {
            Some((_, median)) => {
                let ratio = *median as f64 / b.median.max(1) as f64;
                println!("| {} | {} | {} | {ratio:.3} |", b.row, grouped(b.median), grouped(*median));
                if ratio > 1.0 + BASELINE_TOLERANCE {
                    failures.push(format!(
                        "{}: {} instructions, baseline {} (ratio {ratio:.3} > {:.2})",
                        b.row,
                        median,
                        b.median,
                        1.0 + BASELINE_TOLERANCE
                    ));
                }
            }
            None => {
                println!("| {} | {} | not measured | |", b.row, grouped(b.median));
                failures.push(format!("{}: baselined ({}) but not measured", b.row, b.median));
            }
        }
    }
    failures
}

fn write_baseline(path: &Path, medians: &[(String, u64)]) -> Result<(), String> {
    let baseline = Baseline {
        about: "cyb-m7-count medians (Cortex-M7 instructions per call under QEMU); `cyb-m7-count \
                --check-baseline` fails when a row grows by more than 10 %. Rewrite with `cargo run --release \
                -p cyb-tools --bin cyb-m7-count -- --write-baseline tools/m7-baseline.json`."
            .into(),
        rows: medians.iter().map(|(row, median)| BaselineRow { row: row.clone(), median: *median }).collect(),
    };
    let text = serde_json::to_string_pretty(&baseline).map_err(|e| e.to_string())?;
    std::fs::write(path, text + "\n").map_err(|e| format!("writing {}: {e}", path.display()))
}

fn read_baseline(path: &Path) -> Result<Baseline, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("reading {}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

fn run(args: &Args) -> Result<Result<(), String>, String> {
    check_qemu()?;
    let baseline = args.check_baseline.as_deref().map(read_baseline).transpose()?;
    let (elf, flags) = match &args.elf {
        Some(elf) => (elf.clone(), format!("{TARGET}, flags as given ELF was built")),
        None => (build_firmware()?, format!("{TARGET}, release, {}", RUSTFLAGS.replace('\x1f', " "))),
    };
    let output = run_qemu(&elf, Duration::from_secs(args.timeout_s))?;
    let report = parse(&output)?;
    if let Some(panic) = &report.panic {
        return Ok(Err(format!("the firmware panicked: {panic}")));
    }
    if !report.done {
        return Ok(Err(format!("the firmware stopped before `done`; it printed:\n{output}")));
    }
    let slope = match check_calibration(&report.calibration) {
        Ok(slope) => slope,
        Err(e) => return Ok(Err(e)),
    };
    print_report(&report, slope, &flags);
    let over_budget = match budget::print(&report) {
        Ok(over) => over,
        Err(e) => return Ok(Err(format!("the budget: {e}"))),
    };
    match analyse_elf(&elf) {
        Ok(flash) => {
            print_components(&report, &flash);
            if args.functions {
                println!();
                println!("| counted as | bytes | function |");
                println!("|---|---:|---|");
                for (counted, size, name) in &flash.functions {
                    println!("| {counted} | {size} | `{name}` |");
                }
            }
        }
        Err(e) => return Ok(Err(format!("reading the firmware's flash: {e}"))),
    }

    let medians = report.medians();
    if let Some(path) = &args.write_baseline {
        write_baseline(path, &medians)?;
        println!();
        println!("wrote {} baselined rows to {}", medians.len(), path.display());
    }
    let mut failures = Vec::new();
    let faulty: Vec<String> = report
        .rows
        .iter()
        .filter(|r| r.faults > 0)
        .map(|r| r.name.clone())
        .chain(
            report.horizons.iter().filter(|h| h.faults > 0).map(|h| format!("MPCTC solve (N={})", h.horizon)),
        )
        .collect();
    if !faulty.is_empty() {
        failures
            .push(format!("rows with faults (their counts are not representative): {}", faulty.join(", ")));
    }
    failures.extend(over_budget);
    if let Some(baseline) = &baseline {
        let grown = check_baseline(baseline, &medians);
        if !grown.is_empty() {
            failures.push(format!("rows over their baseline by more than 10 %: {}", grown.join("; ")));
        }
    }
    if failures.is_empty() { Ok(Ok(())) } else { Ok(Err(failures.join("\n"))) }
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(failure)) => {
            eprintln!("cyb-m7-count: {failure}");
            ExitCode::from(1)
        }
        Err(cannot_run) => {
            eprintln!("cyb-m7-count: {cannot_run}");
            ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::flash::{branch_target, branch_targets, demangle, owner_path};
    use super::*;

    const OUTPUT: &str = "calibration\t1000\t2000\t2040\n\
                          calibration\t10000\t20000\t20000\n\
                          calibration\t100000\t200000\t200040\n\
                          row\tPID + WLS\t11710\t11690\t11720\t0\n\
                          QEMU noise\n\
                          instances\t20\tcyb-mpc-instances: a flight\n\
                          horizon\t2\t97440\t97320\t97480\t0\n\
                          horizon\t20\t1047720\t1047560\t1047800\t1\n\
                          size\tMPCTC\tMpcController\t37056\n\
                          stack\t1024\t4096\n\
                          done\n";

    #[test]
    fn parses_records_and_skips_other_lines() {
        let report = parse(OUTPUT).expect("well-formed output");
        assert_eq!(report.calibration.len(), 3);
        assert_eq!(report.calibration[0], Calibration { iterations: 1000, expected: 2000, measured: 2040 });
        assert_eq!(
            report.rows,
            vec![Row { name: "PID + WLS".into(), median: 11710, min: 11690, max: 11720, faults: 0 }]
        );
        assert_eq!(report.instances, Some((20, "cyb-mpc-instances: a flight".into())));
        assert_eq!(report.horizons.len(), 2);
        assert_eq!(
            report.horizons[1],
            Horizon { horizon: 20, median: 1047720, min: 1047560, max: 1047800, faults: 1 }
        );
        assert_eq!(
            report.sizes,
            vec![Size { component: "MPCTC".into(), type_name: "MpcController".into(), bytes: 37056 }]
        );
        assert_eq!(report.stack, Some((1024, 4096)));
        assert!(report.done);
        assert_eq!(report.panic, None);
    }

    #[test]
    fn malformed_record_is_an_error() {
        assert!(parse("row\tWLS\t12\tmany\t3\t0\n").is_err());
        assert!(parse("horizon\t20\t12\n").is_err());
    }

    #[test]
    fn calibration_accepts_a_sound_counter_and_rejects_a_wrong_factor() {
        let report = parse(OUTPUT).expect("well-formed output");
        let slope = check_calibration(&report.calibration).expect("sound counter");
        assert!((slope - 2.0).abs() < 0.01);
        // A counter with the wrong ticks-to-instructions factor (25 instead of 40) is 37.5 % low.
        let wrong: Vec<Calibration> =
            report.calibration.iter().map(|c| Calibration { measured: c.measured * 25 / 40, ..*c }).collect();
        assert!(check_calibration(&wrong).is_err());
    }

    #[test]
    fn paper_column_interpolates_between_the_published_endpoints() {
        assert_eq!(paper_us(2), (579.0, true));
        assert_eq!(paper_us(20), (4302.0, true));
        let (mid, published) = paper_us(11);
        assert!(!published);
        assert!((mid - (579.0 + 4302.0) / 2.0).abs() < 1e-9);
        assert_eq!(grouped(1047720), "1,047,720");
        assert_eq!(grouped(600), "600");
    }

    #[test]
    fn baseline_fails_a_row_grown_past_ten_percent_and_a_missing_row() {
        let report = parse(OUTPUT).expect("well-formed output");
        let medians = report.medians();
        assert_eq!(medians.last(), Some(&(N20_ROW.to_string(), 1047720)));
        let row = |row: &str, median| BaselineRow { row: row.into(), median };
        let within =
            Baseline { about: String::new(), rows: vec![row(N20_ROW, 960_000), row("PID + WLS", 11710)] };
        assert!(check_baseline(&within, &medians).is_empty());
        let grown = Baseline { about: String::new(), rows: vec![row(N20_ROW, 900_000)] };
        let failures = check_baseline(&grown, &medians);
        assert_eq!(failures.len(), 1);
        assert!(
            failures[0].contains(N20_ROW) && failures[0].contains("900000") && failures[0].contains("1.164")
        );
        let missing = Baseline { about: String::new(), rows: vec![row("ESKF barometer", 50_000)] };
        assert_eq!(check_baseline(&missing, &medians).len(), 1);
    }

    #[test]
    fn demangles_legacy_and_v0_paths() {
        assert_eq!(
            demangle("_ZN8cyb_core7control3mpc6solver15Solver$LT$_$GT$5solve17h0123456789abcdefE"),
            "cyb_core::control::mpc::solver::Solver<_>::solve"
        );
        let trait_impl = demangle(
            "_ZN111_$LT$cyb_core..control..inner..indi..IndiController$u20$as$u20$cyb_core..graph..controller..\
             InnerController$GT$6update17haa8d593f90789a95E.llvm.123",
        );
        assert_eq!(
            trait_impl,
            "<cyb_core::control::inner::indi::IndiController as cyb_core::graph::controller::InnerController>::update"
        );
        assert!(owner_path(&trait_impl).starts_with("cyb_core::control::inner::indi::"));
        assert_eq!(
            demangle("_RNvNtNtNtNtCs7ldSeZOOJos_4core3num7flt2dec8strategy6dragon12format_exact"),
            "core::num::flt2dec::strategy::dragon::format_exact"
        );
        assert_eq!(demangle("Reset"), "Reset");
    }

    #[test]
    fn decodes_thumb_branches() {
        // bl +0x100 at 0x1000: S=0, imm10=0, J1=J2=1, imm11=0x80 → f000 f880.
        assert_eq!(branch_target(0x1000, 0xf000, Some(0xf880)), Some(0x1104));
        // bl −4 (to itself minus 4 + 4 = pc): S=1, imm10=0x3ff, J1=J2=1, imm11=0x7fe → f7ff fffe.
        assert_eq!(branch_target(0x1000, 0xf7ff, Some(0xfffe)), Some(0x1000));
        // b.w +0x100 (T4) → f000 b880.
        assert_eq!(branch_target(0x1000, 0xf000, Some(0xb880)), Some(0x1104));
        // bne.w +0x100 (T3, cond 1) → f040 8080.
        assert_eq!(branch_target(0x1000, 0xf040, Some(0x8080)), Some(0x1104));
        // b +0x10 (T2) → e008; beq +0x10 (T1) → d008.
        assert_eq!(branch_target(0x1000, 0xe008, None), Some(0x1014));
        assert_eq!(branch_target(0x1000, 0xd008, None), Some(0x1014));
        // svc, and a 32-bit data-processing instruction, are not branches.
        assert_eq!(branch_target(0x1000, 0xdf00, None), None);
        assert_eq!(branch_target(0x1000, 0xf100, Some(0x0001)), None);
        // A literal pool (data) holding a bl pattern is skipped; a 32-bit non-branch is stepped over whole.
        let code = [0x00, 0xf1, 0x01, 0x00, 0x00, 0xf0, 0x80, 0xf8, 0x00, 0xf0, 0x80, 0xf8];
        assert_eq!(branch_targets(0x1000, &code, &[]), vec![0x1108, 0x110c]);
        assert_eq!(branch_targets(0x1000, &code, &[(0x1008, 0x100c)]), vec![0x1108]);
    }
}
