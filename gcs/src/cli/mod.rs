//! The `cyb` command line: flags and subcommands ([`Cli`]), and the dispatch to one module per
//! group of subcommands. Every subcommand takes the global flags (`--link`, `--sysid`,
//! `--timeout`, `--json`, `--quiet`, `--key`) before or after its name. The JSON keys and exit codes are
//! the scripting interface, documented in `docs/cli.md`.

mod actions;
mod ctrl;
pub mod error;
mod fault_cmd;
mod log_cmd;
mod output;
mod params_cmd;
mod plot_cmd;
mod record_cmd;
mod replay_cmd;
mod replay_tui;
mod session;
mod signing_cmd;
mod sim_child;
mod status;
mod traj_cmd;
pub mod trajectory_load;
mod tui_cmd;
mod tui_recording;
mod tui_terminal;
mod watch;

use crate::link::LinkSpec;
use crate::link::spec::DEFAULT_LINK;
use clap::{Args, Parser, Subcommand};
use error::CliResult;
use output::Output;
use std::path::PathBuf;
use std::process::ExitCode;

/// The Cybflight ground station.
#[derive(Debug, Parser)]
#[command(name = "cyb", version, about, long_about = None)]
pub struct Cli {
    #[command(flatten)]
    pub global: Global,
    #[command(subcommand)]
    pub command: Command,
}

/// Flags every subcommand takes.
#[derive(Debug, Args, Clone)]
pub struct Global {
    /// The link: udpin:HOST:PORT, udpout:HOST:PORT, tcpin:HOST:PORT, tcpout:HOST:PORT or
    /// serial:PATH:BAUD.
    #[arg(long, global = true, default_value = DEFAULT_LINK, value_parser = LinkSpec::parse)]
    pub link: LinkSpec,
    /// Talk to this system id only (when several vehicles send heartbeats).
    #[arg(long, global = true, value_parser = clap::value_parser!(u8).range(1..))]
    pub sysid: Option<u8>,
    /// How long to wait for the vehicle's first heartbeat [s].
    #[arg(long, global = true, default_value_t = 5.0, value_parser = positive_seconds)]
    pub timeout: f64,
    /// Machine-readable output: one JSON document (or one per line for `watch`) on stdout.
    #[arg(long, global = true)]
    pub json: bool,
    /// Print nothing but errors (and the JSON asked for).
    #[arg(long, short, global = true)]
    pub quiet: bool,
    /// Sign everything sent with the key in FILE (64 hex digits; `cyb signing keygen`) and take
    /// only the vehicle's frames signed with it (docs/signing.md).
    #[arg(long, global = true, value_name = "FILE", value_parser = signing_cmd::KeyFile::parse)]
    pub key: Option<signing_cmd::KeyFile>,
}

fn positive_seconds(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 && v <= 3600.0 => Ok(v),
        _ => Err(format!("'{s}': expected seconds, more than 0 and at most 3600")),
    }
}

/// What to do.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The vehicle's state: armed, mode, phase, position, trajectory, controllers, link.
    Status,
    /// Parameters: list, get, set, save to a file, load from one, diff with one.
    #[command(subcommand)]
    Params(ParamsCommand),
    /// Trajectories: check a file, upload it, show one.
    #[command(subcommand)]
    Traj(TrajCommand),
    /// Arm the motors (the vehicle checks its pre-arm conditions).
    Arm,
    /// Disarm (refused in the air unless --force).
    Disarm {
        /// Disarm even in the air (the vehicle falls).
        #[arg(long)]
        force: bool,
    },
    /// Take off to ALT metres above the vehicle (default: the parameter MIS_TAKEOFF_ALT).
    Takeoff {
        /// Height above the vehicle [m].
        alt: Option<f32>,
        /// Wait until the vehicle holds at the top.
        #[arg(long)]
        wait: bool,
    },
    /// Land where the vehicle is; it disarms once down.
    Land {
        /// Wait until the vehicle is down and disarmed.
        #[arg(long)]
        wait: bool,
    },
    /// Fly the uploaded trajectory.
    Fly {
        /// Wait until the trajectory is finished, showing progress.
        #[arg(long)]
        wait: bool,
    },
    /// Stop and hold position.
    Hold,
    /// Stop the motors at once, in any mode (flight termination).
    Kill {
        /// Do not ask for confirmation.
        #[arg(long)]
        yes: bool,
    },
    /// Controllers: list what the firmware has, select the outer and inner loops.
    #[command(subcommand)]
    Ctrl(CtrlCommand),
    /// Fault injection in a simulated vehicle (cyb-sitl): inject, clear, list (docs/faults.md).
    #[command(subcommand)]
    Fault(FaultCommand),
    /// Stream telemetry as lines or JSON (one object per message).
    Watch(watch::WatchArgs),
    /// Record a flight log (MCAP: the raw MAVLink stream and decoded Foxglove channels).
    Record(record_cmd::RecordArgs),
    /// Play a flight log in the TUI (pause, seek, speed), or with --to send its MAVLink frames
    /// again, with their original timing, to any ground station.
    Replay(replay_cmd::ReplayArgs),
    /// Flight logs: what one holds, its summary, recovering one cut short, its figures.
    #[command(subcommand)]
    Log(log_cmd::LogCommand),
    /// MAVLink signing: make a key, provision it on the vehicle, switch it off.
    #[command(subcommand)]
    Signing(signing_cmd::SigningCommand),
    /// The terminal ground station on --link (press ? for the keys).
    Tui(TuiArgs),
    /// Start a simulated vehicle (cyb-sitl run) on a free local port and open the TUI on it; the
    /// vehicle stops when the TUI ends.
    Sim {
        #[command(flatten)]
        tui: TuiArgs,
        /// Flags for `cyb-sitl run`, after `--` (e.g. `cyb sim -- --seed 3 --param-file v.params`).
        #[arg(last = true)]
        sitl_args: Vec<String>,
    },
}

/// The TUI's own flags (`cyb tui`, `cyb sim`).
#[derive(Clone, Debug, clap::Args)]
pub struct TuiArgs {
    /// A folder of trajectory files (missions in TOML or the paper's YAML, polynomial files) for
    /// the plan page's list; repeatable. By default `missions/data` under the current folder.
    #[arg(long = "missions", value_name = "DIR")]
    pub mission_dirs: Vec<PathBuf>,
    /// Record a flight log from the start (MCAP; `r` starts and stops one while it runs).
    #[arg(long, value_name = "FILE.mcap")]
    pub record: Option<PathBuf>,
    /// Stream the telemetry to a Rerun viewer at URL (gRPC; by default the viewer's own address,
    /// rerun+http://127.0.0.1:9876/proxy). Needs a cyb built with the `rerun` feature.
    #[arg(long, value_name = "URL", num_args = 0..=1,
          default_missing_value = crate::rerun::layout::DEFAULT_VIEWER_URL)]
    pub rerun: Option<String>,
}

/// `cyb params …`
#[derive(Debug, Subcommand)]
pub enum ParamsCommand {
    /// Every parameter (optionally those whose name contains PATTERN).
    List {
        /// Case-insensitive part of the name.
        pattern: Option<String>,
    },
    /// Read parameters by name.
    Get {
        /// Names.
        #[arg(required = true)]
        names: Vec<String>,
    },
    /// Set a parameter (checked against the metadata first, confirmed by the vehicle's echo).
    Set {
        /// Name.
        name: String,
        /// Value (a number; `true`/`false` for booleans; a label such as `mpctc` for choices).
        value: String,
    },
    /// Save every parameter to a TOML file, with the metadata as comments.
    Save {
        /// Output file.
        file: PathBuf,
    },
    /// Load a TOML file: all values are checked first, then each write is confirmed.
    Load {
        /// Input file.
        file: PathBuf,
        /// Write the valid values even when others are not.
        #[arg(long)]
        partial: bool,
        /// Check and show what would change, write nothing.
        #[arg(long)]
        dry_run: bool,
    },
    /// Compare a TOML file with the vehicle.
    Diff {
        /// File.
        file: PathBuf,
    },
}

/// Where an uploaded trajectory is flown.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Frame {
    /// Shifted so that it starts where the vehicle is now.
    Relative,
    /// At the file's own coordinates (the vehicle's local frame, ENU in the file).
    Absolute,
}

/// `cyb traj …`
#[derive(Debug, Subcommand)]
pub enum TrajCommand {
    /// Plan and check a mission or polynomial file against the vehicle's limits, upload nothing.
    Check {
        /// Mission (TOML or the paper's YAML) or polynomial file (TOML with [[segment]]).
        file: PathBuf,
        /// Use the firmware's default limits instead of asking the vehicle.
        #[arg(long)]
        offline: bool,
        /// Also write the planned polynomial to this file.
        #[arg(long, value_name = "FILE")]
        write_poly: Option<PathBuf>,
    },
    /// Plan, check and upload a trajectory; confirms the vehicle's CRC.
    Upload {
        /// Mission or polynomial file.
        file: PathBuf,
        /// Fly it where the vehicle is now (relative) or at the file's coordinates (absolute).
        #[arg(long, value_enum, default_value_t = Frame::Relative)]
        frame: Frame,
        /// Start it as soon as the vehicle accepts it.
        #[arg(long)]
        start: bool,
    },
    /// Without FILE: the vehicle's loaded trajectory. With FILE: the planned trajectory's summary.
    Show {
        /// Mission or polynomial file.
        file: Option<PathBuf>,
    },
}

/// `cyb ctrl …`
#[derive(Debug, Subcommand)]
pub enum CtrlCommand {
    /// The outer and inner controllers (and estimators) compiled in, and the selected ones.
    List,
    /// Select the outer and/or inner controller, in flight too.
    Set {
        /// Outer loop, e.g. geometric or mpctc.
        #[arg(long)]
        outer: Option<String>,
        /// Inner loop, e.g. indi or pid.
        #[arg(long)]
        inner: Option<String>,
    },
}

/// `cyb fault …`
#[derive(Debug, Subcommand)]
pub enum FaultCommand {
    /// Inject a fault now: dropout, stuck, bias, motor, gnss-jump, link-loss or gust.
    Inject {
        /// Kind: dropout, stuck, bias, motor, gnss-jump, link-loss, gust.
        kind: String,
        /// Sensor (imu, position, baro, mag, esc, battery) for dropout/stuck/bias, motor number from
        /// 1 for motor, axis (east, north, up) for gnss-jump and gust.
        #[arg(long)]
        instance: Option<String>,
        /// Motor efficiency 0..1, bias offset (imu rad/s, position m, baro m, mag gauss, esc rad/s,
        /// battery V), jump [m] or gust speed [m/s].
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        magnitude: f32,
        /// How long [s]; until cleared when not given.
        #[arg(long)]
        duration: Option<f32>,
    },
    /// Remove every fault.
    Clear,
    /// The faults held (active or scheduled).
    List,
}

/// Runs the command line; returns the exit code (module docs).
pub fn main(cli: Cli) -> ExitCode {
    let out = Output::new(cli.global.json, cli.global.quiet);
    let runtime = match tokio::runtime::Builder::new_current_thread().enable_all().build() {
        Ok(r) => r,
        Err(e) => {
            out.error(&error::CliError::link(format!("cannot start the async runtime: {e}")));
            return ExitCode::from(error::Failure::Link.code());
        }
    };
    match runtime.block_on(run(&cli, &out)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            out.error(&e);
            e.exit_code()
        }
    }
}

async fn run(cli: &Cli, out: &Output) -> CliResult {
    let g = &cli.global;
    match &cli.command {
        Command::Status => status::run(g, out).await,
        Command::Params(c) => params_cmd::run(g, out, c).await,
        Command::Traj(c) => traj_cmd::run(g, out, c).await,
        Command::Arm => actions::arm(g, out).await,
        Command::Disarm { force } => actions::disarm(g, out, *force).await,
        Command::Takeoff { alt, wait } => actions::takeoff(g, out, *alt, *wait).await,
        Command::Land { wait } => actions::land(g, out, *wait).await,
        Command::Fly { wait } => actions::fly(g, out, *wait).await,
        Command::Hold => actions::hold(g, out).await,
        Command::Kill { yes } => actions::kill(g, out, *yes).await,
        Command::Ctrl(c) => ctrl::run(g, out, c).await,
        Command::Fault(c) => fault_cmd::run(g, out, c).await,
        Command::Watch(a) => watch::run(g, out, a).await,
        Command::Record(a) => record_cmd::run(g, out, a).await,
        Command::Log(c) => log_cmd::run(out, c),
        Command::Replay(a) => replay_cmd::run(out, a).await,
        Command::Signing(c) => signing_cmd::run(g, out, c).await,
        Command::Tui(args) => tui_cmd::tui(g, out, args).await,
        Command::Sim { tui, sitl_args } => tui_cmd::sim(g, out, tui, sitl_args).await,
    }
}
