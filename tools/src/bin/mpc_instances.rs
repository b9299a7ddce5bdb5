//! `cyb-mpc-instances`: fly a mission in SITL with an MPC outer loop and write problem instances, as
//! the onboard solver posed them, for the solver benchmarks (`docs/mpc.md` gives the format).

use clap::Parser;
use cyb_core::control::mpc::PositionCost;
use cyb_core::control::outer::MpcController;
use cyb_core::variants::OuterKind;
use cyb_sitl::{FlightOptions, fly_file};
use cyb_tools::mpc_instances::InstanceFile;
use cyb_tools::workspace_root;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "cyb-mpc-instances", about = "Record MPC problem instances from a SITL flight")]
struct Args {
    /// Mission to fly.
    #[arg(long, default_value = "missions/data/indoor_figure8_timeopt.toml")]
    mission: PathBuf,
    /// Outer loop: mpctc or nmpc.
    #[arg(long, default_value = "mpctc", value_parser = ["mpctc", "nmpc"])]
    outer: String,
    /// Instances to keep, evenly spaced over the mission trajectory.
    #[arg(long, default_value_t = 20)]
    count: usize,
    /// Predict without drag (the CasADi benchmark poses the drag-free problem).
    #[arg(long)]
    no_drag: bool,
    /// Seed of the flight.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output file.
    #[arg(long)]
    out: PathBuf,
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("cyb-mpc-instances: {e}");
            ExitCode::from(2)
        }
    }
}

fn run(args: Args) -> Result<(), String> {
    if args.count == 0 {
        return Err("--count 0: keep at least one instance".into());
    }
    let root = workspace_root();
    let mission = if args.mission.is_absolute() { args.mission.clone() } else { root.join(&args.mission) };
    let mut options = FlightOptions { seed: args.seed, record_mpc_every: 1, ..FlightOptions::default() };
    let (kind, mode) = match args.outer.as_str() {
        "nmpc" => (OuterKind::Nmpc, PositionCost::Quadratic),
        _ => (OuterKind::Mpctc, PositionCost::Contour),
    };
    options.selection.outer = kind;
    options.stack.mpc.drag = !args.no_drag;
    let outcome = fly_file(&mission, &options).map_err(|e| e.to_string())?;
    if !outcome.report.completed {
        return Err(format!("{}: the flight did not complete; no instances written", mission.display()));
    }
    let all = &outcome.mpc_problems;
    if all.len() < args.count {
        return Err(format!("only {} solves recorded, fewer than --count {}", all.len(), args.count));
    }
    let picked: Vec<_> = (0..args.count).map(|i| all[i * all.len() / args.count]).collect();
    let controller = MpcController::new(options.sim.vehicle, options.stack.mpc, mode)
        .map_err(|field| format!("MPC tuning refused: {field}"))?;
    let name = mission.file_stem().and_then(|s| s.to_str()).unwrap_or("mission");
    let source = format!(
        "cyb-mpc-instances: {} solves of {} over INDI and the ESKF, seed {}, {} of {} solves of the mission trajectory, drag {}",
        args.outer,
        name,
        args.seed,
        args.count,
        all.len(),
        if args.no_drag { "off" } else { "on" }
    );
    let file = InstanceFile::from_problems(
        &source,
        &picked,
        controller.dynamics(),
        controller.cost(),
        controller.solver().settings(),
    );
    let text = serde_json::to_string(&file).map_err(|e| e.to_string())?;
    std::fs::write(&args.out, text + "\n").map_err(|e| format!("{}: {e}", args.out.display()))?;
    println!("wrote {} instances to {}", args.count, args.out.display());
    Ok(())
}
