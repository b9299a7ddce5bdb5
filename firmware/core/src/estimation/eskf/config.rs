//! ESKF parameters: process noise, alignment, initial uncertainty, measurement noise, gates, health.
//!
//! Every field states its unit. Defaults match the simulator's sensor models (`cyb-sim`): IMU at
//! 1 kHz, MoCap 200 Hz, GNSS 10 Hz, barometer and magnetometer 50 Hz.

use super::gating::Gate;
use nalgebra::Vector3;

/// Continuous-time IMU noise densities, turned into the discrete process noise `Q` per predict step.
///
/// With step `Δt`, accelerometer density `σ_a`, gyro density `σ_g` and bias walks `σ_ba`, `σ_bg`
/// (all scaled by `inflation` on the variance):
///
/// ```text
/// Q_vv = σ_a² Δt I     Q_pp = σ_a² Δt³/4 I     Q_pv = σ_a² Δt²/2 I   (noise held over the step,
///                                                                   as a sampled IMU delivers it)
/// Q_θθ = σ_g² Δt I     Q_ba = σ_ba² Δt I       Q_bg = σ_bg² Δt I
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProcessNoise {
    /// Gyro white-noise density [rad/s/√Hz] (default 3.4e-4).
    pub gyro_noise_density_radps_rthz: f32,
    /// Gyro bias random-walk density [rad/s²/√Hz] (default 3.9e-5).
    pub gyro_bias_walk_radps2_rthz: f32,
    /// Accelerometer white-noise density [m/s²/√Hz] (default 4e-3).
    pub accel_noise_density_mps2_rthz: f32,
    /// Accelerometer bias random-walk density [m/s³/√Hz] (default 6e-3).
    pub accel_bias_walk_mps3_rthz: f32,
    /// Tuning factor multiplying every variance of `Q` (≥ 1 makes the filter humbler). Default 1.4:
    /// the densities alone leave the filter over-confident on the MoCap mid missions in SITL
    /// (average NEES 17.9–21.2 instead of 15, mostly attitude and velocity) while the GNSS ones sit in
    /// the band; 1.4 puts all eight inside the 20-seed 95 % band (`cyb-nees`; 1.3 left the MoCap
    /// circle at 17.7, above it).
    pub inflation: f32,
}

impl Default for ProcessNoise {
    fn default() -> Self {
        Self {
            gyro_noise_density_radps_rthz: 3.4e-4,
            gyro_bias_walk_radps2_rthz: 3.9e-5,
            accel_noise_density_mps2_rthz: 4.0e-3,
            accel_bias_walk_mps3_rthz: 6.0e-3,
            inflation: 1.4,
        }
    }
}

/// Static alignment: how the first IMU samples become roll, pitch and gyro bias.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlignmentConfig {
    /// Length of one averaging window [s] (default 0.2 s = 200 samples at 1 kHz).
    pub window_s: f32,
    /// Largest per-axis gyro standard deviation in a window that still counts as still [rad/s]
    /// (default 0.05; the simulator's gyro noise is ≈ 0.011 rad/s per sample at 1 kHz).
    pub max_gyro_std_radps: f32,
    /// Largest per-axis accelerometer standard deviation that still counts as still [m/s²]
    /// (default 0.5; the simulator's is ≈ 0.13 m/s² per sample).
    pub max_accel_std_mps2: f32,
    /// Largest `| ‖f̄‖ − g |` accepted as "only gravity is measured" [m/s²] (default 1.0).
    pub max_gravity_error_mps2: f32,
}

impl Default for AlignmentConfig {
    fn default() -> Self {
        Self { window_s: 0.2, max_gyro_std_radps: 0.05, max_accel_std_mps2: 0.5, max_gravity_error_mps2: 1.0 }
    }
}

/// Initial 1-σ uncertainty at the first fix: the diagonal of `P`, plus, for a tilt from the static
/// alignment, its correlation with the accelerometer bias (see the `init` module).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitialUncertainty {
    /// Position per axis [m] (default 0.1); the fix's own σ is used when it is larger.
    pub position_std_m: f32,
    /// Velocity per axis [m/s] (default 0.5), when the fix has no velocity.
    pub velocity_std_mps: f32,
    /// Roll and pitch, world axes, when MoCap gives the attitude [rad] (default 0.05).
    pub tilt_std_rad: f32,
    /// Roll and pitch from the static alignment beyond what the accelerometer bias explains
    /// (averaged sensor noise, a vehicle not quite still), world axes [rad] (default 0.005; the
    /// simulator's accelerometer noise averages to about 0.001 rad over a 0.2 s window). The bias's
    /// share is carried as a correlation, see the `init` module.
    pub alignment_tilt_std_rad: f32,
    /// Yaw when it comes from MoCap or the magnetometer [rad] (default 0.1).
    pub yaw_std_rad: f32,
    /// Yaw when nothing measures it (set to 0) [rad] (default 1.0).
    pub yaw_unknown_std_rad: f32,
    /// Accelerometer bias per axis [m/s²] (default 0.05: a calibrated accelerometer's residual; raise
    /// it for an uncalibrated one). At rest it bounds how well a GNSS start knows its tilt (σ_b/g,
    /// 0.3° here), see the `init` module.
    pub accel_bias_std_mps2: f32,
    /// Gyro bias per axis, after alignment removed the mean rate [rad/s] (default 0.001: the
    /// simulator's gyro noise density 3.4e-4 rad/s/√Hz averaged over the 0.2 s window is 7.6e-4).
    pub gyro_bias_std_radps: f32,
}

impl Default for InitialUncertainty {
    fn default() -> Self {
        Self {
            position_std_m: 0.1,
            velocity_std_mps: 0.5,
            tilt_std_rad: 0.05,
            alignment_tilt_std_rad: 0.005,
            yaw_std_rad: 0.1,
            yaw_unknown_std_rad: 1.0,
            accel_bias_std_mps2: 0.05,
            gyro_bias_std_radps: 0.001,
        }
    }
}

/// Floors on the σ an [`Odometry`](crate::types::Odometry) reports, so that an over-confident source
/// cannot make `S` numerically singular.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OdometryNoiseFloor {
    /// Smallest position σ used [m] (default 5e-4).
    pub position_std_m: f32,
    /// Smallest attitude σ used [rad] (default 1e-3).
    pub attitude_std_rad: f32,
    /// Smallest velocity σ used [m/s] (default 5e-3).
    pub velocity_std_mps: f32,
}

impl Default for OdometryNoiseFloor {
    fn default() -> Self {
        Self { position_std_m: 5e-4, attitude_std_rad: 1e-3, velocity_std_mps: 5e-3 }
    }
}

/// Barometer model: `h = p_z + b + n`, with the offset `b` tracked outside the 15-state filter
/// (see the module docs of `baro`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaroConfig {
    /// White noise of one sample [m] (default 0.1).
    pub noise_std_m: f32,
    /// Uncertainty of the tracked offset, added to the measurement variance [m] (default 0.3). The
    /// offset error is slow (it starts as the first sample's noise and follows the sensor's drift),
    /// so treating it as white noise at 50 Hz would make the filter over-confident in height; 0.3 m
    /// keeps the barometer a weak aid next to MoCap or RTK GNSS (SITL: GNSS position NEES block
    /// 5.1 → ≈ 3 with it, measured by `cyb-nees`).
    pub offset_std_m: f32,
    /// Time constant of the offset tracker [s] (default 20 s).
    pub offset_time_const_s: f32,
}

impl Default for BaroConfig {
    fn default() -> Self {
        Self { noise_std_m: 0.1, offset_std_m: 0.3, offset_time_const_s: 20.0 }
    }
}

/// Magnetometer heading model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MagConfig {
    /// The Earth field in the world, ENU [gauss] (default 0.21 G north, 0.43 G down).
    pub field_world_gauss: Vector3<f32>,
    /// 1-σ of the derived heading [rad] (default 0.024: the simulator's 0.005 G per-axis noise over
    /// its 0.21 G horizontal field; no margin for tilt errors, which the Jacobian's tilt columns
    /// carry).
    pub heading_std_rad: f32,
    /// Largest tilt at which a heading is fused [rad] (default 0.35 ≈ 20°; see the `mag` module).
    pub max_tilt_rad: f32,
    /// Smallest horizontal field (measured, levelled) that still defines a heading [gauss] (default 0.05).
    pub min_horizontal_gauss: f32,
    /// Oldest magnetometer sample used for the initial yaw of a GNSS start [s] (default 1.0).
    pub init_max_age_s: f32,
}

impl Default for MagConfig {
    fn default() -> Self {
        Self {
            field_world_gauss: Vector3::new(0.0, 0.21, -0.43),
            heading_std_rad: 0.024,
            max_tilt_rad: 0.35,
            min_horizontal_gauss: 0.05,
            init_max_age_s: 1.0,
        }
    }
}

/// One innovation gate per source.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct GateConfig {
    /// MoCap pose (6 dof, or 3 without attitude).
    pub mocap: Gate,
    /// GNSS position (3 dof) or position and velocity (6 dof).
    pub gnss: Gate,
    /// Barometer altitude (1 dof).
    pub baro: Gate,
    /// Magnetometer heading (1 dof).
    pub mag: Gate,
}

/// When the estimate counts as good enough to fly on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HealthConfig {
    /// Largest `sqrt(tr(P_pp)/3)` that counts as converged [m] (default 0.25).
    pub converged_position_std_m: f32,
    /// Longest time since the last applied position fix [s] (default 0.5).
    pub fix_timeout_s: f32,
}

impl Default for HealthConfig {
    fn default() -> Self {
        Self { converged_position_std_m: 0.25, fix_timeout_s: 0.5 }
    }
}

/// Every ESKF parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EskfConfig {
    /// IMU samples averaged into one predict step (default 1; 0 is treated as 1).
    pub predict_decimation: u32,
    /// Fuse a delayed measurement at its own time through the history (default true). `false` fuses
    /// every measurement on arrival at the current state.
    pub latency_compensation: bool,
    /// Largest accepted IMU sample interval [s] (default 0.05); larger gaps are dt faults.
    pub max_imu_dt_s: f32,
    /// Process noise.
    pub process_noise: ProcessNoise,
    /// Static alignment.
    pub alignment: AlignmentConfig,
    /// Initial `P`.
    pub initial: InitialUncertainty,
    /// Floors on odometry σ.
    pub odometry_floor: OdometryNoiseFloor,
    /// Barometer.
    pub baro: BaroConfig,
    /// Magnetometer.
    pub mag: MagConfig,
    /// Innovation gates.
    pub gates: GateConfig,
    /// Health thresholds.
    pub health: HealthConfig,
}

impl Default for EskfConfig {
    fn default() -> Self {
        Self {
            predict_decimation: 1,
            latency_compensation: true,
            max_imu_dt_s: 0.05,
            process_noise: ProcessNoise::default(),
            alignment: AlignmentConfig::default(),
            initial: InitialUncertainty::default(),
            odometry_floor: OdometryNoiseFloor::default(),
            baro: BaroConfig::default(),
            mag: MagConfig::default(),
            gates: GateConfig::default(),
            health: HealthConfig::default(),
        }
    }
}
