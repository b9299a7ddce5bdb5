//! `cyb-nn`: train the learned outer controller and compare it with MPCTC and geometric
//! (docs/nn.md).
//!
//! - `cyb-nn train`: flies randomised missions in the SITL, first with MPCTC (behaviour cloning),
//!   then with each new policy while an MPCTC rides along and labels every state the policy reached
//!   (DAgger); fits the MLP after each round (tools/nn/train.py, scikit-learn), and writes the
//!   policy file. The same `--seed` gives the same file.
//! - `cyb-nn eval`: flies the indoor slow and mid reference missions with nn, mpctc and geometric
//!   over seeds and prints the table; with `--check` it exits 1 unless every nn flight completes
//!   without a crash.

use clap::{Parser, Subcommand};
use cyb_core::control::outer::nn::{NnPolicy, Prior};
use cyb_core::scheduler::Selection;
use cyb_core::variants::{EstimatorKind, InnerKind, OuterKind};
use cyb_missions::{FlightPlanOptions, Mission};
use cyb_sitl::demonstrations::Demonstration;
use cyb_sitl::{FlightOptions, fly};
use cyb_tools::nn::{dataset, evaluation, fit, missions};
use cyb_tools::parallel::par_map;
use cyb_tools::workspace_root;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::path::{Path, PathBuf};
use std::process::{Command as Process, ExitCode};
use std::time::Instant;

#[derive(Parser)]
#[command(name = "cyb-nn", about = "Train and evaluate the learned outer controller")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Collect demonstrations, fit, write the policy file.
    Train(TrainArgs),
    /// Fly nn, mpctc and geometric on the reference missions.
    Eval(EvalArgs),
}

#[derive(clap::Args)]
struct TrainArgs {
    /// Seed of everything random: missions, flights, the fit.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Randomised flights per round.
    #[arg(long, default_value_t = 40)]
    flights: usize,
    /// DAgger rounds after the behaviour-cloning round (0: behaviour cloning only).
    #[arg(long, default_value_t = 1)]
    rounds: usize,
    /// Epochs of the fit after the last round.
    #[arg(long, default_value_t = 200)]
    epochs: usize,
    /// Epochs of the fits between rounds.
    #[arg(long, default_value_t = 60)]
    round_epochs: usize,
    /// DAgger rows farther than this from the reference are dropped [m]: there the expert's
    /// labels are saturated recoveries, far from what the policy flies.
    #[arg(long, default_value_t = 0.5)]
    dagger_max_error_m: f32,
    /// Largest gust σ of a training flight [m/s] (each flight draws its own from 0 to this).
    #[arg(long, default_value_t = 1.0)]
    max_gust_mps: f64,
    /// Learn the whole command (`none`) or MPCTC's departure from the geometric command
    /// (`geometric`, a residual policy; docs/nn.md).
    #[arg(long, value_parser = ["none", "geometric"], default_value = "geometric")]
    prior: String,
    /// Python with scikit-learn (tools/nn/requirements.txt is installed into it when missing).
    #[arg(long, default_value = "target/py-venv/bin/python")]
    python: PathBuf,
    /// The policy file to write.
    #[arg(long, default_value = "firmware/core/policies/nn_outer.cybnn")]
    out: PathBuf,
    /// Where the demonstration files go.
    #[arg(long, default_value = "target/nn-train")]
    work_dir: PathBuf,
    /// Flights at once.
    #[arg(long, default_value_t = 2)]
    jobs: usize,
}

#[derive(clap::Args)]
struct EvalArgs {
    /// Mission files (default: indoor slow and mid, every shape).
    missions: Vec<PathBuf>,
    /// The policy file (default: the one baked into this build).
    #[arg(long)]
    policy: Option<PathBuf>,
    /// Seeds 1..=N.
    #[arg(long, default_value_t = 3)]
    seeds: u64,
    /// Outer loops to fly beside nn.
    #[arg(long, value_delimiter = ',', default_value = "mpctc,geometric")]
    baselines: Vec<String>,
    /// Exit 1 unless every nn flight completes without a crash.
    #[arg(long)]
    check: bool,
    /// Flights at once.
    #[arg(long, default_value_t = 2)]
    jobs: usize,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let r = match cli.command {
        Command::Train(a) => train(a).map(|()| true),
        Command::Eval(a) => eval(a),
    };
    match r {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("cyb-nn: {e}");
            ExitCode::from(2)
        }
    }
}

/// A path relative to the workspace root, unless absolute.
fn rooted(p: &Path) -> PathBuf {
    if p.is_absolute() { p.to_path_buf() } else { workspace_root().join(p) }
}

/// Installs the trainer's requirements into `python`'s environment when scikit-learn is missing.
fn ensure_sklearn(python: &Path) -> Result<(), String> {
    let has = |p: &Path| {
        Process::new(p).args(["-c", "import sklearn"]).output().map(|o| o.status.success()).unwrap_or(false)
    };
    if has(python) {
        return Ok(());
    }
    let req = workspace_root().join("tools/nn/requirements.txt");
    eprintln!("installing {} into {}", req.display(), python.display());
    let ok = Process::new(python)
        .args(["-m", "pip", "install", "--quiet", "--disable-pip-version-check", "-r"])
        .arg(&req)
        .status()
        .map_err(|e| format!("cannot run {}: {e}", python.display()))?
        .success();
    if ok && has(python) {
        Ok(())
    } else {
        Err(format!("{}: scikit-learn could not be installed", python.display()))
    }
}

/// One training flight: its mission, its seed, its gust σ.
struct TrainingFlight {
    mission: Mission,
    seed: u64,
    gust_mps: f64,
}

/// What one round's flight gave.
struct Collected {
    demos: Vec<Demonstration>,
    crashed: bool,
    completed: bool,
}

fn collect(f: &TrainingFlight, policy: Option<&NnPolicy>, max_error_m: f32) -> Result<Collected, String> {
    let plan = cyb_missions::plan_flight(&f.mission, &FlightPlanOptions::default())
        .map_err(|e| format!("{}: {e}", f.mission.name))?;
    let mut o = FlightOptions {
        seed: f.seed,
        selection: Selection {
            outer: if policy.is_some() { OuterKind::Nn } else { OuterKind::Mpctc },
            inner: InnerKind::Indi,
            estimator: EstimatorKind::Eskf,
        },
        record_demonstrations: true,
        nn_policy: policy.map(|p| Box::new(p.clone())),
        ..FlightOptions::default()
    };
    o.demonstration_expert = Some(o.stack.mpc);
    // A policy beyond its envelope hands each step to the geometric fallback; in training the
    // flight goes on (the expert labels the way back) instead of the outer-failure failsafe landing.
    o.stack.failsafe.outer_fault_limit = 0;
    o.sim.wind.gust_std_mps = nalgebra::Vector3::repeat(f.gust_mps);
    let out = fly(&f.mission, &plan, &o).map_err(|e| format!("{}: {e}", f.mission.name))?;
    let near = |d: &Demonstration| policy.is_none() || dataset::position_error_m(d) <= max_error_m;
    let demos: Vec<Demonstration> = out.demonstrations.into_iter().filter(near).collect();
    Ok(Collected {
        demos: dataset::thin(&demos, 0.01),
        crashed: out.report.crashed,
        completed: out.report.completed,
    })
}

fn train(a: TrainArgs) -> Result<(), String> {
    let started = Instant::now();
    let root = workspace_root();
    let python = rooted(&a.python);
    ensure_sklearn(&python)?;
    let work = rooted(&a.work_dir);
    std::fs::create_dir_all(&work).map_err(|e| format!("{}: {e}", work.display()))?;
    let bases: Vec<Mission> = missions::reference_missions(&root)
        .iter()
        .map(|p| cyb_missions::load(p).map_err(|e| e.to_string()))
        .collect::<Result<_, _>>()?;
    let mut rng = Pcg64::seed_from_u64(a.seed);
    let prior = if a.prior == "geometric" { Prior::Geometric } else { Prior::None };
    let randomisation = missions::Randomisation::default();
    let (mut train_set, mut val_set) = (Vec::new(), Vec::new());
    let mut policy: Option<NnPolicy> = None;
    let mut last = None;
    println!(
        "| round | flown by | flights | not completed | crashed | rows added (train / val) | train loss | val loss |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for round in 0..=a.rounds {
        let flights: Vec<TrainingFlight> = (0..a.flights)
            .map(|i| {
                let base = &bases[i % bases.len()];
                let name = format!("{}-r{round}-{i}", base.name);
                TrainingFlight {
                    mission: missions::randomised(base, &randomisation, &mut rng, name),
                    seed: rng.random(),
                    gust_mps: rng.random_range(0.0..=a.max_gust_mps),
                }
            })
            .collect();
        let results = par_map(&flights, a.jobs, |f| collect(f, policy.as_ref(), a.dagger_max_error_m));
        let (mut crashed, mut incomplete, mut added) = (0, 0, (0, 0));
        for (i, r) in results.into_iter().enumerate() {
            let c = r?;
            crashed += usize::from(c.crashed);
            incomplete += usize::from(!c.completed);
            // Every fifth flight is held out: validation rows come from flights never fitted.
            if i % 5 == 4 {
                added.1 += c.demos.len();
                val_set.extend(c.demos);
            } else {
                added.0 += c.demos.len();
                train_set.extend(c.demos);
            }
        }
        let train_file = work.join("train.f32");
        let val_file = work.join("val.f32");
        dataset::write(&train_file, &train_set, prior)?;
        dataset::write(&val_file, &val_set, prior)?;
        let epochs = if round == a.rounds { a.epochs } else { a.round_epochs };
        let script = root.join("tools/nn/train.py");
        let f = fit::run(&python, &script, &train_file, &val_file, epochs, a.seed)?;
        // The envelope: where the training data reached, with a quarter more.
        let envelope_m = (1.25 * dataset::max_position_error_m(&train_set)).max(0.5);
        let bytes = fit::policy_bytes(&f, prior, envelope_m, a.seed)?;
        policy = Some(NnPolicy::parse(&bytes).map_err(|e| e.to_string())?);
        let by = if round == 0 { "mpctc" } else { "nn" };
        println!(
            "| {round} | {by} | {} | {incomplete} | {crashed} | {} / {} | {:.4} | {:.4} |",
            a.flights, added.0, added.1, f.train_loss, f.val_loss
        );
        last = Some((f, bytes, envelope_m));
    }
    let Some((f, bytes, envelope_m)) = last else { return Err("no round ran".into()) };
    let out = rooted(&a.out);
    std::fs::write(&out, &bytes).map_err(|e| format!("{}: {e}", out.display()))?;
    let rms = &f.val_rms_per_output;
    println!();
    println!("policy: {} ({} bytes), seed {}", a.out.display(), bytes.len(), a.seed);
    println!(
        "rows: {} train, {} validation; {} epochs; train loss {:.4}, validation loss {:.4} (MSE of the \
         normalised outputs)",
        f.train_rows, f.val_rows, f.epochs, f.train_loss, f.val_loss
    );
    if let [t, x, y, z] = rms[..] {
        println!(
            "validation RMS label error: T/m {t:.3} m/s², ω {x:.3} / {y:.3} / {z:.3} rad/s; envelope {envelope_m:.2} m"
        );
    }
    println!(
        "last fit {:.0} s; whole run {:.0} s (scikit-learn {}, numpy {})",
        f.fit_seconds,
        started.elapsed().as_secs_f64(),
        f.sklearn_version,
        f.numpy_version
    );
    Ok(())
}

fn eval(a: EvalArgs) -> Result<bool, String> {
    let root = workspace_root();
    let missions = if a.missions.is_empty() { missions::reference_missions(&root) } else { a.missions };
    let policy = match &a.policy {
        Some(p) => Some(cyb_sitl::flight::read_nn_policy(p)?),
        None => None,
    };
    let mut outers = vec![OuterKind::Nn];
    for b in &a.baselines {
        outers.push(
            OuterKind::from_name(b)
                .map_err(|_| format!("--baselines: '{b}' is not a compiled outer loop"))?,
        );
    }
    let flown = evaluation::fly_all(&missions, &outers, a.seeds, policy.as_ref(), a.jobs)?;
    evaluation::print_table(&flown, &outers, a.seeds);
    let failed: Vec<String> = flown
        .iter()
        .filter(|f| f.outer == OuterKind::Nn && !f.ok())
        .map(|f| format!("{} seed {}", f.mission, f.seed))
        .collect();
    if !failed.is_empty() {
        println!("nn flights not completed or crashed: {}", failed.join(", "));
    }
    Ok(!a.check || failed.is_empty())
}
