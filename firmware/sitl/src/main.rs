//! `cyb-sitl`: fly a mission headless against the simulator and print the result.

use clap::{Parser, Subcommand};
use cyb_core::scheduler::Selection;
use cyb_core::variants::OuterKind;
use cyb_sitl::fly_flags::{PlantErrorFlags, parse_vec3};
use cyb_sitl::param_flags::{Assignment, apply_params};
use cyb_sitl::{FlightOptions, PositionSource, fly_file, selection};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "cyb-sitl",
    version,
    about = "Cybflight software-in-the-loop: the real flight core against a quadrotor simulator"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Take off, hover, fly a mission, land, and print tracking metrics.
    Fly(Box<FlyArgs>),
    /// Run the simulated vehicle in real time on MAVLink links, waiting on the ground, disarmed,
    /// for a ground station to command it (arm, takeoff, trajectory upload and start, hold, land).
    Run(Box<RunArgs>),
    /// List the flight-graph implementations compiled into this build.
    Variants,
}

#[derive(clap::Args)]
#[command(after_help = "Examples:\n  \
    cyb-sitl run                                   # udpout:127.0.0.1:14550, as PX4's SITL\n  \
    cyb-sitl run --link tcpin:0.0.0.0:5760         # a TCP server, as ArduPilot's SITL\n  \
    cyb-sitl run --serial-pty                      # prints serial: /dev/pts/N, open it at any baud\n\n\
The vehicle speaks MAVLink 2 (common + the Cybflight dialect, protocol/mavlink/cybflight.xml) as\n\
system --system-id, component 1. Every message goes to every link. See docs/protocol.md.")]
struct RunArgs {
    /// A link, repeatable: udpout:HOST:PORT (send to a ground station), udpin:HOST:PORT (listen),
    /// tcpin:HOST:PORT (accept clients) or tcpout:HOST:PORT. Default: udpout:127.0.0.1:14550.
    #[arg(long = "link", value_name = "SPEC")]
    links: Vec<String>,
    /// Also create a pseudo-terminal pair and print its device path (`serial: /dev/pts/N`); a ground
    /// station opens it as it would a USB flight controller.
    #[arg(long)]
    serial_pty: bool,
    /// Master seed of every noise source.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Position source of the estimator: the simulated MoCap or GNSS, or `mavlink`: no simulated
    /// position sensor, the fixes come over MAVLink (ODOMETRY or ATT_POS_MOCAP from a MoCap
    /// bridge), as on a real board (docs/protocol.md).
    #[arg(long, value_parser = ["mocap", "gnss", "mavlink"], default_value = "mocap")]
    position_source: String,
    /// Estimator (default: the parameter CTL_ESTIMATOR, eskf). It sets that parameter, so with
    /// --param-file the choice is saved with the rest.
    #[arg(long)]
    estimator: Option<String>,
    /// MAVLink system id of the vehicle (1–250).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u8).range(1..=250))]
    system_id: u8,
    /// Exit after this many seconds of simulated time (default: run until killed).
    #[arg(long)]
    duration_s: Option<f64>,
    /// Keep the parameter table in this file: loaded at boot, saved half a second after the last
    /// change (two slots with a CRC, so a kill mid-write loses at most the newest change). Default:
    /// every boot starts from the defaults.
    #[arg(long, value_name = "PATH")]
    param_file: Option<std::path::PathBuf>,
    /// Keep the MAVLink signing key in this file (default: PARAM_FILE.signing beside --param-file;
    /// without either, a key set by SETUP_SIGNING lasts until exit). See docs/signing.md.
    #[arg(long, value_name = "PATH")]
    signing_store: Option<std::path::PathBuf>,
    /// Sign and require signatures from boot with the key in FILE (64 hex digits, as `cyb signing
    /// keygen` writes); it replaces a stored key and is stored.
    #[arg(long, value_name = "FILE")]
    key: Option<std::path::PathBuf>,
    /// Once keyed, refuse unsigned reads too (parameter and message requests, heartbeats); by
    /// default reads are answered unsigned.
    #[arg(long)]
    sign_reads: bool,
    /// A fault of the simulated world, repeatable: KIND[:INSTANCE[:MAGNITUDE]][@START[+DURATION]],
    /// e.g. motor:2:0@5+3 (motor 2 dead from 5 s for 3 s), dropout:imu@4+0.5, gnss-jump:east:5@6,
    /// bias:baro:-2@4, link-loss@10+6, gust:north:8@5+2. Kinds: dropout, stuck, bias (sensors imu,
    /// position, baro, mag, esc, battery), motor, gnss-jump, link-loss, gust. START is sim seconds
    /// since boot (default now), no +DURATION lasts until cleared. See docs/faults.md.
    #[arg(long = "fault", value_name = "SPEC", value_parser = parse_fault, allow_hyphen_values = true)]
    faults: Vec<cyb_sim::FaultSpec>,
    /// The battery's state of charge at boot, 0 to 1 (default full).
    #[arg(long, value_name = "FRACTION", default_value_t = 1.0, value_parser = parse_soc)]
    battery_soc: f64,
    /// Processor in the loop: run the stack and its MAVLink endpoint in the firmware compiled for
    /// the Cortex-M7 (`cyb-pil-fw`) in `qemu-system-arm -M mps2-an500`, its MAVLink bridged to the
    /// links. Slower than real time; a line says the pace (docs/pil.md).
    #[arg(long, help_heading = "Processor in the loop")]
    pil: bool,
    /// The firmware ELF --pil runs (default: the release build in the workspace's target folder,
    /// target/thumbv7em-none-eabihf/release/cyb-pil-fw).
    #[arg(long, value_name = "PATH", requires = "pil", help_heading = "Processor in the loop")]
    pil_elf: Option<PathBuf>,
}

#[derive(clap::Args)]
struct FlyArgs {
    /// Mission file: our TOML format or the paper's YAML format.
    #[arg(long)]
    mission: PathBuf,
    /// Master seed of every noise source (same seed, same flight, bit for bit).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Outer controller (default: geometric).
    #[arg(long)]
    outer: Option<String>,
    /// Inner controller (default: indi).
    #[arg(long)]
    inner: Option<String>,
    /// With `--outer nn`: fly this policy file (as `cyb-nn train` writes it) instead of the one
    /// baked into the firmware. A file that fails its checks is refused, naming what failed.
    #[arg(long, value_name = "FILE.cybnn")]
    nn_policy: Option<PathBuf>,
    /// Hand the outer updates (all but geometric's) out to a task, as the board does so that the
    /// inner loop pre-empts the MPC, instead of running them inside the tick: the board's
    /// scheduling path, solved in lockstep and given back after the solve time (docs/board.md).
    #[arg(long)]
    offload_outer: bool,
    /// Estimator (default: eskf).
    #[arg(long)]
    estimator: Option<String>,
    /// Physics rate [Hz] (at least 1000).
    #[arg(long)]
    physics_rate_hz: Option<f64>,
    /// Geometric controller gains: `agile` (about twice as fast, with the collective's motor-lag
    /// lead; needs INDI's rate loop) or `standard` (PID's set). Default: the set matched to the
    /// inner loop, `agile` over INDI and `standard` over PID (see docs/control.md). Given, it wins
    /// over `--param GEO_GAIN_SET=…`.
    #[arg(long, value_parser = ["standard", "agile"])]
    outer_gains: Option<String>,
    /// Position source for the estimator (default: mocap indoors, gnss outdoors).
    #[arg(long, value_parser = ["mocap", "gnss"])]
    position_source: Option<String>,
    /// Fuse every measurement on arrival instead of at its sample time (for comparison); wins over
    /// `--param EKF_LAT_COMP=…`.
    #[arg(long)]
    no_latency_compensation: bool,
    /// Drop every position fix sampled in a window: `START_S,DURATION_S` (sim seconds since boot).
    #[arg(long, value_name = "START_S,DURATION_S")]
    fix_dropout: Option<String>,
    /// Displace one position fix by `--outlier-m` every this many seconds.
    #[arg(long)]
    outlier_every_s: Option<f64>,
    /// Size of an injected outlier, world east [m].
    #[arg(long, default_value_t = 1.0)]
    outlier_m: f64,
    /// Mean wind, world ENU, as `E,N,U` [m/s] (default: calm).
    #[arg(long, value_name = "E,N,U", allow_hyphen_values = true)]
    wind_mps: Option<String>,
    /// 1-σ of the wind gusts on every axis [m/s] (default: none).
    #[arg(long)]
    gust_std_mps: Option<f64>,
    /// 1-σ position noise on the `truth` estimator's state [m]; the velocity σ is 10·σ_p m/s.
    #[arg(long)]
    truth_noise_m: Option<f64>,
    /// Plant error: an unmodelled payload at the centre of mass [kg] (the controllers keep the
    /// nominal mass; inertia unchanged). At least 0, and it must leave thrust-to-weight ≥ 1.2.
    #[arg(
        long,
        value_name = "KG",
        allow_negative_numbers = true,
        help_heading = "Plant errors (unmodelled)"
    )]
    payload_kg: Option<f64>,
    /// Plant error: the true centre of mass relative to the assumed one, body FLU (x forward, y left,
    /// z up) as `X,Y,Z` [m]; |offset| at most 0.05 m. The IMU stays at the true centre of mass.
    #[arg(
        long,
        value_name = "X,Y,Z",
        allow_hyphen_values = true,
        help_heading = "Plant errors (unmodelled)"
    )]
    cog_offset_m: Option<String>,
    /// Plant error: motor I makes S times its nominal thrust (S in (0, 1.5]; e.g. `2=0.85` is a 15 %
    /// weaker propeller on motor 2). Motors are numbered 1 to the rotor count, motor 1 = rotor index 0
    /// (reference X: 1 rear-right, 2 front-right, 3 rear-left, 4 front-left). Repeatable.
    #[arg(long, value_name = "I=S", help_heading = "Plant errors (unmodelled)")]
    rotor_scale: Vec<String>,
    /// Plant error: a constant torque on the body, body FLU as `X,Y,Z` [N·m]; each axis within ±0.5.
    #[arg(
        long,
        value_name = "X,Y,Z",
        allow_hyphen_values = true,
        help_heading = "Plant errors (unmodelled)"
    )]
    torque_disturbance_nm: Option<String>,
    /// A parameter of the vehicle's table, repeatable: `NAME=VALUE` as `cyb params set` takes it (a
    /// number, true/false, or a label: `MPC_DRAG=off`), checked against its range (docs/params.md).
    /// Every parameter the stack or the ESKF reads applies; the controller selection is --outer,
    /// --inner and --estimator.
    #[arg(long = "param", value_name = "NAME=VALUE", help_heading = "Parameters")]
    params: Vec<String>,
    /// The time one MPC solve takes on the board [µs]: the MPC plans from the state predicted that
    /// far ahead and the SITL holds each command back by it. Short for --param MPC_SOLVE_US=US.
    #[arg(long, value_name = "US", allow_negative_numbers = true, help_heading = "Parameters")]
    mpc_solve_us: Option<String>,
    /// Print exactly one JSON object instead of a summary.
    #[arg(long)]
    json: bool,
    /// Write the flight's log here: an MCAP file in the ground station's format (docs/logs.md)
    /// with the simulator's ground truth beside the vehicle's stream, in simulated time, the same
    /// bytes for the same seed. An existing file is replaced, as `cyb record` replaces one.
    #[arg(long, value_name = "FILE.mcap")]
    log: Option<PathBuf>,
    /// A fault of the simulated world, repeatable: KIND[:INSTANCE[:MAGNITUDE]][@START[+DURATION]],
    /// e.g. motor:2:0@5+3 (motor 2 dead from 5 s for 3 s), dropout:imu@4+0.5, gnss-jump:east:5@6,
    /// bias:baro:-2@4, link-loss@10+6, gust:north:8@5+2. Kinds: dropout, stuck, bias (sensors imu,
    /// position, baro, mag, esc, battery), motor, gnss-jump, link-loss, gust. START is sim seconds
    /// since boot (default now), no +DURATION lasts until cleared. See docs/faults.md.
    #[arg(help_heading = "Faults", long = "fault", value_name = "SPEC", value_parser = parse_fault, allow_hyphen_values = true)]
    faults: Vec<cyb_sim::FaultSpec>,
    /// The battery's state of charge at boot, 0 to 1 (default full).
    #[arg(long, value_name = "FRACTION", default_value_t = 1.0, value_parser = parse_soc)]
    battery_soc: f64,
    /// Processor in the loop: fly the stack compiled for the Cortex-M7 (`cyb-pil-fw`) in
    /// `qemu-system-arm -M mps2-an500`, in lockstep over its UART (docs/pil.md).
    #[arg(long, help_heading = "Processor in the loop")]
    pil: bool,
    /// The firmware ELF --pil flies (default: the release build in the workspace's target folder,
    /// target/thumbv7em-none-eabihf/release/cyb-pil-fw).
    #[arg(long, value_name = "PATH", requires = "pil", help_heading = "Processor in the loop")]
    pil_elf: Option<PathBuf>,
    /// With --pil: bridge the firmware's MAVLink endpoint to this link, repeatable (as `run
    /// --link`: udpout:HOST:PORT, udpin:, tcpin:, tcpout:), so a ground station watches the
    /// lockstep flight. Default: none.
    #[arg(long = "link", value_name = "SPEC", requires = "pil", help_heading = "Processor in the loop")]
    links: Vec<String>,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Variants => {
            use cyb_core::variants::{EstimatorKind, InnerKind};
            let list = |names: Vec<&str>| names.join(", ");
            println!("outer:     {}", list(OuterKind::compiled().map(OuterKind::name).collect()));
            println!("inner:     {}", list(InnerKind::compiled().map(InnerKind::name).collect()));
            println!("estimator: {}", list(EstimatorKind::compiled().map(EstimatorKind::name).collect()));
            ExitCode::SUCCESS
        }
        Command::Run(args) => match run_run(*args) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("cyb-sitl run: {e}");
                ExitCode::from(2)
            }
        },
        Command::Fly(args) => match run_fly(*args) {
            Ok(()) => ExitCode::SUCCESS,
            Err(msg) => {
                eprintln!("error: {msg}");
                ExitCode::from(2)
            }
        },
    }
}

fn run_run(args: RunArgs) -> Result<(), String> {
    let mut options = cyb_sitl::run::RunOptions::default();
    if !args.links.is_empty() {
        options.links =
            args.links.iter().map(|s| cyb_sitl::run::link::LinkSpec::parse(s)).collect::<Result<_, _>>()?;
    }
    options.serial_pty = args.serial_pty;
    options.seed = args.seed;
    options.system_id = args.system_id;
    options.position_source =
        if args.position_source == "gnss" { PositionSource::Gnss } else { PositionSource::MoCap };
    options.external_position = args.position_source == "mavlink";
    if let Some(name) = args.estimator.as_deref() {
        options.estimator = Some(selection::estimator(name).map_err(|e| e.to_string())?);
    }
    if let Some(d) = args.duration_s {
        if !(d.is_finite() && d > 0.0) {
            return Err(format!("--duration-s {d}: must be a positive number of seconds"));
        }
        options.duration_s = Some(d);
    }
    options.param_file = args.param_file;
    options.signing_store = args.signing_store;
    if let Some(path) = &args.key {
        options.key = Some(cyb_sitl::run::signing::read_key_file(path)?);
    }
    if args.sign_reads {
        options.signing_policy = cyb_endpoint::services::signing::SigningPolicy::AllSigned;
    }
    options.faults = args.faults;
    options.battery_soc = args.battery_soc;
    if args.pil {
        options.pil = Some(args.pil_elf.clone().unwrap_or_else(cyb_sitl::pil::default_elf));
    }
    cyb_sitl::run::run(&options)
}

fn run_fly(args: FlyArgs) -> Result<(), String> {
    let mut options =
        FlightOptions { seed: args.seed, offload_outer: args.offload_outer, ..FlightOptions::default() };
    let d = options.selection;
    options.selection = Selection {
        outer: pick(args.outer.as_deref(), selection::outer, d.outer)?,
        inner: pick(args.inner.as_deref(), selection::inner, d.inner)?,
        estimator: pick(args.estimator.as_deref(), selection::estimator, d.estimator)?,
    };
    if let Some(path) = &args.nn_policy {
        if options.selection.outer != OuterKind::Nn {
            return Err(format!("--nn-policy {}: needs --outer nn", path.display()));
        }
        options.nn_policy = Some(Box::new(cyb_sitl::flight::read_nn_policy(path)?));
    }
    // The parameter table's values over the fly mode's own stack settings. With no assignment this
    // is `StackConfig::default()`, as before, except that each MPC command is held back by its solve
    // time (MPC_SOLVE_US, the Cortex-M7 figure by default) as on the board.
    let mut assignments = args.params.iter().map(|t| Assignment::param(t)).collect::<Result<Vec<_>, _>>()?;
    if let Some(us) = &args.mpc_solve_us {
        assignments.push(Assignment::mpc_solve_us(us));
    }
    let base = cyb_core::scheduler::StackConfig { emulate_solve_delay: true, ..options.stack };
    let tuned = apply_params(&options.sim.vehicle, base, &assignments)?;
    options.stack = tuned.stack;
    options.eskf = tuned.eskf;
    let mut table = tuned.table;
    if let Some(rate) = args.physics_rate_hz {
        if !(rate.is_finite() && (1000.0..=100_000.0).contains(&rate)) {
            return Err(format!("--physics-rate-hz {rate}: must be between 1000 and 100000"));
        }
        options.sim.physics_rate_hz = rate;
    }
    if let Some(text) = &args.wind_mps {
        let wind_mps = parse_vec3(text).map_err(|e| format!("--wind-mps '{text}': {e}"))?;
        if let Some(w) = wind_mps.iter().find(|w| w.abs() > 50.0) {
            return Err(format!("--wind-mps '{text}': '{w}' must be within ±50 m/s"));
        }
        options.sim.wind.mean_mps = wind_mps;
    }
    if let Some(std) = args.gust_std_mps {
        if !(std.is_finite() && (0.0..=20.0).contains(&std)) {
            return Err(format!("--gust-std-mps {std}: must be between 0 and 20 m/s"));
        }
        options.sim.wind.gust_std_mps = nalgebra::Vector3::repeat(std);
    }
    let plant_flags = PlantErrorFlags {
        payload_kg: args.payload_kg,
        cog_offset_m: args.cog_offset_m.clone(),
        rotor_scale: args.rotor_scale.clone(),
        torque_disturbance_nm: args.torque_disturbance_nm.clone(),
    };
    options.plant_errors = plant_flags.to_plant_errors(&options.sim.vehicle)?;
    if args.no_latency_compensation {
        options.eskf.latency_compensation = false;
        // The log's snapshot says what flew; the flag's value is in range, so this is accepted.
        let _ = table.set(cyb_params::ParamId::EkfLatComp, 0.0);
    }
    // Given, the flag wins over GEO_GAIN_SET; absent, the table's choice (matched by default) stays.
    let gains = match args.outer_gains.as_deref() {
        Some("agile") => Some(cyb_core::control::outer::GeometricGains::agile()),
        Some("standard") => Some(cyb_core::control::outer::GeometricGains::default()),
        _ => None,
    };
    if let Some(set) = args.outer_gains.as_deref() {
        options.stack.geometric_gains = gains;
        if let Some(i) = cyb_params::choices::GeoGainSet::LABELS.iter().position(|l| *l == set) {
            let _ = table.set(cyb_params::ParamId::GeoGainSet, i as f32);
        }
    }
    options.position_source = match args.position_source.as_deref() {
        Some("mocap") => Some(PositionSource::MoCap),
        Some("gnss") => Some(PositionSource::Gnss),
        _ => None,
    };
    if let Some(text) = &args.fix_dropout {
        let parts: Vec<f64> = text
            .split(',')
            .map(|p| p.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| format!("--fix-dropout '{text}': expected START_S,DURATION_S as two numbers"))?;
        match parts[..] {
            [start, duration]
                if start.is_finite() && duration.is_finite() && start >= 0.0 && duration > 0.0 =>
            {
                options.odometry_faults.dropout = Some((start, duration));
            }
            _ => return Err(format!("--fix-dropout '{text}': need START_S ≥ 0 and DURATION_S > 0")),
        }
    }
    if let Some(period) = args.outlier_every_s {
        if !(period.is_finite() && period >= 0.1) {
            return Err(format!("--outlier-every-s {period}: must be at least 0.1 s"));
        }
        if !(args.outlier_m.is_finite() && args.outlier_m.abs() <= 100.0) {
            return Err(format!("--outlier-m {}: must be finite and within ±100 m", args.outlier_m));
        }
        options.odometry_faults.outlier_period_s = Some(period);
        options.odometry_faults.outlier_offset_m = args.outlier_m as f32;
    }
    if let Some(std) = args.truth_noise_m {
        if !(std.is_finite() && (0.0..=1.0).contains(&std)) {
            return Err(format!("--truth-noise-m {std}: must be between 0 and 1 m"));
        }
        options.truth_noise.position_std_m = std;
        options.truth_noise.velocity_std_mps = 10.0 * std;
    }
    options.params = Some(table);
    options.faults = args.faults.clone();
    options.sim.battery.initial_soc = args.battery_soc;
    if let Some(path) = &args.log {
        check_log_path(path)?;
    }
    options.log = args.log.clone();
    if args.pil {
        options.pil = Some(args.pil_elf.clone().unwrap_or_else(cyb_sitl::pil::default_elf));
        options.pil_links =
            args.links.iter().map(|s| cyb_sitl::run::link::LinkSpec::parse(s)).collect::<Result<_, _>>()?;
    }
    let outcome = fly_file(&args.mission, &options).map_err(|e| e.to_string())?;
    let log = match outcome.log {
        None => None,
        Some(Ok(l)) => Some(l),
        Some(Err(e)) => {
            // The flight is whole even when its log is not: its report first, then the error.
            if args.json {
                let json = serde_json::to_string(&outcome.report).map_err(|e| format!("report: {e}"))?;
                println!("{json}");
            } else {
                println!("{}", outcome.report);
            }
            return Err(format!(
                "--log: {e}; the log is incomplete (cyb log recover reads what was written)"
            ));
        }
    };
    if args.json {
        let mut json = serde_json::to_value(&outcome.report).map_err(|e| format!("report: {e}"))?;
        if let (Some(l), Some(o)) = (&log, json.as_object_mut()) {
            o.insert(
                "log".into(),
                serde_json::json!({
                    "file": l.path.display().to_string(),
                    "frames": l.frames,
                    "truth_samples": l.truth_samples,
                }),
            );
        }
        println!("{json}");
    } else {
        println!("{}", outcome.report);
        if let Some(l) = &log {
            println!(
                "log       {}: {} frames, {} truth samples",
                l.path.display(),
                l.frames,
                l.truth_samples
            );
        }
    }
    Ok(())
}

/// Refuses a `--log` path that cannot be a log before anything flies: a directory, or one whose
/// folder does not exist (creating the file reports the rest, such as a read-only folder).
fn check_log_path(path: &std::path::Path) -> Result<(), String> {
    if path.is_dir() {
        return Err(format!(
            "--log {}: is a directory; give a file name such as flight.mcap",
            path.display()
        ));
    }
    let folder = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    if !folder.is_dir() {
        return Err(format!("--log {}: the folder {} does not exist", path.display(), folder.display()));
    }
    Ok(())
}

/// A `--fault` spec (the error names it and says what is allowed).
fn parse_fault(text: &str) -> Result<cyb_sim::FaultSpec, String> {
    cyb_sim::FaultSpec::parse(text).map_err(|e| e.to_string())
}

/// A `--battery-soc` fraction.
fn parse_soc(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if (0.0..=1.0).contains(&v) => Ok(v),
        _ => Err(format!("'{text}': a state of charge from 0 (empty) to 1 (full)")),
    }
}

/// The implementation a flag names, or `default` when the flag is absent.
fn pick<K>(
    name: Option<&str>,
    resolve: fn(&str) -> Result<K, selection::SelectionError>,
    default: K,
) -> Result<K, String> {
    name.map_or(Ok(default), |n| resolve(n).map_err(|e| e.to_string()))
}
