//! One headless SITL flight: takeoff → hover → mission → land, in lockstep.

use crate::demonstrations::{Demonstration, DemonstrationRecorder};
use crate::flight_core::{FlightCore, SitlCore};
use crate::flight_log::{LogHeader, LoggedFlight, SitlLog, params_flown, sitl_metadata};
use crate::metrics::{Covariance15, ErrorStats, EstimationErrors, PlannedPath, StateSample, time_lag};
use crate::odometry_faults::{Injected, OdometryFaultInjector, OdometryFaults};
use crate::outer_task::OuterTask;
use crate::pil::PilCore;
use crate::report::{
    BatteryReport, EstimationSummary, EstimatorReport, FlightEvent, FlightReport, IndiReport,
    PlantErrorsReport,
};
use crate::sensor_feed::{SensorFeed, truth_sample};
use crate::truth_noise::{TruthNoise, TruthPerturber};
use cyb_core::control::outer::nn::NnPolicy;
use cyb_core::control::outer::{MpcProblem, MpcTuning};
use cyb_core::estimation::{Eskf, EskfConfig};
use cyb_core::graph::Trajectory;
use cyb_core::scheduler::{FlightStack, Selection, StackConfig};
use cyb_core::supervisor::{FailsafeEvent, FailsafeKind, FlightMode};
use cyb_core::time::TimeUs;
use cyb_core::types::RotorCommands;
use cyb_core::variants::{EstimatorKind, EstimatorVariant, InnerKind, OuterKind, OuterVariant};
use cyb_core::vehicle::VehicleParams;
use cyb_endpoint::Vehicle;
use cyb_flightlog::LogError;
use cyb_missions::{Environment, FlightPlan, FlightPlanOptions, Mission};
use cyb_params::ParamTable;
use cyb_pil_protocol::serve::action_of;
use cyb_pil_protocol::{Estimate, Fix, MAX_SAMPLES, Sample, Step, heapless};
use cyb_sim::{FaultSpec, PlantErrors, SensorsConfig, SimConfig, Simulator};
use nalgebra::{UnitQuaternion, Vector3};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Everything that defines one flight.
#[derive(Clone, Debug)]
pub struct FlightOptions {
    /// Master seed of every noise source.
    pub seed: u64,
    /// Flight-graph implementations.
    pub selection: Selection,
    /// Loop rates.
    pub stack: StackConfig,
    /// Simulator configuration (its `seed` is overwritten by [`FlightOptions::seed`], its
    /// `plant_errors` by [`FlightOptions::plant_errors`]).
    pub sim: SimConfig,
    /// How the simulated vehicle differs from the one the controllers are built for (payload,
    /// centre-of-gravity offset, weak rotor, torque disturbance), unmodelled; default none.
    pub plant_errors: PlantErrors,
    /// Takeoff, hover and landing timing.
    pub plan: FlightPlanOptions,
    /// Time on the ground before arming [s].
    pub arm_delay_s: f64,
    /// Extra time allowed after the plan ends before the flight counts as not completed [s].
    pub overtime_s: f64,
    /// The position source; `None` picks it from the mission (MoCap indoors, RTK GNSS outdoors).
    pub position_source: Option<PositionSource>,
    /// Faults injected into the position source.
    pub odometry_faults: OdometryFaults,
    /// Faults of the simulated world (`--fault`), placed in sim time from boot (docs/faults.md).
    pub faults: Vec<FaultSpec>,
    /// ESKF configuration (used when the estimator is `eskf`).
    pub eskf: EskfConfig,
    /// Noise on the state the `truth` estimator receives (off by default).
    pub truth_noise: TruthNoise,
    /// Record the true and estimated state every physics step (for replay tests and logs).
    pub record_trace: bool,
    /// Record every this many MPC solves while the mission trajectory flies (0: none), for the
    /// solver benchmarks' problem instances.
    pub record_mpc_every: u32,
    /// Write the flight's log here ([`crate::flight_log`]); the file is replaced.
    pub log: Option<PathBuf>,
    /// Record a [`Demonstration`] at every outer step of the mission trajectory (for training the
    /// learned policy). Labelled by the flying controller itself, they need the stack not to
    /// emulate the solve delay.
    pub record_demonstrations: bool,
    /// With [`FlightOptions::record_demonstrations`]: an MPCTC with this tuning rides along and
    /// labels each step (DAgger), instead of the flying controller labelling its own.
    pub demonstration_expert: Option<MpcTuning>,
    /// The policy the `nn` outer loop flies instead of the baked one (a policy file loaded at run
    /// time).
    pub nn_policy: Option<Box<NnPolicy>>,
    /// The parameter table the flight was set up from, for the log's `cyb.parameters` (the CLI's
    /// `--param` values, with the selection in `CTL_*`). `None`: the defaults with the selection.
    /// The stack flies [`FlightOptions::stack`] either way.
    pub params: Option<ParamTable>,
    /// Hand the outer updates out to a task, as the board does ([`crate::outer_task`]), instead
    /// of running them inside the tick. The solve delay is then the task's; the stack's own
    /// emulation of it is off.
    pub offload_outer: bool,
    /// Fly the stack on the emulated Cortex-M7, this firmware ELF (`cyb-pil-fw`) in QEMU
    /// ([`crate::pil`]), instead of in this process.
    pub pil: Option<PathBuf>,
    /// With [`FlightOptions::pil`]: the links the firmware's MAVLink endpoint is bridged to (a
    /// ground station watching, or commanding, the lockstep flight); none by default.
    pub pil_links: Vec<crate::run::link::LinkSpec>,
}

impl Default for FlightOptions {
    fn default() -> Self {
        Self {
            seed: 1,
            selection: Selection {
                outer: OuterKind::Geometric,
                inner: InnerKind::Indi,
                estimator: EstimatorKind::Eskf,
            },
            // SITL solves in no simulated time; the board takes its solve time.
            stack: StackConfig { emulate_solve_delay: true, ..StackConfig::default() },
            sim: SimConfig::default(),
            plant_errors: PlantErrors::NONE,
            plan: FlightPlanOptions::default(),
            arm_delay_s: 0.2,
            overtime_s: 5.0,
            position_source: None,
            odometry_faults: OdometryFaults::default(),
            faults: Vec::new(),
            eskf: EskfConfig::default(),
            truth_noise: TruthNoise::default(),
            record_trace: false,
            record_mpc_every: 0,
            record_demonstrations: false,
            demonstration_expert: None,
            nn_policy: None,
            offload_outer: false,
            log: None,
            params: None,
            pil: None,
            pil_links: Vec::new(),
        }
    }
}

/// Which external sensor gives the estimator its position.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PositionSource {
    /// Motion capture: pose at 200 Hz, 5 ms latency.
    MoCap,
    /// RTK GNSS: position and velocity at 10 Hz, 50 ms latency.
    Gnss,
}

impl PositionSource {
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            PositionSource::MoCap => "mocap",
            PositionSource::Gnss => "gnss",
        }
    }
}

/// One recorded physics step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TraceSample {
    /// Simulation time.
    pub time: TimeUs,
    /// True position, world ENU [m].
    pub true_position_m: Vector3<f64>,
    /// Estimated position, world ENU [m] (NaN before the estimator initialises).
    pub estimated_position_m: Vector3<f64>,
    /// Rotor commands sent.
    pub throttle: [f32; 4],
    /// The simulator's truth, biases included.
    pub truth: StateSample,
    /// The estimate (with the ESKF's biases), once the estimator has one.
    pub estimate: Option<StateSample>,
}

/// A finished flight: its report and, when asked for, its trace.
#[derive(Clone, Debug)]
pub struct FlightOutcome {
    /// The summary.
    pub report: FlightReport,
    /// The per-step trace (empty unless [`FlightOptions::record_trace`]).
    pub trace: Vec<TraceSample>,
    /// MPC problems as posed in flight (empty unless [`FlightOptions::record_mpc_every`]).
    pub mpc_problems: Vec<MpcProblem>,
    /// The controller's demonstrations (empty unless [`FlightOptions::record_demonstrations`]).
    pub demonstrations: Vec<Demonstration>,
    /// The log, when [`FlightOptions::log`] asked for one: written whole, or the error that
    /// stopped it (the flight itself went on), which names the file.
    pub log: Option<Result<LoggedFlight, String>>,
}

/// Why a flight could not start.
#[derive(Debug, thiserror::Error)]
pub enum FlightError {
    /// The mission file is missing or malformed.
    #[error(transparent)]
    Mission(#[from] cyb_missions::MissionError),
    /// The mission cannot be planned.
    #[error("{path}: {source}")]
    Plan {
        /// Mission file.
        path: PathBuf,
        /// What went wrong.
        source: cyb_missions::PlanError,
    },
    /// The simulator configuration is invalid.
    #[error("simulator: {0}")]
    Sim(String),
    /// A fault cannot be injected.
    #[error("--fault: {0}")]
    Fault(cyb_sim::FaultError),
    /// The flight stack cannot be built.
    #[error("flight stack: {0}")]
    Stack(cyb_core::scheduler::StackError),
    /// The given policy cannot be flown.
    #[error("--nn-policy: {0}")]
    Policy(cyb_core::scheduler::PolicyRefused),
    /// Self-labelled demonstrations need the command of each step as it is computed.
    #[error(
        "recording the flying controller's demonstrations needs the solve delay off \
         (StackConfig::emulate_solve_delay = false)"
    )]
    DemonstrationsWithDelay,
    /// The log cannot be created.
    #[error("--log {0}")]
    Log(LogError),
    /// The PIL firmware cannot be started, refused the flight, or stopped answering.
    #[error("{0}")]
    Pil(String),
}

/// Reads and checks a policy file; the error names the file and what failed.
pub fn read_nn_policy(path: &Path) -> Result<NnPolicy, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("--nn-policy {}: {e}", path.display()))?;
    NnPolicy::parse(&bytes).map_err(|e| format!("--nn-policy {}: {e}", path.display()))
}

/// How long a run goes on after the simulator's crash [s].
const POST_CRASH_S: f32 = 1.0;

/// Loads, plans and flies the mission at `path`.
pub fn fly_file(path: &Path, options: &FlightOptions) -> Result<FlightOutcome, FlightError> {
    let mission = cyb_missions::load(path)?;
    let plan = cyb_missions::plan_flight(&mission, &options.plan)
        .map_err(|source| FlightError::Plan { path: path.to_path_buf(), source })?;
    fly_from(&mission, &plan, options, Some(path))
}

/// Flies a planned mission.
pub fn fly(
    mission: &Mission,
    plan: &FlightPlan,
    options: &FlightOptions,
) -> Result<FlightOutcome, FlightError> {
    fly_from(mission, plan, options, None)
}

/// Flies a planned mission from `mission_file` (for the log's metadata).
fn fly_from(
    mission: &Mission,
    plan: &FlightPlan,
    options: &FlightOptions,
    mission_file: Option<&Path>,
) -> Result<FlightOutcome, FlightError> {
    if options.plan.ground_z_m != 0.0 {
        return Err(FlightError::Sim(format!(
            "plan option ground_z_m = {}: the simulator's floor is z = 0, so the plan must land there",
            options.plan.ground_z_m
        )));
    }
    let start = &mission.start_m;
    let mut sim_config = options.sim;
    sim_config.seed = options.seed;
    sim_config.plant_errors = options.plant_errors;
    let source = options.position_source.unwrap_or(match mission.env {
        Environment::Indoor => PositionSource::MoCap,
        Environment::Outdoor => PositionSource::Gnss,
    });
    if source == PositionSource::Gnss {
        let d = SensorsConfig::outdoor();
        sim_config.sensors.mocap = d.mocap;
        sim_config.sensors.gnss.timing = d.gnss.timing;
    } else {
        let d = SensorsConfig::default();
        sim_config.sensors.mocap.timing = d.mocap.timing;
        sim_config.sensors.gnss.timing = d.gnss.timing;
    }
    sim_config.initial.position_m = Vector3::new(start[0], start[1], 0.0);
    let mut sim = Simulator::new(sim_config).map_err(|e| FlightError::Sim(e.to_string()))?;
    let rotor_count = sim.rotor_speeds_radps().len();
    for spec in &options.faults {
        let fault = spec.to_fault(sim.time(), rotor_count).map_err(FlightError::Fault)?;
        sim.faults_mut().inject(TimeUs::ZERO, fault).map_err(FlightError::Fault)?;
    }
    let home_m = sim.truth_f64().position_m;
    let mut max_distance_from_home_m: f64 = 0.0;
    let mut max_height_m: f64 = 0.0;
    let mut events: Vec<FlightEvent> = Vec::new();
    let mut last_mode = FlightMode::Disarmed;
    // The nominal vehicle: the plant errors stay unknown to the flight stack.
    let vehicle = sim.config().vehicle;
    if options.record_demonstrations
        && options.demonstration_expert.is_none()
        && options.stack.emulate_solve_delay
    {
        return Err(FlightError::DemonstrationsWithDelay);
    }
    let mut demonstrations = Vec::new();
    let mut recorder = match options.demonstration_expert {
        Some(tuning) => DemonstrationRecorder::with_expert(vehicle, tuning).map_err(|field| {
            FlightError::Sim(format!("demonstration expert: MPC tuning field {field} refused"))
        })?,
        None => DemonstrationRecorder::default(),
    };
    // The vehicle the firmware's endpoint reads its telemetry from; no parameter changes in
    // flight, so it ticks the stack exactly as built.
    let params = params_flown(options, &vehicle);
    let mut core: Box<dyn FlightCore> = match &options.pil {
        None => {
            let mut stack =
                FlightStack::new(vehicle, options.stack, options.selection).map_err(FlightError::Stack)?;
            // A fresh stack is disarmed, so neither can be refused.
            let _ = stack.load_trajectory(&plan.trajectory);
            if options.selection.estimator == EstimatorKind::Eskf {
                let _ = stack.set_estimator(EstimatorVariant::Eskf(Eskf::new(options.eskf)));
            }
            if let Some(policy) = &options.nn_policy {
                stack.set_nn_policy((**policy).clone()).map_err(FlightError::Policy)?;
            }
            let vehicle = Vehicle::from_stack(stack, params.clone(), options.stack);
            if options.offload_outer {
                let delay_us = if options.stack.emulate_solve_delay {
                    u64::from(options.stack.mpc.solve_delay_us)
                } else {
                    0
                };
                Box::new(SitlCore::with_outer_task(vehicle, OuterTask::new(delay_us)))
            } else {
                Box::new(SitlCore::new(vehicle))
            }
        }
        Some(elf) => {
            check_pil(options, &vehicle, &params)?;
            let emulate = options.stack.emulate_solve_delay;
            let links = options
                .pil_links
                .iter()
                .map(crate::run::link::Link::open)
                .collect::<Result<Vec<_>, _>>()
                .map_err(|e| FlightError::Pil(format!("--link: {e}")))?;
            Box::new(
                PilCore::start(elf, &params, emulate, &plan.trajectory, links).map_err(FlightError::Pil)?,
            )
        }
    };
    let mut log = match &options.log {
        Some(path) => {
            let header = LogHeader {
                seed: options.seed,
                mission: &mission.name,
                mission_file,
                params: &params,
                trajectory: &plan.trajectory,
            };
            Some(SitlLog::create(path, &header).map_err(FlightError::Log)?)
        }
        None => None,
    };

    let uses_truth = options.selection.estimator == EstimatorKind::Truth;
    let mut perturber = TruthPerturber::new(options.truth_noise, options.seed);
    let arm_at = TimeUs::from_secs_f64(options.arm_delay_s);
    let deadline =
        TimeUs::from_secs_f64(options.arm_delay_s + plan.trajectory.duration_s() as f64 + options.overtime_s);
    let mission_window = (plan.mission_start_s, plan.mission_end_s);

    let mut armed_at: Option<TimeUs> = None;
    let mut estimated = Vec::new();
    let mut estimated_at = Vec::new();
    let mut truth_positions = Vec::new();
    let mut max_speed_mps: f64 = 0.0;
    let mut arm_refusals = 0u32;
    let mut trace = Vec::new();
    let mut feed = SensorFeed::new(&sim);
    let mut faults = OdometryFaultInjector::new(options.odometry_faults);
    let mut est_errors = EstimationErrors::default();
    let mut est_errors_mission = EstimationErrors::default();
    let mut est_errors_before = EstimationErrors::default();
    let mut est_errors_after = EstimationErrors::default();
    let mut step: u64 = 0;
    let mut mpc_problems = Vec::new();
    let mut last_solves = 0u32;
    let mut tracking_m = Vec::new();
    let mut mode = FlightMode::Disarmed;
    let mut samples = Vec::new();

    let wall = Instant::now();
    loop {
        let now = sim.time();
        samples.clear();
        feed.samples(&mut sim, &mut samples);
        samples.retain_mut(|s| inject(&mut faults, s, now));
        if uses_truth {
            samples.push(truth_sample(&sim, &perturber.perturb(&sim.truth())));
        }
        // The plan starts on the ground where the vehicle stands, so it flies straight from idle.
        let arm = armed_at.is_none() && now >= arm_at;
        // Estimation error every 10 physics steps while armed (the arm comes before the tick).
        let sample_errors = (armed_at.is_some() || arm) && step.is_multiple_of(10);
        let due = heapless::Vec::from_slice(&samples).map_err(|_| {
            FlightError::Sim(format!(
                "{} samples due at {:.3} s; a step carries at most {MAX_SAMPLES}",
                samples.len(),
                now.as_secs_f64()
            ))
        })?;
        let request = Step { time_us: now.0, samples: due, arm_and_start: arm, covariance: sample_errors };
        let reply = core.step(&request).map_err(FlightError::Pil)?;
        if arm {
            if reply.started == Some(true) {
                armed_at = Some(now);
            } else {
                arm_refusals += 1;
            }
        }
        mode = FlightMode::ALL.get(usize::from(reply.mode)).copied().unwrap_or(mode);
        if let (Some(l), Some(v)) = (log.as_mut(), core.vehicle()) {
            l.step(now, v, &sim);
        }
        if let Some(e) = reply.tracking_error_m {
            tracking_m.push(f64::from(e));
        }
        if options.record_demonstrations
            && let Some(d) = core.vehicle().and_then(|v| recorder.observe(v.stack()))
        {
            demonstrations.push(d);
        }
        if options.record_mpc_every > 0
            && mode == FlightMode::Trajectory
            && let Some(v) = core.vehicle()
            && let Some(p) = mpc_problem(v.stack())
            && p.solves != last_solves
        {
            last_solves = p.solves;
            if p.solves.is_multiple_of(options.record_mpc_every) {
                mpc_problems.push(*p);
            }
        }
        // Estimate and truth are both taken at `now`, before the physics step.
        let view = reply.estimate.as_ref().map(|e| estimator_view(e, reply.covariance.as_ref()));
        let true_position_m = sim.truth_f64().position_m;
        let truth_now = truth_sample_of(&sim);
        if armed_at.is_some()
            && sample_errors
            && let Some((estimate, covariance)) = &view
        {
            let truth = &truth_now;
            est_errors.add(truth, estimate, covariance.as_ref());
            let t_plan = armed_at.map_or(0.0, |t| now.secs_since(t) as f64);
            let segment = if t_plan < mission_window.0 {
                &mut est_errors_before
            } else if t_plan <= mission_window.1 {
                &mut est_errors_mission
            } else {
                &mut est_errors_after
            };
            segment.add(truth, estimate, covariance.as_ref());
        }
        step += 1;
        let commands =
            RotorCommands { time: TimeUs(reply.time_us), throttle: reply.throttle, armed: reply.armed };
        sim.step(&commands);
        for n in sim.faults_mut().drain_notices() {
            events.push(FlightEvent { time_s: n.time.as_secs_f64(), text: n.to_string() });
        }
        if mode != last_mode {
            last_mode = mode;
            events.push(FlightEvent { time_s: now.as_secs_f64(), text: format!("mode: {}", mode.name()) });
        }
        let p = sim.truth_f64().position_m;
        max_distance_from_home_m = max_distance_from_home_m.max((p - home_m).xy().norm());
        max_height_m = max_height_m.max(p.z);

        if let Some(t_arm) = armed_at {
            let t_plan = now.secs_since(t_arm) as f64;
            if t_plan >= mission_window.0 && t_plan <= mission_window.1 {
                if let (Some((s, _)), Some(e)) = (&view, &reply.estimate) {
                    estimated.push(s.position_m);
                    estimated_at.push(t_plan);
                    let v = e.velocity_mps;
                    max_speed_mps = max_speed_mps.max(Vector3::new(v[0], v[1], v[2]).norm() as f64);
                }
                truth_positions.push(true_position_m);
            }
        }
        if options.record_trace {
            let e = view.as_ref().map_or(Vector3::repeat(f64::NAN), |(s, _)| s.position_m);
            let mut throttle = [0.0; 4];
            throttle.copy_from_slice(&commands.throttle[..4]);
            trace.push(TraceSample {
                time: now,
                true_position_m,
                estimated_position_m: e,
                throttle,
                truth: truth_now,
                estimate: view.map(|(s, _)| s),
            });
        }

        let flight_over = armed_at.is_some() && mode == FlightMode::Disarmed;
        // After a crash the run goes on for a moment, as the vehicle would: the stack sees the
        // impact (or the vehicle on its side) and disarms.
        let crash_over = sim.crash().is_some_and(|c| now.secs_since(c.time) >= POST_CRASH_S);
        if crash_over || flight_over || now >= deadline {
            break;
        }
    }
    let wall_s = wall.elapsed().as_secs_f64();
    let sim_s = sim.time().as_secs_f64();
    let summary = core.summary().map_err(FlightError::Pil)?;
    let final_mode = FlightMode::ALL.get(usize::from(summary.mode)).copied().unwrap_or(mode);
    let tracking = ErrorStats::of(&tracking_m);

    // The planned path of the mission segment, sampled every millisecond.
    let (path, ref_max_speed_mps) = mission_path(plan);
    let errors: Vec<f64> = estimated.iter().map(|p| path.distance_m(p)).collect();
    let errors_true: Vec<f64> = truth_positions.iter().map(|p| path.distance_m(p)).collect();
    let stats = ErrorStats::of(&errors);
    let stats_true = ErrorStats::of(&errors_true);
    let (lag_rms_s, lag_max_s) =
        time_lag(&path, plan.mission_start_s, plan.mission_end_s, &estimated, &estimated_at);
    let crash = sim.crash();
    let sel = options.selection;
    let report = FlightReport {
        mission: mission.name.clone(),
        outer: sel.outer.name().to_string(),
        inner: sel.inner.name().to_string(),
        outer_gains: ["standard", "agile"]
            .get(usize::from(summary.gain_set))
            .unwrap_or(&"custom")
            .to_string(),
        indi: summary.indi.map(|st| IndiReport {
            ticks: st.ticks,
            motor_model_ticks: st.model_ticks,
            ground_ticks: st.ground_ticks,
            overruns: st.overruns,
            clipped_increments: st.clipped_increments,
            clipped_thrust: st.clipped_thrust,
        }),
        plant_errors: PlantErrorsReport::new(&options.plant_errors, &vehicle),
        estimator: EstimatorReport {
            name: sel.estimator.name().to_string(),
            position_source: source.name().to_string(),
            flight: EstimationSummary::of(&est_errors),
            nees_blocks: est_errors.block_nees_mean(),
            mission: EstimationSummary::of(&est_errors_mission),
            before_mission: EstimationSummary::of(&est_errors_before),
            after_mission: EstimationSummary::of(&est_errors_after),
            samples: est_errors.count(),
            applied: summary.odometry[0],
            rejected: summary.odometry[1],
            ignored: summary.odometry[2],
            not_initialised: summary.odometry[3],
            baro_applied_rejected: summary.baro,
            mag_applied_rejected: summary.mag,
            max_position_std_m: est_errors.max_position_std_m(),
            max_error_step_m: est_errors.max_error_step_m(),
            fixes_dropped_by_injection: faults.dropped,
            outliers_injected: faults.outliers,
        },
        seed: options.seed,
        // The stack auto-disarms on the ground at the end of the plan (mission and landing), and
        // also after a failsafe's landing: one that acted (hold, land, descend, disarm) cut the
        // mission short.
        completed: crash.is_none()
            && summary.completed_flights > 0
            && summary.failsafes.iter().all(|f| f.action == 0),
        crashed: crash.is_some(),
        crash_reason: crash.map(|c| c.to_string()),
        duration_s: mission_window.1 - mission_window.0,
        lag_rms_s,
        lag_max_s,
        flight_time_s: armed_at.map_or(0.0, |t| sim.time().secs_since(t) as f64),
        path_length_m: path.length_m(),
        max_speed_mps,
        ref_max_speed_mps,
        rms_error_m: stats.rms,
        p95_error_m: stats.p95,
        max_error_m: stats.max,
        rms_error_true_m: stats_true.rms,
        tracking_rms_m: tracking.rms,
        tracking_max_m: tracking.max,
        tracking_samples: tracking.count,
        p95_error_true_m: stats_true.p95,
        max_error_true_m: stats_true.max,
        samples: stats.count,
        realtime_factor: sim_s / wall_s.max(1e-9),
        sim_time_s: sim_s,
        wall_time_s: wall_s,
        arm_refusals,
        gnss_rejected: feed.gnss_rejected,
        outer_fallbacks: summary.outer_fallbacks,
        inner_fallbacks: summary.inner_fallbacks,
        saturated_allocations: summary.saturated_allocations,
        failsafes: summary.failsafes.iter().map(failsafe_text).collect(),
        final_mode: final_mode.name().to_string(),
        disarmed: !final_mode.is_armed(),
        max_distance_from_home_m,
        max_height_m,
        final_position_m: sim.truth_f64().position_m.into(),
        battery: {
            let b = sim.battery().state();
            BatteryReport { voltage_v: b.voltage_v, consumed_mah: b.consumed_mah, soc: b.soc }
        },
        events,
    };
    let log = log.map(|l| {
        let arm_s = armed_at.map(|t| t.as_secs_f64());
        l.finish(sitl_metadata(&report, options, arm_s, plan)).map_err(|e| e.to_string())
    });
    Ok(FlightOutcome { report, trace, mpc_problems, demonstrations, log })
}

/// The MPC outer loop's last problem, when an MPC flies.
fn mpc_problem(stack: &FlightStack) -> Option<&MpcProblem> {
    match stack.outer()? {
        OuterVariant::Mpctc(c) | OuterVariant::Nmpc(c) => Some(c.problem()),
        _ => None,
    }
}

/// Passes a position fix through the fault injector (other samples pass unchanged); `false` when
/// the injector drops it.
fn inject(faults: &mut OdometryFaultInjector, sample: &mut Sample, now: TimeUs) -> bool {
    let Sample::Odometry(fix) = sample else { return true };
    match faults.apply(&fix.to_core(now)) {
        Injected::Unchanged(f) | Injected::Outlier(f) => {
            *fix = Fix::of(&f, now);
            true
        }
        Injected::Dropped => false,
    }
}

/// The simulator's truth in the estimator's error-state terms.
fn truth_sample_of(sim: &Simulator) -> StateSample {
    let t = sim.truth_f64();
    let imu = sim.sensors().imu().model();
    StateSample {
        position_m: t.position_m,
        velocity_mps: t.velocity_mps,
        attitude: t.attitude,
        accel_bias_mps2: imu.accel_bias_mps2(),
        gyro_bias_radps: imu.gyro_bias_radps(),
    }
}

/// The estimate with its biases, and (for the ESKF, when sent) its error-state covariance.
fn estimator_view(e: &Estimate, covariance: Option<&[[f32; 15]; 15]>) -> (StateSample, Option<Covariance15>) {
    let v3 = |v: &[f32; 3]| Vector3::new(v[0], v[1], v[2]).map(f64::from);
    let q = nalgebra::Quaternion::from(nalgebra::Vector4::from(e.attitude)).cast::<f64>();
    let sample = StateSample {
        position_m: v3(&e.position_m),
        velocity_mps: v3(&e.velocity_mps),
        attitude: UnitQuaternion::new_normalize(q),
        accel_bias_mps2: v3(&e.accel_bias_mps2),
        gyro_bias_radps: v3(&e.gyro_bias_radps),
    };
    let covariance = covariance.map(|p| Covariance15::from_fn(|r, c| f64::from(p[r][c])));
    (sample, covariance)
}

/// A failsafe of the summary as the report lists it: its time [s] and its message.
fn failsafe_text(f: &cyb_pil_protocol::Failsafe) -> (f64, String) {
    let time = TimeUs(f.time_us);
    let kind = FailsafeKind::ALL.get(usize::from(f.kind)).copied();
    match (kind, action_of(f.action)) {
        (Some(kind), Some(action)) => {
            (time.as_secs_f64(), FailsafeEvent { time, kind, action, value: f.value }.to_string())
        }
        _ => (time.as_secs_f64(), format!("failsafe of unknown kind {} (action {})", f.kind, f.action)),
    }
}

/// Refuses a PIL flight the firmware could not fly as asked: the firmware builds the reference
/// vehicle's stack from the parameter table alone, so the flight's vehicle, selection, stack and
/// ESKF configurations must be the table's; and the MPC problems and the log read the in-process
/// stack.
fn check_pil(
    options: &FlightOptions,
    vehicle: &VehicleParams,
    table: &ParamTable,
) -> Result<(), FlightError> {
    let refuse = |what: &str| Err(FlightError::Pil(format!("--pil: {what}")));
    if *vehicle != VehicleParams::reference() {
        return refuse("the firmware flies the reference vehicle; this simulator's nominal vehicle differs");
    }
    if options.record_mpc_every > 0 {
        return refuse("recording MPC problems reads the in-process stack; fly without --pil");
    }
    if options.log.is_some() {
        return refuse("--log records the in-process vehicle's telemetry; fly without --pil for a log");
    }
    if options.record_demonstrations {
        return refuse("recording demonstrations reads the in-process stack; fly without --pil");
    }
    if options.offload_outer {
        return refuse(
            "the firmware runs the outer update inside its tick; --offload-outer is the in-process stack's",
        );
    }
    if options.nn_policy.is_some() {
        return refuse(
            "the firmware flies its baked policy; --nn-policy loads one into the in-process stack only",
        );
    }
    let snap = table.snapshot();
    let base =
        StackConfig { emulate_solve_delay: options.stack.emulate_solve_delay, ..StackConfig::default() };
    let same = snap.selection() == options.selection
        && snap.stack_config_over(base).is_ok_and(|c| c == options.stack)
        && snap.eskf_config() == options.eskf;
    if !same {
        return refuse(
            "the firmware is configured from the parameter table, and this flight's stack or ESKF              configuration is not the table's (set it with --param)",
        );
    }
    Ok(())
}

/// The mission segment of the plan as a polyline sampled every millisecond, and its largest
/// planned speed [m/s], from one pass over the samples.
fn mission_path(plan: &FlightPlan) -> (PlannedPath, f64) {
    let (t0, t1) = (plan.mission_start_s, plan.mission_end_s);
    let n = ((t1 - t0) / 1e-3).ceil().max(1.0) as usize;
    let mut max_speed_mps: f64 = 0.0;
    let pts = (0..=n)
        .map(|i| {
            let f = plan.trajectory.evaluate((t0 + (t1 - t0) * i as f64 / n as f64) as f32);
            max_speed_mps = max_speed_mps.max(f.velocity_mps.norm() as f64);
            let p = f.position_m;
            Vector3::new(p.x() as f64, p.y() as f64, p.z() as f64)
        })
        .collect();
    (PlannedPath::new(pts), max_speed_mps)
}
