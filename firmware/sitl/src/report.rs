//! The flight report: one JSON object, or a readable summary.

use cyb_core::vehicle::VehicleParams;
use cyb_sim::PlantErrors;
use serde::Serialize;
use std::fmt;

/// The plant errors a flight was flown with: how the simulated vehicle differed from the one the
/// controllers assumed. Every field is present; `applied` lists the ones that were on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlantErrorsReport {
    /// True when any plant error was on.
    pub active: bool,
    /// Unmodelled payload at the centre of mass [kg].
    pub payload_kg: f64,
    /// The payload as a share of the nominal mass (0.3 = +30 %).
    pub payload_fraction: f64,
    /// True centre of mass relative to the assumed one, body FLU [m].
    pub cog_offset_m: [f64; 3],
    /// Thrust factor of each motor, motor 1 (rotor index 0) first; 1.0 is nominal.
    pub rotor_thrust_scale: Vec<f64>,
    /// Constant torque disturbance, body FLU [N·m].
    pub torque_disturbance_nm: [f64; 3],
    /// One readable entry per error that was on, e.g. `motor 2 thrust ×0.85`.
    pub applied: Vec<String>,
}

impl PlantErrorsReport {
    /// The report of `errors` on `vehicle` (the nominal vehicle).
    pub fn new(errors: &PlantErrors, vehicle: &VehicleParams) -> Self {
        let nominal_kg = f64::from(vehicle.mass_kg);
        let payload_fraction = errors.payload_kg / nominal_kg;
        let scales: Vec<f64> =
            errors.rotor_thrust_scale.iter().take(vehicle.active_rotors().len()).copied().collect();
        let c = &errors.cog_offset_m;
        let tau = &errors.torque_disturbance_nm;
        let mut applied = Vec::new();
        if errors.payload_kg != 0.0 {
            applied.push(format!(
                "payload {:.3} kg (+{:.0} % of {nominal_kg:.3} kg)",
                errors.payload_kg,
                100.0 * payload_fraction
            ));
        }
        if *c != nalgebra::Vector3::zeros() {
            applied.push(format!("CoG offset ({:.4}, {:.4}, {:.4}) m", c.x, c.y, c.z));
        }
        for (i, k) in scales.iter().enumerate() {
            if *k != 1.0 {
                applied.push(format!("motor {} thrust ×{k}", i + 1));
            }
        }
        if *tau != nalgebra::Vector3::zeros() {
            applied.push(format!("torque disturbance ({:.4}, {:.4}, {:.4}) N·m", tau.x, tau.y, tau.z));
        }
        Self {
            active: !applied.is_empty(),
            payload_kg: errors.payload_kg,
            payload_fraction,
            cog_offset_m: [c.x, c.y, c.z],
            rotor_thrust_scale: scales,
            torque_disturbance_nm: [tau.x, tau.y, tau.z],
            applied,
        }
    }
}

/// Estimation errors over one stretch of a flight.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EstimationSummary {
    /// RMS position error (3-D) [m].
    pub rms_pos_m: f64,
    /// RMS velocity error (3-D) [m/s].
    pub rms_vel_mps: f64,
    /// RMS attitude error (rotation angle) [deg].
    pub rms_att_deg: f64,
    /// RMS tilt error (horizontal part of the attitude error, world axes) [deg].
    pub rms_tilt_deg: f64,
    /// RMS heading error (vertical part of the attitude error, world axes) [deg].
    pub rms_heading_deg: f64,
    /// Mean NEES (null without a covariance).
    pub nees_mean: Option<f64>,
}

/// INDI's counters over the flight.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct IndiReport {
    /// Ticks run.
    pub ticks: u32,
    /// Ticks whose rotor speeds came from the motor model (eRPM missing or stale).
    pub motor_model_ticks: u32,
    /// Ticks on the floor (direct inversion).
    pub ground_ticks: u32,
    /// Overruns (filters restarted).
    pub overruns: u32,
    /// Ticks whose torque increment was clipped.
    pub clipped_increments: u32,
    /// Ticks whose thrust correction was clipped.
    pub clipped_thrust: u32,
}

impl EstimationSummary {
    /// The summary of one accumulator.
    pub fn of(e: &crate::metrics::EstimationErrors) -> Self {
        Self {
            rms_pos_m: e.rms_position_m(),
            rms_vel_mps: e.rms_velocity_mps(),
            rms_att_deg: e.rms_attitude_deg(),
            rms_tilt_deg: e.rms_tilt_deg(),
            rms_heading_deg: e.rms_heading_deg(),
            nees_mean: e.nees_mean(),
        }
    }
}

/// The estimator's part of a flight report. Errors are the estimate against the simulator's truth,
/// sampled every 10 physics steps from arming to the end of the run (`mission`: the mission segment
/// only); counts are of position fixes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EstimatorReport {
    /// Implementation name.
    pub name: String,
    /// `mocap` or `gnss`.
    pub position_source: String,
    /// The errors over the whole flight (in JSON its fields sit at this object's top level; NEES of
    /// the 15-dimensional error state, null for estimators without a covariance).
    #[serde(flatten)]
    pub flight: EstimationSummary,
    /// The same errors over the mission segment only (takeoff, hover and landing left out).
    pub mission: EstimationSummary,
    /// The same errors from arming to the mission's start (ground, takeoff, hover).
    pub before_mission: EstimationSummary,
    /// The same errors after the mission (hover, landing, ground until disarmed).
    pub after_mission: EstimationSummary,
    /// Mean NEES per 3-block: position, velocity, attitude, accel bias, gyro bias (3 each if consistent).
    pub nees_blocks: Option<[f64; 5]>,
    /// Comparisons made.
    pub samples: usize,
    /// Fixes fused.
    pub applied: u32,
    /// Fixes refused by the innovation gate.
    pub rejected: u32,
    /// Fixes ignored (too old for the history, or unused by this estimator).
    pub ignored: u32,
    /// Fixes that arrived before initialisation.
    pub not_initialised: u32,
    /// Barometer samples fused and refused.
    pub baro_applied_rejected: [u32; 2],
    /// Magnetometer samples fused and refused.
    pub mag_applied_rejected: [u32; 2],
    /// Largest position 1-σ the estimator reported while armed (RMS of the three axes) [m].
    pub max_position_std_m: f64,
    /// Largest change of the position error between two comparisons (every 10 physics steps) [m]: a jump of the
    /// estimate that the vehicle did not make (re-acquisition after a dropout shows here).
    pub max_error_step_m: f64,
    /// Fixes removed by the fault injector (dropout).
    pub fixes_dropped_by_injection: u32,
    /// Outliers made by the fault injector.
    pub outliers_injected: u32,
}

/// Result of one SITL flight. Errors are the paper's: distance to the nearest point of the planned
/// path, over the mission segment only.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FlightReport {
    /// Mission name.
    pub mission: String,
    /// Outer-loop implementation.
    pub outer: String,
    /// Inner-loop implementation.
    pub inner: String,
    /// Geometric gain set: `standard`, `agile` or `custom`.
    pub outer_gains: String,
    /// INDI's counters (null with another inner loop).
    pub indi: Option<IndiReport>,
    /// The plant errors flown with (unknown to the controllers).
    pub plant_errors: PlantErrorsReport,
    /// The estimator and how well it did against the simulator's truth.
    pub estimator: EstimatorReport,
    /// Master seed.
    pub seed: u64,
    /// Took off, flew the whole mission, landed and disarmed, without a crash and without a
    /// failsafe taking over.
    pub completed: bool,
    /// The simulator reported a crash.
    pub crashed: bool,
    /// What the crash was, if any.
    pub crash_reason: Option<String>,
    /// Planned length of the mission segment [s, sim time].
    pub duration_s: f64,
    /// Time from arming to the end of the run [s, sim time].
    pub flight_time_s: f64,
    /// Length of the planned mission path [m].
    pub path_length_m: f64,
    /// Largest estimated speed during the mission [m/s].
    pub max_speed_mps: f64,
    /// Largest planned speed of the mission [m/s].
    pub ref_max_speed_mps: f64,
    /// RMS contour error of the estimated position [m].
    pub rms_error_m: f64,
    /// 95th-percentile contour error of the estimated position [m].
    pub p95_error_m: f64,
    /// Largest contour error of the estimated position [m].
    pub max_error_m: f64,
    /// RMS contour error of the true position [m].
    pub rms_error_true_m: f64,
    /// RMS of the controllers' tracking error (the estimate's distance to the reference point,
    /// CYB_CONTROLLER_STATUS.tracking_error) every physics step while the trajectory flies,
    /// takeoff to touchdown: what `cyb log summary` samples at 20 Hz [m].
    pub tracking_rms_m: f64,
    /// Largest tracking error, the same samples [m].
    pub tracking_max_m: f64,
    /// Tracking error samples.
    pub tracking_samples: usize,
    /// RMS time lag behind the plan over the mission segment, after a monotone alignment [s].
    pub lag_rms_s: f64,
    /// Largest time lag (or lead) [s].
    pub lag_max_s: f64,
    /// 95th-percentile contour error of the true position [m].
    pub p95_error_true_m: f64,
    /// Largest contour error of the true position [m].
    pub max_error_true_m: f64,
    /// Error samples (one per physics step in the mission segment).
    pub samples: usize,
    /// Simulated seconds per wall-clock second of the flight loop.
    pub realtime_factor: f64,
    /// Simulated time of the whole run [s].
    pub sim_time_s: f64,
    /// Wall-clock time of the flight loop [s].
    pub wall_time_s: f64,
    /// Arming attempts the supervisor refused (before the estimator was ready).
    pub arm_refusals: u32,
    /// GNSS fixes the adapter refused (no fix, too poor, malformed or too far from the origin).
    pub gnss_rejected: u32,
    /// Outer steps served by the fallback controller.
    pub outer_fallbacks: u32,
    /// Inner steps that fell back to a level hover wrench.
    pub inner_fallbacks: u32,
    /// Allocations that hit a rotor limit.
    pub saturated_allocations: u32,
    /// The failsafes raised in flight, as their STATUSTEXTs say them, with the sim time [s].
    pub failsafes: Vec<(f64, String)>,
    /// The flight mode when the run ended (e.g. `disarmed`, `land`).
    pub final_mode: String,
    /// True when the run ended disarmed.
    pub disarmed: bool,
    /// Largest horizontal distance of the true position from where the vehicle started [m].
    pub max_distance_from_home_m: f64,
    /// Largest true height above the floor [m].
    pub max_height_m: f64,
    /// True position when the run ended, world ENU [m].
    pub final_position_m: [f64; 3],
    /// The battery when the run ended.
    pub battery: BatteryReport,
    /// What happened along the way, in time order: fault notices (injected, started, ended) and
    /// mode changes, as `{time_s, text}`.
    pub events: Vec<FlightEvent>,
}

/// The battery at the end of a run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BatteryReport {
    /// Terminal voltage [V].
    pub voltage_v: f64,
    /// Charge drawn [mAh].
    pub consumed_mah: f64,
    /// True state of charge, 0 to 1.
    pub soc: f64,
}

/// One timed event of a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FlightEvent {
    /// Sim time [s].
    pub time_s: f64,
    /// What happened.
    pub text: String,
}

impl fmt::Display for FlightReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let verdict = if self.completed {
            "completed".to_string()
        } else if let Some(c) = &self.crash_reason {
            format!("CRASHED: {c}")
        } else {
            "NOT completed".to_string()
        };
        writeln!(f, "mission   {}  ({verdict})", self.mission)?;
        writeln!(
            f,
            "stack     outer={} ({} gains) inner={} estimator={} ({}) seed={}",
            self.outer,
            self.outer_gains,
            self.inner,
            self.estimator.name,
            self.estimator.position_source,
            self.seed
        )?;
        if self.plant_errors.active {
            writeln!(f, "plant     UNMODELLED {}", self.plant_errors.applied.join("; "))?;
        } else {
            writeln!(f, "plant     nominal")?;
        }
        for (t, text) in &self.failsafes {
            writeln!(f, "FAILSAFE  {t:.2} s  {text}")?;
        }
        writeln!(
            f,
            "mission   {:.2} s, {:.1} m path, max speed {:.2} m/s (planned {:.2})",
            self.duration_s, self.path_length_m, self.max_speed_mps, self.ref_max_speed_mps
        )?;
        writeln!(
            f,
            "error     rms {:.3} m  p95 {:.3} m  max {:.3} m   (true position: rms {:.3} m)",
            self.rms_error_m, self.p95_error_m, self.max_error_m, self.rms_error_true_m
        )?;
        writeln!(
            f,
            "tracking  rms {:.3} m  max {:.3} m   (estimate to reference, takeoff to touchdown)",
            self.tracking_rms_m, self.tracking_max_m
        )?;
        writeln!(
            f,
            "lag       rms {:.0} ms  max {:.0} ms behind the plan",
            self.lag_rms_s * 1e3,
            self.lag_max_s * 1e3
        )?;
        let e = &self.estimator;
        let nees = e.flight.nees_mean.map_or("–".to_string(), |n| format!("{n:.1} (15 if consistent)"));
        writeln!(
            f,
            "estimate  rms {:.4} m  {:.4} m/s  {:.3}° (tilt {:.3}°, heading {:.3}°)  NEES {nees}  fixes {} fused, {} rejected",
            e.flight.rms_pos_m,
            e.flight.rms_vel_mps,
            e.flight.rms_att_deg,
            e.flight.rms_tilt_deg,
            e.flight.rms_heading_deg,
            e.applied,
            e.rejected
        )?;
        writeln!(
            f,
            "end       mode {}{}, {:.2} m from home at most, {:.2} m high at most; battery {:.2} V, {:.0} mAh drawn",
            self.final_mode,
            if self.disarmed { "" } else { " (still armed)" },
            self.max_distance_from_home_m,
            self.max_height_m,
            self.battery.voltage_v,
            self.battery.consumed_mah
        )?;
        for e in &self.events {
            writeln!(f, "event     {:7.2} s  {}", e.time_s, e.text)?;
        }
        write!(
            f,
            "speed     {:.0}x real time ({:.1} s simulated in {:.2} s)",
            self.realtime_factor, self.sim_time_s, self.wall_time_s
        )
    }
}
