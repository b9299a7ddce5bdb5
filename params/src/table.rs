//! The parameter table: every tunable of the autopilot, declared once.
//!
//! Each entry gives the MAVLink name, the type, the allowed range, the unit, whether the flight stack
//! reads it only when it is built (reboot), the default (an expression over the core's own
//! constructors, `d`, a `CoreDefaults`) and the description. Ranges lie inside what the core's
//! validators accept, so a value in range can only be refused for its combination with another
//! ([`Conflict`](crate::Conflict)). Integer ranges stay within ±2²⁴, exact in `f32`.
//!
//! The order is the index order, and so the order of `PARAM_VALUE` indices: append rather than
//! insert where a ground station may have cached them (stored tables are keyed by name, so any
//! order loads).

use crate::choices::{
    ESTIMATOR_LABELS, FenceAction, GateChoice, GeoGainSet, INNER_LABELS, LinkLossAction, OUTER_LABELS, flag,
    kind_index,
};
use crate::core_defaults::CoreDefaults;
use crate::meta::ParamType::{Bool, Enum, Float, Int};
use crate::meta::{Group, ParamMeta};
use core::f32::consts::PI;
use cyb_core::control::mpc::MAX_HORIZON;
use cyb_core::estimation::eskf::{CHI2_999, Gate};
use cyb_core::variants::{EstimatorKind, InnerKind, OuterKind};

/// The value of an `EKF_GATE_*` parameter for `gate`.
fn gate_choice(gate: Gate) -> f32 {
    GateChoice::of(gate).index() as f32
}

/// The default `EKF_NIS_*` threshold: the configured one, else the χ² 99.9 % quantile of `dof`.
fn nis_threshold(gate: Gate, dof: usize) -> f32 {
    match gate {
        Gate::Nis(t) => t,
        _ => CHI2_999[dof - 1],
    }
}

define_params! {
    defaults from d;

    group Selection {
        CtlOuter = "CTL_OUTER", Enum(&OUTER_LABELS), [0.0, 3.0], "", reboot: false,
            default: kind_index(OuterKind::ALL, d.selection.outer),
            "Outer-loop implementation (index into `OuterKind::ALL`); the stack switches bumplessly, in flight too, and refuses one not compiled into the build.";
        CtlInner = "CTL_INNER", Enum(&INNER_LABELS), [0.0, 1.0], "", reboot: false,
            default: kind_index(InnerKind::ALL, d.selection.inner),
            "Inner-loop implementation (index into `InnerKind::ALL`); switched like CTL_OUTER.";
        CtlEstimator = "CTL_ESTIMATOR", Enum(&ESTIMATOR_LABELS), [0.0, 1.0], "", reboot: true,
            default: kind_index(EstimatorKind::ALL, d.selection.estimator),
            "Estimator implementation (index into `EstimatorKind::ALL`), built at boot; `truth` is the SITL's diagnostic pass-through.";
    }

    group LoopRates {
        LoopOuterHz = "LOOP_OUTER_HZ", Int, [50.0, 1000.0], "Hz", reboot: true,
            default: d.stack.outer_rate_hz,
            "Outer-loop rate of the geometric controller (`StackConfig::outer_rate_hz`); the period is rounded to whole microseconds.";
        LoopMpcHz = "LOOP_MPC_HZ", Int, [10.0, 500.0], "Hz", reboot: true,
            default: d.stack.mpc_rate_hz,
            "Outer-loop rate of MPCTC and the NMPC, one solve per tick (`StackConfig::mpc_rate_hz`); the period is rounded to whole microseconds. The board must finish a solve (MPC_SOLVE_US) within the period.";
        LoopInnerHz = "LOOP_INNER_HZ", Int, [250.0, 4000.0], "Hz", reboot: true,
            default: d.stack.inner_rate_hz,
            "Inner-loop rate (`StackConfig::inner_rate_hz`), also the rate INDI designs its sync filter for (`IndiConfig::sample_rate_hz`).";
    }

    group Indi {
        IndiRateKx = "INDI_RATE_K_X", Float, [1.0, 200.0], "1/s", reboot: false,
            default: d.indi.rate_gain_per_s.x,
            "Rate-error gain about body x: α_cmd = K·(ω_des − ω) + ω̇_ff.";
        IndiRateKy = "INDI_RATE_K_Y", Float, [1.0, 200.0], "1/s", reboot: false,
            default: d.indi.rate_gain_per_s.y,
            "Rate-error gain about body y: α_cmd = K·(ω_des − ω) + ω̇_ff.";
        IndiRateKz = "INDI_RATE_K_Z", Float, [1.0, 200.0], "1/s", reboot: false,
            default: d.indi.rate_gain_per_s.z,
            "Rate-error gain about body z: α_cmd = K·(ω_des − ω) + ω̇_ff.";
        IndiActLead = "INDI_ACT_LEAD", Float, [0.0, 0.1], "s", reboot: false,
            default: d.indi.actuator_lead_s,
            "Lead τ_L in the rate loop (0 = none): α_cmd gets K ⊙ τ_L (ω̇_ff − α_f) added, damping the oscillation the rotors' lag causes.";
        IndiFfScale = "INDI_FF_SCALE", Float, [0.0, 2.0], "", reboot: false,
            default: d.indi.feedforward,
            "Scale of the outer loop's angular-acceleration feed-forward ω̇_ff (1 = as commanded).";
        IndiSyncHz = "INDI_SYNC_HZ", Float, [1.0, 250.0], "Hz", reboot: false,
            default: d.indi.sync_cutoff_hz,
            "Cut-off of the sync filter on gyro, specific force and rotor speeds; must stay below 0.45 × LOOP_INNER_HZ.";
        IndiThrCorr = "INDI_THR_CORR", Float, [0.0, 1.0], "", reboot: false,
            default: d.indi.thrust_correction,
            "Share of the thrust correction from the measured specific force: 1 = fully incremental collective, 0 = the outer loop's thrust passes through.";
        IndiThrCorrMx = "INDI_THR_CORR_MX", Float, [0.0, 2.0], "", reboot: false,
            default: d.indi.max_thrust_correction,
            "Largest thrust correction, as a fraction of the nominal weight m·g.";
        IndiTqIncMax = "INDI_TQ_INC_MAX", Float, [0.01, 20.0], "N·m", reboot: false,
            default: d.indi.max_torque_increment_nm,
            "Largest torque increment J(α_cmd − α_f) per axis: a guard against a corrupted derivative, not a tuning knob.";
        IndiFbStale = "INDI_FB_STALE", Float, [0.001, 1.0], "s", reboot: false,
            default: d.indi.feedback_stale_s,
            "Rotor-speed (eRPM) feedback older than this is stale and the motor model takes over.";
        IndiOverrun = "INDI_OVERRUN", Float, [1.5, 20.0], "", reboot: false,
            default: d.indi.overrun_periods,
            "A step longer than this many nominal periods is an overrun: the filters restart.";
        IndiGroundK = "INDI_GROUND_K", Float, [0.0, 1.0], "", reboot: false,
            default: d.indi.ground_gain,
            "Share of the commanded angular acceleration used while on the floor, which holds the attitude.";
        IndiSpinUp = "INDI_SPIN_UP", Bool, [0.0, 1.0], "", reboot: false,
            default: flag(d.indi.spin_up),
            "Spin-up (G2) yaw term from the rotors' inertia, g2 = I_r/(2 c_T ω τ).";
    }

    group Pid {
        PidRatePx = "PID_RATE_P_X", Float, [0.0, 200.0], "1/s", reboot: false,
            default: d.pid.kp_per_s.x,
            "Proportional rate gain about body x: τ = J (K_p e + K_i ∫e − K_d ω̇_f + ω̇_ff) + ω × Jω.";
        PidRatePy = "PID_RATE_P_Y", Float, [0.0, 200.0], "1/s", reboot: false,
            default: d.pid.kp_per_s.y,
            "Proportional rate gain about body y.";
        PidRatePz = "PID_RATE_P_Z", Float, [0.0, 200.0], "1/s", reboot: false,
            default: d.pid.kp_per_s.z,
            "Proportional rate gain about body z.";
        PidRateIx = "PID_RATE_I_X", Float, [0.0, 500.0], "1/s²", reboot: false,
            default: d.pid.ki_per_s2.x,
            "Integral rate gain about body x.";
        PidRateIy = "PID_RATE_I_Y", Float, [0.0, 500.0], "1/s²", reboot: false,
            default: d.pid.ki_per_s2.y,
            "Integral rate gain about body y.";
        PidRateIz = "PID_RATE_I_Z", Float, [0.0, 500.0], "1/s²", reboot: false,
            default: d.pid.ki_per_s2.z,
            "Integral rate gain about body z.";
        PidRateDx = "PID_RATE_D_X", Float, [0.0, 2.0], "", reboot: false,
            default: d.pid.kd.x,
            "Derivative gain about body x, on the low-passed measured rate (a command step does not kick).";
        PidRateDy = "PID_RATE_D_Y", Float, [0.0, 2.0], "", reboot: false,
            default: d.pid.kd.y,
            "Derivative gain about body y.";
        PidRateDz = "PID_RATE_D_Z", Float, [0.0, 2.0], "", reboot: false,
            default: d.pid.kd.z,
            "Derivative gain about body z.";
        PidILim = "PID_I_LIM", Float, [0.0, 500.0], "rad/s²", reboot: false,
            default: d.pid.integral_limit_radps2,
            "Limit on the integral term, as an angular acceleration, per axis.";
        PidDLpf = "PID_D_LPF", Float, [1.0, 500.0], "Hz", reboot: false,
            default: d.pid.derivative_cutoff_hz,
            "Cut-off of the low-pass on the measured rate that the derivative uses.";
        PidFfScale = "PID_FF_SCALE", Float, [0.0, 2.0], "", reboot: false,
            default: d.pid.feedforward,
            "Scale of the angular-acceleration feed-forward ω̇_ff (1 = as commanded).";
    }

    group Geometric {
        GeoGainSet = "GEO_GAIN_SET", Enum(&GeoGainSet::LABELS), [0.0, 3.0], "", reboot: false,
            default: d.geo_gain_set.index() as f32,
            "Gains the geometric controller flies on, as the outer loop and as the fallback: matched to the inner loop (agile over INDI, standard over PID), standard, agile, or the custom GEO_* values below.";
        GeoKpXy = "GEO_KP_XY", Float, [0.0, 100.0], "1/s²", reboot: false,
            default: d.geo_custom.kp_per_s2.x,
            "Custom set: position gain, world x and y.";
        GeoKpZ = "GEO_KP_Z", Float, [0.0, 100.0], "1/s²", reboot: false,
            default: d.geo_custom.kp_per_s2.z,
            "Custom set: position gain, world z.";
        GeoKvXy = "GEO_KV_XY", Float, [0.0, 50.0], "1/s", reboot: false,
            default: d.geo_custom.kv_per_s.x,
            "Custom set: velocity gain, world x and y.";
        GeoKvZ = "GEO_KV_Z", Float, [0.0, 50.0], "1/s", reboot: false,
            default: d.geo_custom.kv_per_s.z,
            "Custom set: velocity gain, world z.";
        GeoKiXy = "GEO_KI_XY", Float, [0.0, 50.0], "1/s³", reboot: false,
            default: d.geo_custom.ki_per_s3.x,
            "Custom set: integral gain on the position error, world x and y.";
        GeoKiZ = "GEO_KI_Z", Float, [0.0, 50.0], "1/s³", reboot: false,
            default: d.geo_custom.ki_per_s3.z,
            "Custom set: integral gain on the position error, world z.";
        GeoILim = "GEO_I_LIM", Float, [0.0, 20.0], "m/s²", reboot: false,
            default: d.geo_custom.integral_limit_mps2,
            "Custom set: limit on the integral's contribution to the acceleration.";
        GeoKattXy = "GEO_KATT_XY", Float, [0.0, 100.0], "1/s", reboot: false,
            default: d.geo_custom.k_att_per_s.x,
            "Custom set: attitude gain, body x and y.";
        GeoKattZ = "GEO_KATT_Z", Float, [0.0, 100.0], "1/s", reboot: false,
            default: d.geo_custom.k_att_per_s.z,
            "Custom set: attitude gain, body z (yaw).";
        GeoTiltMax = "GEO_TILT_MAX", Float, [0.1, PI], "rad", reboot: false,
            default: d.geo_custom.max_tilt_rad,
            "Custom set: largest commanded tilt; π allows inverted flight.";
        GeoDragComp = "GEO_DRAG_COMP", Float, [0.0, 2.0], "", reboot: false,
            default: d.geo_custom.drag_compensation,
            "Custom set: scale of the rotor and body drag feed-forward (1 = the vehicle model, 0 = off).";
        GeoThrLagComp = "GEO_THR_LAG_COMP", Float, [0.0, 2.0], "", reboot: false,
            default: d.geo_custom.thrust_lag_compensation,
            "Custom set: scale c of the collective's motor-lag lead, T_cmd ≈ T_ff(t + c τ_m) (1 = the motor time constant, 0 = off).";
    }

    group Mpc {
        MpcWContour = "MPC_W_CONTOUR", Float, [0.0, 10000.0], "1/m²", reboot: false,
            default: d.stack.mpc.weights.contour,
            "Weight w_c of the squared position error across the path (MPCTC: the part normal to the reference velocity; below 0.1 m/s, and in the NMPC's quadratic cost always, the whole position error in every direction). Raising it pulls the vehicle onto the path harder: smaller tracking error, but sharper thrust and rate commands and more input saturation.";
        MpcWLag = "MPC_W_LAG", Float, [0.0, 10000.0], "1/m²", reboot: false,
            default: d.stack.mpc.weights.lag,
            "Weight w_l of the squared position error along the path (MPCTC only; the NMPC ignores it). Raising it keeps the vehicle level with the reference point; lowering it lets the vehicle fall behind or run ahead along the path to stay on it across.";
        MpcWVel = "MPC_W_VEL", Float, [0.0, 1000.0], "s²/m²", reboot: false,
            default: d.stack.mpc.weights.velocity,
            "Weight w_v of the squared velocity error against the reference, ‖v − v_r‖². Raising it damps the motion and follows the reference's speed more closely, at the price of position error when the two disagree.";
        MpcWTilt = "MPC_W_TILT", Float, [0.0, 1000.0], "", reboot: false,
            default: d.stack.mpc.weights.tilt,
            "Weight w_tilt of the squared roll/pitch part of the attitude error against the flat-output attitude (the error quaternion's vector part, about half the angle in rad). Raising it keeps the tilt close to the feed-forward's: smoother attitude, less authority left to correct position.";
        MpcWYaw = "MPC_W_YAW", Float, [0.0, 1000.0], "", reboot: false,
            default: d.stack.mpc.weights.yaw,
            "Weight w_yaw of the squared yaw part of the attitude error (about half the heading error in rad). Raising it holds the reference heading more tightly.";
        MpcWThrust = "MPC_W_THRUST", Float, [0.0, 100.0], "1/N²", reboot: false,
            default: d.stack.mpc.weights.thrust,
            "Weight w_T of the squared collective-thrust deviation from the flatness feed-forward. Raising it makes the collective stick to the feed-forward: smoother thrust, slower correction of height and path errors.";
        MpcWRateXy = "MPC_W_RATE_XY", Float, [0.0, 100.0], "s²/rad²", reboot: false,
            default: d.stack.mpc.weights.rate.x,
            "Weight w_ω of the squared roll- and pitch-rate deviation from the feed-forward body rates (body x and y). Raising it smooths the attitude commands and slows the tilt response.";
        MpcWRateZ = "MPC_W_RATE_Z", Float, [0.0, 100.0], "s²/rad²", reboot: false,
            default: d.stack.mpc.weights.rate.z,
            "Weight w_ω of the squared yaw-rate deviation from the feed-forward (body z). Raising it smooths and slows heading corrections.";
        MpcWTerminal = "MPC_W_TERMINAL", Float, [0.0, 100.0], "", reboot: false,
            default: d.stack.mpc.weights.terminal_scale,
            "Scale s_N of the terminal cost: the state part of the stage cost (position, velocity, attitude) at the last stage, times this. Raising it makes each plan end on the reference, which steadies a short horizon; too high and the plans turn abrupt.";
        MpcWBound = "MPC_W_BOUND", Float, [0.0, 1000000.0], "", reboot: false,
            default: d.stack.mpc.bound_penalty,
            "Weight of the cubic penalty on inputs (collective thrust, body rates) that come closer to their bounds than MPC_BOUND_MARGIN of their range. Raising it keeps plans further from saturation, so the clamp rarely cuts a command, at the price of tracking near the limits; 0 leaves only the clamp.";
        MpcThrFrac = "MPC_THR_FRAC", Float, [0.2, 1.0], "", reboot: false,
            default: d.stack.mpc.thrust_fraction,
            "Upper bound of the MPCs' collective thrust, as a fraction of the vehicle's full collective thrust (the lower bound is the rotors' idle thrust). Lowering it keeps headroom for the inner loop's attitude control at the price of climb and turn authority.";
        MpcRateFrac = "MPC_RATE_FRAC", Float, [0.1, 1.0], "", reboot: false,
            default: d.stack.mpc.rate_fraction,
            "Bound of the MPCs' body-rate commands, as a fraction of the vehicle's body-rate limits on each axis. Lowering it gives gentler attitude motion.";
        MpcBoundMargin = "MPC_BOUND_MARGIN", Float, [0.0, 0.45], "", reboot: false,
            default: d.stack.mpc.penalty_margin,
            "Where the cubic bound penalty starts, as a fraction of each input's range inside its bounds (the forward sweep clamps at the bounds themselves). A wider margin bends plans away from saturation earlier.";
        MpcHorizon = "MPC_HORIZON", Int, [1.0, MAX_HORIZON as f32], "stages", reboot: false,
            default: d.stack.mpc.horizon as f32,
            "Prediction horizon, in stages of the MPCs' fixed stage length (`MPC_DT_S`, 50 ms): 20 looks 1 s ahead. A longer horizon anticipates corners and braking earlier; each solve costs time in proportion to it.";
        MpcIter = "MPC_ITER", Int, [1.0, 10.0], "", reboot: false,
            default: f32::from(d.stack.mpc.iterations),
            "Gauss–Newton iterations per solve, warm-started from the previous plan (1 = real-time iteration). More iterations bring each plan closer to the optimum; each one costs about a full solve's time (see MPC_SOLVE_US).";
        MpcReg = "MPC_REG", Float, [0.0, 1.0], "", reboot: false,
            default: d.stack.mpc.regularization,
            "Initial Levenberg–Marquardt regularisation added to the input Hessian in the backward sweep (grown ×10 on a failed factorisation). Raising it makes steps shorter and more cautious, so the plan converges more slowly; the default is numerical insurance only.";
        MpcDrag = "MPC_DRAG", Bool, [0.0, 1.0], "", reboot: false,
            default: flag(d.stack.mpc.drag),
            "Predict with the vehicle model's rotor and body drag; off predicts without it, which leaves the drag to feedback (larger lag at speed).";
        MpcFailLimit = "MPC_FAIL_LIMIT", Int, [1.0, 100.0], "", reboot: false,
            default: f32::from(d.stack.mpc.failure_limit),
            "Consecutive failed solves after which the MPC gives up and the geometric fallback flies, until the MPC is selected again (CTL_OUTER switched away and back) or the vehicle re-arms. Higher rides out more bad solves on the last usable plan.";
        MpcSolveUs = "MPC_SOLVE_US", Int, [0.0, 50000.0], "µs", reboot: false,
            default: d.stack.mpc.solve_delay_us as f32,
            "Time one solve takes on the board: the MPC plans from the state predicted this far ahead with the command in force, and the SITL holds each command back by it. Reported as CYB_CONTROLLER_STATUS.solve_time_us. Set it to the measured solve time; 0 assumes an instant solve.";
        MpcThrLagComp = "MPC_THR_LAG_COMP", Float, [0.0, 2.0], "", reboot: false,
            default: d.stack.mpc.thrust_lag_compensation,
            "Scale c of the collective's motor-lag lead: the command leads the plan's thrust by c τ_m along its slope (1 = the motor time constant, 0 = off), as GEO_THR_LAG_COMP does for the geometric controller.";
    }

    group Allocation {
        AllocWThrust = "ALLOC_W_THRUST", Float, [0.01, 1000.0], "", reboot: false,
            default: d.wls.thrust_weight,
            "Weight w_T of the collective-thrust residual, per full thrust reach n·T_max.";
        AllocWRoll = "ALLOC_W_ROLL", Float, [0.01, 1000.0], "", reboot: false,
            default: d.wls.roll_weight,
            "Weight w_x of the roll-torque residual, per full roll reach.";
        AllocWPitch = "ALLOC_W_PITCH", Float, [0.01, 1000.0], "", reboot: false,
            default: d.wls.pitch_weight,
            "Weight w_y of the pitch-torque residual, per full pitch reach.";
        AllocWYaw = "ALLOC_W_YAW", Float, [0.01, 1000.0], "", reboot: false,
            default: d.wls.yaw_weight,
            "Weight w_z of the yaw-torque residual, per full yaw reach; lower than roll and pitch so yaw gives way first under saturation.";
        AllocEps = "ALLOC_EPS", Float, [1e-6, 1.0], "", reboot: false,
            default: d.wls.regularisation,
            "Weight ε of the rotor-preference term: makes the problem strictly convex, at the price of a small bias.";
        AllocIterMax = "ALLOC_ITER_MAX", Int, [1.0, 64.0], "", reboot: false,
            default: f32::from(d.wls.max_iterations),
            "Active-set iterations allowed per tick (the worst-case cost is this many least-squares solves).";
    }

    group Eskf {
        EkfGyrNoise = "EKF_GYR_NOISE", Float, [1e-6, 0.1], "rad/s/√Hz", reboot: true,
            default: d.eskf.process_noise.gyro_noise_density_radps_rthz,
            "Gyro white-noise density σ_g: Q_θθ = σ_g² Δt I.";
        EkfGyrBNoise = "EKF_GYR_B_NOISE", Float, [1e-7, 0.01], "rad/s²/√Hz", reboot: true,
            default: d.eskf.process_noise.gyro_bias_walk_radps2_rthz,
            "Gyro bias random-walk density σ_bg: Q_bg = σ_bg² Δt I.";
        EkfAccNoise = "EKF_ACC_NOISE", Float, [1e-5, 1.0], "m/s²/√Hz", reboot: true,
            default: d.eskf.process_noise.accel_noise_density_mps2_rthz,
            "Accelerometer white-noise density σ_a: Q_vv = σ_a² Δt I.";
        EkfAccBNoise = "EKF_ACC_B_NOISE", Float, [1e-6, 1.0], "m/s³/√Hz", reboot: true,
            default: d.eskf.process_noise.accel_bias_walk_mps3_rthz,
            "Accelerometer bias random-walk density σ_ba: Q_ba = σ_ba² Δt I.";
        EkfQInflate = "EKF_Q_INFLATE", Float, [1.0, 10.0], "", reboot: true,
            default: d.eskf.process_noise.inflation,
            "Factor on every variance of Q (≥ 1 makes the filter humbler).";
        EkfPredDecim = "EKF_PRED_DECIM", Int, [1.0, 10.0], "", reboot: true,
            default: d.eskf.predict_decimation as f32,
            "IMU samples averaged into one predict step.";
        EkfLatComp = "EKF_LAT_COMP", Bool, [0.0, 1.0], "", reboot: true,
            default: flag(d.eskf.latency_compensation),
            "Fuse a delayed measurement at its own time through the history; off fuses every measurement on arrival.";
        EkfImuDtMax = "EKF_IMU_DT_MAX", Float, [0.002, 1.0], "s", reboot: true,
            default: d.eskf.max_imu_dt_s,
            "Largest accepted IMU sample interval; larger gaps are dt faults.";
        EkfAlignWin = "EKF_ALIGN_WIN", Float, [0.05, 5.0], "s", reboot: true,
            default: d.eskf.alignment.window_s,
            "Length of one averaging window of the static alignment (roll, pitch and gyro bias from the first IMU samples).";
        EkfGateMocap = "EKF_GATE_MOCAP", Enum(&GateChoice::LABELS), [0.0, 3.0], "", reboot: true,
            default: gate_choice(d.eskf.gates.mocap),
            "Innovation gate of MoCap poses (6 dof, 3 without attitude).";
        EkfNisMocap = "EKF_NIS_MOCAP", Float, [1.0, 1000.0], "", reboot: true,
            default: nis_threshold(d.eskf.gates.mocap, 6),
            "NIS threshold of MoCap poses when EKF_GATE_MOCAP = nis.";
        EkfGateGnss = "EKF_GATE_GNSS", Enum(&GateChoice::LABELS), [0.0, 3.0], "", reboot: true,
            default: gate_choice(d.eskf.gates.gnss),
            "Innovation gate of GNSS fixes (3 dof, 6 with velocity).";
        EkfNisGnss = "EKF_NIS_GNSS", Float, [1.0, 1000.0], "", reboot: true,
            default: nis_threshold(d.eskf.gates.gnss, 6),
            "NIS threshold of GNSS fixes when EKF_GATE_GNSS = nis.";
        EkfGateBaro = "EKF_GATE_BARO", Enum(&GateChoice::LABELS), [0.0, 3.0], "", reboot: true,
            default: gate_choice(d.eskf.gates.baro),
            "Innovation gate of barometer altitudes (1 dof).";
        EkfNisBaro = "EKF_NIS_BARO", Float, [1.0, 1000.0], "", reboot: true,
            default: nis_threshold(d.eskf.gates.baro, 1),
            "NIS threshold of barometer altitudes when EKF_GATE_BARO = nis.";
        EkfGateMag = "EKF_GATE_MAG", Enum(&GateChoice::LABELS), [0.0, 3.0], "", reboot: true,
            default: gate_choice(d.eskf.gates.mag),
            "Innovation gate of magnetometer headings (1 dof).";
        EkfNisMag = "EKF_NIS_MAG", Float, [1.0, 1000.0], "", reboot: true,
            default: nis_threshold(d.eskf.gates.mag, 1),
            "NIS threshold of magnetometer headings when EKF_GATE_MAG = nis.";
        EkfBaroNoise = "EKF_BARO_NOISE", Float, [0.001, 10.0], "m", reboot: true,
            default: d.eskf.baro.noise_std_m,
            "White noise of one barometer sample (1 σ).";
        EkfBaroOffStd = "EKF_BARO_OFF_STD", Float, [0.0, 10.0], "m", reboot: true,
            default: d.eskf.baro.offset_std_m,
            "Uncertainty of the tracked barometer offset, added to its measurement variance.";
        EkfBaroOffTau = "EKF_BARO_OFF_TAU", Float, [0.1, 1000.0], "s", reboot: true,
            default: d.eskf.baro.offset_time_const_s,
            "Time constant of the barometer offset tracker.";
        EkfMagHdgStd = "EKF_MAG_HDG_STD", Float, [0.001, 1.0], "rad", reboot: true,
            default: d.eskf.mag.heading_std_rad,
            "1 σ of the heading derived from the magnetometer.";
        EkfMagTiltMax = "EKF_MAG_TILT_MAX", Float, [0.0, 1.5], "rad", reboot: true,
            default: d.eskf.mag.max_tilt_rad,
            "Largest tilt at which a magnetometer heading is fused.";
        EkfOdoPosMin = "EKF_ODO_POS_MIN", Float, [1e-5, 1.0], "m", reboot: true,
            default: d.eskf.odometry_floor.position_std_m,
            "Smallest position σ used for an odometry fix (an over-confident source cannot make S singular).";
        EkfOdoAttMin = "EKF_ODO_ATT_MIN", Float, [1e-5, 1.0], "rad", reboot: true,
            default: d.eskf.odometry_floor.attitude_std_rad,
            "Smallest attitude σ used for an odometry fix.";
        EkfOdoVelMin = "EKF_ODO_VEL_MIN", Float, [1e-5, 1.0], "m/s", reboot: true,
            default: d.eskf.odometry_floor.velocity_std_mps,
            "Smallest velocity σ used for an odometry fix.";
        EkfHltPosStd = "EKF_HLT_POS_STD", Float, [0.01, 10.0], "m", reboot: true,
            default: d.eskf.health.converged_position_std_m,
            "Largest position σ, sqrt(tr(P_pp)/3), that counts as converged (healthy enough to arm).";
        EkfFixTimeout = "EKF_FIX_TIMEOUT", Float, [0.05, 10.0], "s", reboot: true,
            default: d.eskf.health.fix_timeout_s,
            "Longest time since the last applied position fix that still counts as healthy.";
    }

    group Failsafe {
        FsEstTimeout = "FS_EST_TIMEOUT", Float, [0.005, 1.0], "s", reboot: false,
            default: d.stack.estimate_timeout_s,
            "Oldest estimate the controllers may fly on; past it, while armed, the stack stops the motors.";
        FsLinkTimeout = "FS_LINK_TIMEOUT", Float, [0.5, 60.0], "s", reboot: false,
            default: 5.0,
            "Ground-station silence (no HEARTBEAT) after which the link counts as lost, once a ground station was heard.";
        FsLinkAction = "FS_LINK_ACTION", Enum(&LinkLossAction::LABELS), [0.0, 2.0], "", reboot: false,
            default: LinkLossAction::Land.index() as f32,
            "What to do once the ground link is lost in flight; then disarmed on touchdown.";
        FsPosTimeout = "FS_POS_TIMEOUT", Float, [0.05, 10.0], "s", reboot: false,
            default: d.stack.failsafe.position_timeout_s,
            "Age of the last fused position fix at which the position source counts as lost: the vehicle lands on the dead-reckoned estimate.";
        FsEkfRejTime = "FS_EKF_REJ_TIME", Float, [0.05, 30.0], "s", reboot: false,
            default: d.stack.failsafe.reject_timeout_s,
            "How long every position fix may be refused by the innovation gate (the estimate and its source disagree) before the vehicle lands.";
        FsEkfPosStd = "FS_EKF_POS_STD", Float, [0.1, 100.0], "m", reboot: false,
            default: d.stack.failsafe.diverged_std_m,
            "Position σ past which the estimate counts as diverged: the vehicle descends level on attitude and vertical speed alone.";
        FsOuterFaults = "FS_OUTER_FAULTS", Int, [0.0, 10000.0], "steps", reboot: false,
            default: d.stack.failsafe.outer_fault_limit as f32,
            "Failed outer-loop steps in a row after which the geometric controller takes over and the vehicle lands (0 = never).";
        FsEscTimeout = "FS_ESC_TIMEOUT", Float, [0.01, 5.0], "s", reboot: false,
            default: d.stack.failsafe.esc_timeout_s,
            "Rotor-speed feedback silence after which the ESC telemetry counts as lost, once some was received: PID takes over from INDI and the vehicle lands.";
        FsBatCellV = "FS_BAT_CELL_V", Float, [0.0, 4.2], "V", reboot: false,
            default: d.stack.failsafe.battery_low_cell_v,
            "Loaded cell voltage under which the battery is low: the vehicle lands (0 = not checked).";
        FsBatPct = "FS_BAT_PCT", Float, [0.0, 90.0], "%", reboot: false,
            default: d.stack.failsafe.battery_low_fraction * 100.0,
            "Remaining charge under which the battery is low: the vehicle lands (0 = not checked).";
        FsBatTime = "FS_BAT_TIME", Float, [0.0, 30.0], "s", reboot: false,
            default: d.stack.failsafe.battery_low_time_s,
            "How long a battery reading must stay low before it counts (a sag under a burst of thrust is not a low battery).";
        FsFlipTilt = "FS_FLIP_TILT", Float, [30.0, 180.0], "deg", reboot: false,
            default: d.stack.failsafe.flip_tilt_rad.to_degrees(),
            "Tilt past which the vehicle counts as flipped outside a trajectory (takeoff, hold, land): it disarms.";
        FsFlipTime = "FS_FLIP_TIME", Float, [0.02, 5.0], "s", reboot: false,
            default: d.stack.failsafe.flip_time_s,
            "How long the tilt must last to count as a flip.";
        FsCrashAcc = "FS_CRASH_ACC", Float, [20.0, 2000.0], "m/s^2", reboot: false,
            default: d.stack.failsafe.crash_accel_mps2,
            "Measured specific force that counts as an impact: the vehicle disarms.";
        FsCrashSpd = "FS_CRASH_SPD", Float, [0.5, 20.0], "m/s", reboot: false,
            default: d.stack.failsafe.crash_min_speed_mps,
            "Slowest estimated speed at which an impact counts as a crash (a touchdown's contact is slower, and can be as sharp).";
        FsImuStuck = "FS_IMU_STUCK", Float, [0.005, 5.0], "s", reboot: false,
            default: d.stack.failsafe.imu_stuck_s,
            "How long the IMU may repeat one sample bit for bit before it counts as stuck: the vehicle disarms (nothing is left to fly on).";
        FsDescentSpd = "FS_DESCENT_SPD", Float, [0.2, 3.0], "m/s", reboot: false,
            default: d.stack.failsafe.descent_speed_mps,
            "Descent speed of the failsafe descent on attitude alone.";
        ComArmTilt = "COM_ARM_TILT", Float, [1.0, 60.0], "deg", reboot: false,
            default: d.stack.supervisor.arm_max_tilt_rad.to_degrees(),
            "Largest tilt at which the vehicle may arm (pre-arm check).";
    }

    group Geofence {
        GfAction = "GF_ACTION", Enum(&FenceAction::LABELS), [0.0, 3.0], "", reboot: false,
            default: FenceAction::Land.index() as f32,
            "What to do when the estimate leaves the fence box or rises above its ceiling.";
        GfEastMin = "GF_EAST_MIN", Float, [-100000.0, 0.0], "m", reboot: false,
            default: d.stack.failsafe.fence.east_m.0,
            "West face of the fence: smallest allowed east coordinate of the local frame.";
        GfEastMax = "GF_EAST_MAX", Float, [0.0, 100000.0], "m", reboot: false,
            default: d.stack.failsafe.fence.east_m.1,
            "East face of the fence: largest allowed east coordinate of the local frame.";
        GfNorthMin = "GF_NORTH_MIN", Float, [-100000.0, 0.0], "m", reboot: false,
            default: d.stack.failsafe.fence.north_m.0,
            "South face of the fence: smallest allowed north coordinate of the local frame.";
        GfNorthMax = "GF_NORTH_MAX", Float, [0.0, 100000.0], "m", reboot: false,
            default: d.stack.failsafe.fence.north_m.1,
            "North face of the fence: largest allowed north coordinate of the local frame.";
        GfAltMax = "GF_ALT_MAX", Float, [0.5, 10000.0], "m", reboot: false,
            default: d.stack.failsafe.fence.ceiling_m,
            "Ceiling of the fence, above the local frame's floor.";
    }

    group Supervisor {
        LndSpeedMax = "LND_SPEED_MAX", Float, [0.01, 2.0], "m/s", reboot: false,
            default: d.stack.supervisor.landed_speed_mps,
            "Largest estimated speed that still counts as landed.";
        LndAltMax = "LND_ALT_MAX", Float, [0.01, 1.0], "m", reboot: false,
            default: d.stack.supervisor.landed_altitude_m,
            "Largest height above the plan's final point that still counts as landed.";
        LndHoldTime = "LND_HOLD_TIME", Float, [0.0, 5.0], "s", reboot: false,
            default: d.stack.supervisor.landed_hold_s,
            "How long the landed condition must hold before the motors stop.";
        LndSpoolHgt = "LND_SPOOL_HGT", Float, [0.0, 0.5], "m", reboot: false,
            default: d.stack.supervisor.spool_down_height_m,
            "Once the plan has ended on the ground, within this height of its final point the rotors spool down to idle while landing is confirmed.";
        ComDisarmIdle = "COM_DISARM_IDLE", Float, [0.5, 600.0], "s", reboot: false,
            default: d.stack.supervisor.idle_disarm_s,
            "Armed on the ground with nothing to do (Idle) for this long, the vehicle disarms.";
    }

    group Mission {
        MisTakeoffAlt = "MIS_TAKEOFF_ALT", Float, [0.2, 10.0], "m", reboot: false,
            default: d.stack.supervisor.takeoff_height_m,
            "Height a takeoff climbs to, above the point it starts from (unless the command gives one).";
        MisTakeoffSpd = "MIS_TAKEOFF_SPD", Float, [0.1, 3.0], "m/s", reboot: false,
            default: d.stack.supervisor.takeoff_speed_mps,
            "Peak climb speed of a takeoff.";
        MisLandSpd = "MIS_LAND_SPD", Float, [0.1, 2.0], "m/s", reboot: false,
            default: d.stack.supervisor.land_speed_mps,
            "Peak descent speed of a landing.";
        MisTransferSpd = "MIS_TRANSFER_SPD", Float, [0.1, 5.0], "m/s", reboot: false,
            default: d.stack.supervisor.transfer_speed_mps,
            "Peak speed of the transfer from a hold to a trajectory's start.";
        MisStartTol = "MIS_START_TOL", Float, [0.01, 5.0], "m", reboot: false,
            default: d.stack.supervisor.start_tolerance_m,
            "A trajectory started on the ground must begin within this distance of the vehicle.";
        TrjThrustFrac = "TRJ_THRUST_FRAC", Float, [0.3, 1.0], "", reboot: false,
            default: d.feasibility.thrust_fraction,
            "An uploaded trajectory may ask at most this fraction of the rotors' maximum collective thrust.";
        TrjMaxTilt = "TRJ_MAX_TILT", Float, [10.0, 180.0], "deg", reboot: false,
            default: d.feasibility.max_tilt_rad.to_degrees(),
            "An uploaded trajectory may tilt at most this far (180 = no limit).";
        TrjRateFrac = "TRJ_RATE_FRAC", Float, [0.5, 5.0], "", reboot: false,
            default: d.feasibility.rate_fraction,
            "An uploaded trajectory's body rates may reach this multiple of the vehicle's limits (the controllers clamp to the limits).";
    }

    group Battery {
        BatCapacityMah = "BAT_CAPACITY_MAH", Float, [50.0, 100000.0], "mAh", reboot: false,
            default: d.stack.battery.capacity_mah,
            "Capacity of the pack. The remaining charge (SYS_STATUS, BATTERY_STATUS, the FS_BAT_PCT failsafe) is the smaller of 1 − consumed/capacity, counted by the battery monitor since power-on, and the charge a LiPo cell's curve gives for the loaded cell voltage.";
        BatCells = "BAT_CELLS", Int, [1.0, 14.0], "", reboot: false,
            default: d.stack.battery.cells,
            "Cells in series: the cell voltage the gauge and the FS_BAT_CELL_V failsafe read is the pack voltage over them.";
    }
}
