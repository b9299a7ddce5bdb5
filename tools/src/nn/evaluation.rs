//! The comparison the issue asks for: the policy, MPCTC and geometric on the same reference
//! missions and seeds (INDI, ESKF on MoCap, the SITL's emulated MPC solve delay, as
//! `cyb-mpc-sweep` flies them).

use crate::parallel::par_map;
use cyb_core::control::outer::nn::NnPolicy;
use cyb_core::scheduler::Selection;
use cyb_core::variants::{EstimatorKind, InnerKind, OuterKind};
use cyb_sitl::{FlightOptions, FlightReport, fly_file};
use std::path::{Path, PathBuf};

/// One flight's figures.
#[derive(Clone, Debug)]
pub struct Flown {
    /// Mission name.
    pub mission: String,
    /// Outer loop.
    pub outer: OuterKind,
    /// Seed.
    pub seed: u64,
    /// The report.
    pub report: FlightReport,
}

impl Flown {
    /// Completed without a crash.
    pub fn ok(&self) -> bool {
        self.report.completed && !self.report.crashed
    }
}

/// The stack options of an evaluation flight.
pub fn options(outer: OuterKind, seed: u64, policy: Option<&NnPolicy>) -> FlightOptions {
    let d = FlightOptions::default();
    FlightOptions {
        seed,
        selection: Selection { outer, inner: InnerKind::Indi, estimator: EstimatorKind::Eskf },
        nn_policy: policy.filter(|_| outer == OuterKind::Nn).map(|p| Box::new(p.clone())),
        ..d
    }
}

/// Flies every mission × outer × seed on `jobs` threads; results in a fixed order.
pub fn fly_all(
    missions: &[PathBuf],
    outers: &[OuterKind],
    seeds: u64,
    policy: Option<&NnPolicy>,
    jobs: usize,
) -> Result<Vec<Flown>, String> {
    let mut work = Vec::new();
    for m in missions {
        for &o in outers {
            for s in 1..=seeds {
                work.push((m.clone(), o, s));
            }
        }
    }
    par_map(&work, jobs, |(path, outer, seed)| fly_one(path, *outer, *seed, policy)).into_iter().collect()
}

fn fly_one(path: &Path, outer: OuterKind, seed: u64, policy: Option<&NnPolicy>) -> Result<Flown, String> {
    let outcome =
        fly_file(path, &options(outer, seed, policy)).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(Flown { mission: outcome.report.mission.clone(), outer, seed, report: outcome.report })
}

/// Mean of `f` over the flights of `mission` with `outer`, and how many did not complete or crashed.
fn summary(
    flown: &[Flown],
    mission: &str,
    outer: OuterKind,
    f: impl Fn(&FlightReport) -> f64,
) -> (f64, usize, usize) {
    let these: Vec<&Flown> = flown.iter().filter(|x| x.mission == mission && x.outer == outer).collect();
    let mean = these.iter().map(|x| f(&x.report)).sum::<f64>() / these.len().max(1) as f64;
    (mean, these.iter().filter(|x| !x.ok()).count(), these.len())
}

/// The table: per mission, each outer loop's mean contour error (RMS over the mission segment, as
/// `cyb-mpc-sweep`), its mean tracking error (distance to the sampled reference point, over the
/// whole trajectory), and flights that did not complete.
pub fn print_table(flown: &[Flown], outers: &[OuterKind], seeds: u64) {
    let mut missions: Vec<String> = Vec::new();
    for f in flown {
        if !missions.contains(&f.mission) {
            missions.push(f.mission.clone());
        }
    }
    let names: Vec<&str> = outers.iter().map(|o| o.name()).collect();
    println!(
        "Contour error (RMS over the mission, cm) | tracking error (RMS to the reference point, cm); mean of {seeds} \
         seed(s); INDI + ESKF on MoCap; ✗n = n flights not completed or crashed"
    );
    let head: Vec<String> = names.iter().map(|n| format!("{n} contour | {n} tracking")).collect();
    println!("| mission | {} |", head.join(" | "));
    println!("|---|{}", "---|".repeat(2 * names.len()));
    for m in &missions {
        let cells: Vec<String> = outers
            .iter()
            .map(|&o| {
                let (contour, bad, _) = summary(flown, m, o, |r| r.rms_error_m);
                let (tracking, _, _) = summary(flown, m, o, |r| r.tracking_rms_m);
                let mark = if bad > 0 { format!(" ✗{bad}") } else { String::new() };
                format!("{:.2}{mark} | {:.2}", 100.0 * contour, 100.0 * tracking)
            })
            .collect();
        println!("| {m} | {} |", cells.join(" | "));
    }
}
