//! `cyb-sitl run --pil`: the vehicle on the ground, waiting for a ground station, with the flight
//! stack and its MAVLink endpoint in the firmware on the emulated Cortex-M7.
//!
//! The loop is `cyb-sitl run`'s without the in-process vehicle: every physics step it sends the
//! samples due to the firmware in one `Step` ([`PilCore`]), and steps the simulator with the rotor
//! commands of the reply. The ground station's bytes go through the [`super::bridge`] to the
//! firmware's UART1, where its endpoint (arm, takeoff, parameters, uploads) takes them at the next
//! step. Sim time never runs ahead of the wall clock times `--speed`; the emulator is slower than
//! real time (docs/pil.md), so sim time usually runs behind it, and every [`PACE_REPORT_S`] of wall
//! time a line says at what ratio.
//!
//! What only the host's SITL has is refused before QEMU starts (`check`): a parameter file, signing,
//! faults of the simulated world, a system id other than the firmware's 1, and a pseudo-terminal
//! link. The SITL's own SIM_STATE stream is not sent (the firmware has no simulator to read).

use super::PilCore;
use crate::flight_core::FlightCore;
use crate::run::RunOptions;
use crate::run::link::Link;
use crate::sensor_feed::{SensorFeed, truth_sample};
use cyb_core::time::TimeUs;
use cyb_core::trajectory::PiecewisePolynomial;
use cyb_core::types::RotorCommands;
use cyb_core::variants::EstimatorKind;
use cyb_core::vehicle::VehicleParams;
use cyb_params::{ParamId, ParamTable};
use cyb_pil_protocol::{MAX_SAMPLES, Step, heapless};
use cyb_sim::Simulator;
use std::io::Write;
use std::path::Path;
use std::time::{Duration, Instant};

/// Wall seconds between two pace lines.
pub const PACE_REPORT_S: f64 = 10.0;

/// The firmware's MAVLink system id (its endpoint's default configuration).
pub const FIRMWARE_SYSTEM_ID: u8 = 1;

/// Refuses what `run --pil` cannot do (module docs), naming the option.
fn check(options: &RunOptions) -> Result<(), String> {
    let refuse = |what: &str| Err(format!("--pil: {what}"));
    if options.param_file.is_some() {
        return refuse("--param-file: the firmware keeps its parameters in RAM; run without it");
    }
    if options.key.is_some() || options.signing_store.is_some() {
        return refuse(
            "--key/--signing-store: signing keys are stored by the SITL host only; run without them",
        );
    }
    if !options.faults.is_empty() {
        return refuse(
            "--fault: fault injection is the SITL host's endpoint; run without --pil to inject faults",
        );
    }
    if options.system_id != FIRMWARE_SYSTEM_ID {
        return refuse(&format!(
            "--system-id {}: the firmware is system {FIRMWARE_SYSTEM_ID}",
            options.system_id
        ));
    }
    if options.serial_pty {
        return refuse("--serial-pty: the firmware's MAVLink is bridged to UDP and TCP links only");
    }
    if options.external_position {
        return refuse(
            "--position-source mavlink: the emulated UART takes about 1.6 kB per sim second, too few for \
             a MoCap stream; run without --pil",
        );
    }
    Ok(())
}

/// Runs the vehicle with the firmware in the loop until `duration_s` (or for ever).
pub fn run(options: &RunOptions, elf: &Path) -> Result<(), String> {
    check(options)?;
    let mut sim = Simulator::new(crate::run::sim_config(options)).map_err(|e| e.to_string())?;
    if sim.config().vehicle != VehicleParams::reference() {
        return Err("--pil: the firmware flies the reference vehicle; this simulator's differs".into());
    }
    let mut table = ParamTable::new(&VehicleParams::reference());
    if let Some(kind) = options.estimator {
        let index = EstimatorKind::ALL.iter().position(|k| *k == kind).unwrap_or(0);
        table.set(ParamId::CtlEstimator, index as f32).map_err(|e| e.to_string())?;
    }
    let uses_truth = table.snapshot().selection().estimator == EstimatorKind::Truth;
    let stdout = std::io::stdout();
    let mut links = Vec::new();
    for spec in &options.links {
        let l = Link::open(spec)?;
        let _ = writeln!(stdout.lock(), "link: {}", l.name());
        links.push(l);
    }
    let empty = PiecewisePolynomial::new();
    let mut core = PilCore::start(elf, &table, options.stack.emulate_solve_delay, &empty, links)?;
    let _ = writeln!(
        stdout.lock(),
        "cyb-sitl: vehicle {FIRMWARE_SYSTEM_ID}/1 on the ground, disarmed ({} parameters), in the firmware on \
         the emulated Cortex-M7 (--pil {}); sim time at most {}x the wall clock",
        cyb_params::COUNT,
        elf.display(),
        options.speed
    );
    let _ = stdout.lock().flush();

    let mut feed = SensorFeed::new(&sim);
    let mut samples = Vec::new();
    let mut crashed = false;
    let start = Instant::now();
    let mut pace = Pace::new(start);
    loop {
        let now = sim.time();
        samples.clear();
        feed.samples(&mut sim, &mut samples);
        if uses_truth {
            samples.push(truth_sample(&sim, &sim.truth()));
        }
        let due = heapless::Vec::from_slice(&samples).map_err(|_| {
            format!(
                "{} samples due at {:.3} s; a step carries at most {MAX_SAMPLES}",
                samples.len(),
                now.as_secs_f64()
            )
        })?;
        let step = Step { time_us: now.0, samples: due, arm_and_start: false, covariance: false };
        let reply = core.step(&step)?;
        sim.step(&RotorCommands {
            time: TimeUs(reply.time_us),
            throttle: reply.throttle,
            armed: reply.armed,
        });
        for notice in sim.faults_mut().drain_notices() {
            let _ = writeln!(stdout.lock(), "{:.2} s: {notice}", now.as_secs_f64());
        }
        if let Some(c) = sim.crash()
            && !crashed
        {
            // The firmware's stack sees the impact and disarms itself; the links keep running.
            crashed = true;
            let _ = writeln!(stdout.lock(), "crash at {:.2} s: {c}", now.as_secs_f64());
        }
        if let Some(d) = options.duration_s
            && sim.time().as_secs_f64() >= d
        {
            let _ = writeln!(stdout.lock(), "{}", pace.line(sim.time().as_secs_f64(), options.speed));
            return Ok(());
        }
        if let Some(line) = pace.due(sim.time().as_secs_f64(), options.speed) {
            let _ = writeln!(stdout.lock(), "{line}");
            let _ = stdout.lock().flush();
        }
        let ahead_us = sim.time().0 as f64 / options.speed - start.elapsed().as_secs_f64() * 1e6;
        if ahead_us > 200.0 {
            std::thread::sleep(Duration::from_micros(ahead_us.min(5_000.0) as u64));
        }
    }
}

/// The ratio of sim time to wall time, over the whole run and over the last report's window.
struct Pace {
    start: Instant,
    last: Instant,
    last_sim_s: f64,
}

impl Pace {
    fn new(start: Instant) -> Self {
        Self { start, last: start, last_sim_s: 0.0 }
    }

    /// A line every [`PACE_REPORT_S`] of wall time.
    fn due(&mut self, sim_s: f64, speed: f64) -> Option<String> {
        (self.last.elapsed().as_secs_f64() >= PACE_REPORT_S).then(|| self.line(sim_s, speed))
    }

    /// `pil: sim 12.3 s in 40.1 s wall, 0.31x real time (last 10 s: 0.30x; asked for at most 1x)`.
    fn line(&mut self, sim_s: f64, speed: f64) -> String {
        let wall_s = self.start.elapsed().as_secs_f64();
        let window_s = self.last.elapsed().as_secs_f64();
        let recent = (sim_s - self.last_sim_s) / window_s.max(1e-9);
        self.last = Instant::now();
        self.last_sim_s = sim_s;
        let behind =
            if recent < 0.95 * speed { ", slower than asked: the emulator sets the pace" } else { "" };
        format!(
            "pil: sim {sim_s:.1} s in {wall_s:.1} s wall, {:.2}x real time (last {window_s:.0} s: {recent:.2}x; at most \
             {speed}x){behind}",
            sim_s / wall_s.max(1e-9)
        )
    }
}
