//! `cyb-sitl fly --log FILE.mcap`: a headless flight's log, in the ground station's format
//! ([`cyb_flightlog`], docs/logs.md), so `cyb log info|summary|recover`, Foxglove and the Python
//! readers take it as they take a `cyb record` of a live vehicle.
//!
//! - `/mavlink` and the decoded channels: what the vehicle would send. The firmware's own
//!   [`Endpoint`] is polled every physics step, after the tick, with its default stream rates (as
//!   `cyb-sitl run` sends them: ATTITUDE_QUATERNION 50 Hz, LOCAL_POSITION_NED 30 Hz,
//!   CYB_CONTROLLER_STATUS 20 Hz, …), and its frames are encoded as on a link; beside them the
//!   SITL host's SIM_STATE at 50 Hz, as `cyb-sitl run` sends it.
//! - The truth channels ([`cyb_flightlog::truth`]) every [`TRUTH_INTERVAL_US`] of simulated time.
//! - Metadata: `cyb.vehicle` (who and what), `cyb.parameters` (the table the flight was set up
//!   from), and at the end `cyb.sitl` (seed, mission, selection and the plan's times in log time);
//!   the flight's trajectory as the plan (`/plan`) and as the attachment `trajectory-0.toml`, as
//!   the TUI logs an accepted upload (id 0: no upload, the trajectory was loaded at boot).
//!
//! The log time is the simulated time since boot [ns], so a log depends on the seed and the
//! options alone: the same flight gives the same bytes. Nothing is dropped: the writer runs in the
//! flight loop. The first write error stops the log (the flight goes on) and is reported at the end.

use crate::FlightOptions;
use crate::report::FlightReport;
use crate::run::sim_state::sim_state;
use cyb_core::graph::Trajectory;
use cyb_core::time::TimeUs;
use cyb_core::trajectory::PiecewisePolynomial;
use cyb_core::variants::{EstimatorKind, InnerKind, OuterKind};
use cyb_endpoint::{Endpoint, EndpointConfig, Vehicle};
use cyb_flightlog::{FlightLogWriter, LogClock, LogError, TruthState, topics};
use cyb_missions::FlightPlan;
use cyb_params::{ParamId, ParamTable};
use cyb_protocol::framing::Encoder;
use cyb_protocol::ned::Ned;
use cyb_sim::Simulator;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Interval of the truth channels [µs] of simulated time (100 Hz).
pub const TRUTH_INTERVAL_US: u64 = 10_000;
/// Interval of SIM_STATE on `/mavlink` [µs] (50 Hz, as `cyb-sitl run`).
pub const SIM_STATE_INTERVAL_US: u64 = crate::run::SIM_STATE_INTERVAL_US;
/// Points of the planned path on `/plan` (as the TUI logs an upload).
pub const PLAN_POINTS: usize = 600;
/// The attachment holding the flight's trajectory.
pub const TRAJECTORY_ATTACHMENT: &str = "trajectory-0.toml";

/// Who flew what, for the metadata written when the log starts.
#[derive(Clone, Debug)]
pub struct LogHeader<'a> {
    /// Master seed.
    pub seed: u64,
    /// Mission name.
    pub mission: &'a str,
    /// Mission file, when the mission came from one.
    pub mission_file: Option<&'a Path>,
    /// The parameter table the flight was set up from.
    pub params: &'a ParamTable,
    /// The whole flight's trajectory, ground to ground.
    pub trajectory: &'a PiecewisePolynomial,
}

/// A finished log.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoggedFlight {
    /// The file.
    pub path: PathBuf,
    /// MAVLink frames on `/mavlink`.
    pub frames: u64,
    /// Samples on each truth channel.
    pub truth_samples: u64,
}

/// The log of one flight being written (module docs).
pub struct SitlLog {
    writer: FlightLogWriter,
    endpoint: Endpoint,
    encoder: Encoder,
    next_truth_us: u64,
    next_sim_state_us: u64,
    truth_samples: u64,
    error: Option<LogError>,
}

fn ns(t: TimeUs) -> u64 {
    t.0.saturating_mul(1000)
}

/// `n` points along `trajectory` at even times, local NED [m] (what the TUI logs for an upload).
fn plan_points_ned_m(trajectory: &PiecewisePolynomial, n: usize) -> Vec<[f32; 3]> {
    let duration = trajectory.duration_s();
    (0..n)
        .map(|i| {
            let p = trajectory.evaluate(duration * i as f32 / (n.max(2) - 1) as f32).position_m;
            Ned::from_world(&p).0
        })
        .collect()
}

impl SitlLog {
    /// Creates `path` (replacing a file there, as `cyb record` does) and writes what is known
    /// before the flight: `cyb.vehicle`, `cyb.parameters`, the plan and its attachment.
    pub fn create(path: &Path, header: &LogHeader<'_>) -> Result<Self, LogError> {
        let recorder = format!("cyb-sitl {}", env!("CARGO_PKG_VERSION"));
        // Log time = simulated time: the clock only supplies the epoch, 0 = boot.
        let mut writer = FlightLogWriter::create(path, &recorder, LogClock::new(Instant::now(), 0))?;
        let config = EndpointConfig::default();
        let mut vehicle = BTreeMap::from([
            ("system_id".to_string(), config.system_id.to_string()),
            ("component_id".to_string(), config.component_id.to_string()),
            ("link".to_string(), "none: cyb-sitl fly, headless in lockstep".to_string()),
            ("recorder".to_string(), recorder),
            ("vehicle".to_string(), "SITL (cyb-sitl fly, simulated)".to_string()),
            ("seed".to_string(), header.seed.to_string()),
            ("mission".to_string(), header.mission.to_string()),
        ]);
        if let Some(f) = header.mission_file {
            vehicle.insert("mission_file".to_string(), f.display().to_string());
        }
        writer.metadata(topics::VEHICLE_METADATA, vehicle)?;
        let params = ParamId::ALL
            .iter()
            .map(|&id| (id.name().to_string(), cyb_params::file::value_to_string(id, header.params.get(id))))
            .collect();
        writer.metadata(topics::PARAMETERS_METADATA, params)?;
        writer.plan_at(0, &plan_points_ned_m(header.trajectory, PLAN_POINTS))?;
        let toml = cyb_missions::upload::to_poly_toml(header.trajectory.segments(), Some(header.mission));
        writer.attach_at(0, TRAJECTORY_ATTACHMENT, "application/toml", toml.as_bytes())?;
        Ok(Self {
            writer,
            endpoint: Endpoint::new(config),
            encoder: Encoder::new(config.system_id, config.component_id),
            next_truth_us: 0,
            next_sim_state_us: 0,
            truth_samples: 0,
            error: None,
        })
    }

    /// Logs the step at `now`: called after the vehicle's tick and before the physics step, so the
    /// vehicle's telemetry and the simulator's truth are both of `now`.
    pub fn step(&mut self, now: TimeUs, vehicle: &mut Vehicle, sim: &Simulator) {
        if self.error.is_some() {
            return;
        }
        let t = ns(now);
        let Self { writer, endpoint, encoder, error, .. } = self;
        endpoint.poll(now, vehicle, &mut |m| {
            if error.is_none() {
                let frame = encoder.encode(m);
                *error = writer.frame_at(t, frame.raw_bytes(), m).err();
            }
        });
        if self.error.is_none() && now.0 >= self.next_sim_state_us {
            self.next_sim_state_us = self.next_sim_state_us.saturating_add(SIM_STATE_INTERVAL_US);
            let m = sim_state(sim);
            let frame = self.encoder.encode(&m);
            self.error = self.writer.frame_at(t, frame.raw_bytes(), &m).err();
        }
        if self.error.is_none() && now.0 >= self.next_truth_us {
            self.next_truth_us = self.next_truth_us.saturating_add(TRUTH_INTERVAL_US);
            self.truth_samples += 1;
            self.error = self.writer.truth(t, &truth_state(sim)).err();
        }
    }

    /// Writes `cyb.sitl` (`sitl`: name → value), the summary, and closes the file; the first error
    /// of the flight if one stopped the log.
    pub fn finish(mut self, sitl: BTreeMap<String, String>) -> Result<LoggedFlight, LogError> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.writer.metadata(topics::SITL_METADATA, sitl)?;
        let path = self.writer.path().to_path_buf();
        let frames = self.writer.finish()?;
        Ok(LoggedFlight { path, frames, truth_samples: self.truth_samples })
    }
}

/// The parameter table of `options` for the log: the given one or the defaults, with the
/// selection flown in `CTL_*`.
pub fn params_flown(options: &FlightOptions, vehicle: &cyb_core::vehicle::VehicleParams) -> ParamTable {
    let mut table = options.params.clone().unwrap_or_else(|| ParamTable::new(vehicle));
    let sel = options.selection;
    let index = |i: Option<usize>| i.unwrap_or(0) as f32;
    // Each index names a compiled variant, so the table accepts it; a refusal keeps the old value.
    let _ = table.set(ParamId::CtlOuter, index(OuterKind::ALL.iter().position(|k| *k == sel.outer)));
    let _ = table.set(ParamId::CtlInner, index(InnerKind::ALL.iter().position(|k| *k == sel.inner)));
    let _ =
        table.set(ParamId::CtlEstimator, index(EstimatorKind::ALL.iter().position(|k| *k == sel.estimator)));
    table
}

/// The log's `cyb.sitl` metadata: how the flight was set up, and its plan's times in log time
/// [s since boot] (`armed_at_s` + the plan's own times).
pub fn sitl_metadata(
    report: &FlightReport,
    options: &FlightOptions,
    armed_at_s: Option<f64>,
    plan: &FlightPlan,
) -> BTreeMap<String, String> {
    let w = &options.sim.wind;
    let mut m = BTreeMap::from([
        ("seed".to_string(), report.seed.to_string()),
        ("mission".to_string(), report.mission.clone()),
        ("outer".to_string(), report.outer.clone()),
        ("inner".to_string(), report.inner.clone()),
        ("estimator".to_string(), report.estimator.name.clone()),
        ("position_source".to_string(), report.estimator.position_source.clone()),
        ("log_time".to_string(), "simulated time since boot [ns]".to_string()),
        ("physics_rate_hz".to_string(), options.sim.physics_rate_hz.to_string()),
        ("truth_rate_hz".to_string(), (1e6 / TRUTH_INTERVAL_US as f64).to_string()),
        ("wind_mean_enu_mps".to_string(), format!("{},{},{}", w.mean_mps.x, w.mean_mps.y, w.mean_mps.z)),
        (
            "gust_std_mps".to_string(),
            format!("{},{},{}", w.gust_std_mps.x, w.gust_std_mps.y, w.gust_std_mps.z),
        ),
        ("plant_errors".to_string(), report.plant_errors.applied.join("; ")),
        ("completed".to_string(), report.completed.to_string()),
    ]);
    if let Some(a) = armed_at_s {
        for (k, t) in [
            ("armed_at_s", 0.0),
            ("mission_start_s", plan.mission_start_s),
            ("mission_end_s", plan.mission_end_s),
            ("landing_end_s", plan.landing_end_s),
        ] {
            m.insert(k.to_string(), (a + t).to_string());
        }
    }
    m
}

/// The simulator's truth now, for the truth channels.
pub fn truth_state(sim: &Simulator) -> TruthState {
    let t = sim.truth_f64();
    let v3 = |v: &nalgebra::Vector3<f64>| [v.x, v.y, v.z];
    let q = t.attitude.quaternion();
    TruthState {
        time_us: t.time.0,
        position_enu_m: v3(&t.position_m),
        velocity_enu_mps: v3(&t.velocity_mps),
        attitude_wxyz: [q.w, q.i, q.j, q.k],
        body_rate_flu_radps: v3(&t.body_rate_radps),
        acceleration_enu_mps2: v3(&t.acceleration_mps2),
        rotor_speed_radps: t.rotor_speed_radps.iter().take(t.rotor_count).copied().collect(),
        thrust_n: t.thrust_n,
        wind_enu_mps: v3(&t.wind_mps),
    }
}
