//! Typed getters on [`ParamSnapshot`] that build the core's configuration structs. Fields the table
//! does not hold keep the core's default; a getter whose core type has a validator returns its error.

use crate::choices::{FenceAction, GateChoice, GeoGainSet, LinkLossAction};
use crate::consistency::Conflict;
use crate::snapshot::ParamSnapshot;
use crate::table::ParamId as P;
use cyb_core::allocation::{WlsConfig, WlsConfigError};
use cyb_core::control::inner::indi::IndiConfigError;
use cyb_core::control::inner::{IndiConfig, PidGains};
use cyb_core::control::mpc::TrackingWeights;
use cyb_core::control::outer::{GeometricGains, MpcTuning};
use cyb_core::estimation::EskfConfig;
use cyb_core::estimation::eskf::{
    AlignmentConfig, BaroConfig, GateConfig, HealthConfig, MagConfig, OdometryNoiseFloor, ProcessNoise,
};
use cyb_core::scheduler::{Selection, StackConfig};
use cyb_core::sensors::BatteryPack;
use cyb_core::supervisor::failsafe::GeofenceBox;
use cyb_core::supervisor::{FailsafeConfig, SupervisorConfig};
use cyb_core::trajectory::feasibility::FeasibilityLimits;
use cyb_core::variants::{EstimatorKind, InnerKind, OuterKind};
use nalgebra::Vector3;

impl ParamSnapshot {
    /// Three per-axis parameters as a vector.
    fn vector(&self, x: P, y: P, z: P) -> Vector3<f32> {
        Vector3::new(self.get(x), self.get(y), self.get(z))
    }

    /// An `xy` and a `z` parameter as the vector `(xy, xy, z)`.
    fn vector_xy_z(&self, xy: P, z: P) -> Vector3<f32> {
        Vector3::new(self.get(xy), self.get(xy), self.get(z))
    }

    /// The entry of `all` an enum parameter selects (`fallback` is unreachable for table values).
    fn choice<T: Copy>(&self, id: P, all: &[T], fallback: T) -> T {
        all.get(self.get_i32(id) as usize).copied().unwrap_or(fallback)
    }

    /// The INDI configuration (`INDI_*`, with `sample_rate_hz` = `LOOP_INNER_HZ`), validated.
    pub fn indi_config(&self) -> Result<IndiConfig, IndiConfigError> {
        let config = IndiConfig {
            rate_gain_per_s: self.vector(P::IndiRateKx, P::IndiRateKy, P::IndiRateKz),
            actuator_lead_s: self.get(P::IndiActLead),
            feedforward: self.get(P::IndiFfScale),
            sync_cutoff_hz: self.get(P::IndiSyncHz),
            sample_rate_hz: self.get(P::LoopInnerHz),
            thrust_correction: self.get(P::IndiThrCorr),
            max_thrust_correction: self.get(P::IndiThrCorrMx),
            max_torque_increment_nm: self.get(P::IndiTqIncMax),
            feedback_stale_s: self.get(P::IndiFbStale),
            overrun_periods: self.get(P::IndiOverrun),
            ground_gain: self.get(P::IndiGroundK),
            spin_up: self.get_bool(P::IndiSpinUp),
        };
        config.validate().map(|()| config)
    }

    /// The PID rate gains (`PID_*`).
    pub fn pid_gains(&self) -> PidGains {
        PidGains {
            kp_per_s: self.vector(P::PidRatePx, P::PidRatePy, P::PidRatePz),
            ki_per_s2: self.vector(P::PidRateIx, P::PidRateIy, P::PidRateIz),
            kd: self.vector(P::PidRateDx, P::PidRateDy, P::PidRateDz),
            integral_limit_radps2: self.get(P::PidILim),
            derivative_cutoff_hz: self.get(P::PidDLpf),
            feedforward: self.get(P::PidFfScale),
        }
    }

    /// Which geometric gain set `GEO_GAIN_SET` selects.
    pub fn geo_gain_set(&self) -> GeoGainSet {
        self.choice(P::GeoGainSet, &GeoGainSet::ALL, GeoGainSet::Matched)
    }

    /// The custom geometric gains (`GEO_*` except `GEO_GAIN_SET`), whatever the set selected.
    pub fn custom_geometric_gains(&self) -> GeometricGains {
        GeometricGains {
            kp_per_s2: self.vector_xy_z(P::GeoKpXy, P::GeoKpZ),
            kv_per_s: self.vector_xy_z(P::GeoKvXy, P::GeoKvZ),
            ki_per_s3: self.vector_xy_z(P::GeoKiXy, P::GeoKiZ),
            integral_limit_mps2: self.get(P::GeoILim),
            k_att_per_s: self.vector_xy_z(P::GeoKattXy, P::GeoKattZ),
            max_tilt_rad: self.get(P::GeoTiltMax),
            drag_compensation: self.get(P::GeoDragComp),
            thrust_lag_compensation: self.get(P::GeoThrLagComp),
        }
    }

    /// The set `GEO_GAIN_SET` configures, `None` when it is matched to the inner loop (what
    /// `StackConfig::geometric_gains` holds).
    pub fn configured_geometric_gains(&self) -> Option<GeometricGains> {
        match self.geo_gain_set() {
            GeoGainSet::Matched => None,
            GeoGainSet::Standard => Some(GeometricGains::default()),
            GeoGainSet::Agile => Some(GeometricGains::agile()),
            GeoGainSet::Custom => Some(self.custom_geometric_gains()),
        }
    }

    /// The geometric gains a stack with `inner` flies on.
    pub fn geometric_gains(&self, inner: InnerKind) -> GeometricGains {
        self.configured_geometric_gains().unwrap_or_else(|| GeometricGains::matched_to(inner))
    }

    /// The MPC cost weights (`MPC_W_*` except `MPC_W_BOUND`); `MPC_W_RATE_XY` sets both the roll- and
    /// the pitch-rate weight. A field the table does not hold keeps its default.
    // Field by field, as in `supervisor_config`: the MPC's tuning still grows.
    #[allow(clippy::field_reassign_with_default)]
    pub fn mpc_weights(&self) -> TrackingWeights {
        let mut w = TrackingWeights::default();
        w.contour = self.get(P::MpcWContour);
        w.lag = self.get(P::MpcWLag);
        w.velocity = self.get(P::MpcWVel);
        w.tilt = self.get(P::MpcWTilt);
        w.yaw = self.get(P::MpcWYaw);
        w.thrust = self.get(P::MpcWThrust);
        w.rate = self.vector_xy_z(P::MpcWRateXy, P::MpcWRateZ);
        w.terminal_scale = self.get(P::MpcWTerminal);
        w
    }

    /// The tuning of both MPC outer loops (`MPC_*`); a field the table does not hold keeps its
    /// value in `MpcTuning::default()`. Every value in range is one the MPCs accept.
    #[allow(clippy::field_reassign_with_default)]
    pub fn mpc_tuning(&self) -> MpcTuning {
        let mut t = MpcTuning::default();
        t.weights = self.mpc_weights();
        t.horizon = self.get_i32(P::MpcHorizon) as usize;
        t.iterations = self.get_i32(P::MpcIter) as u8;
        t.regularization = self.get(P::MpcReg);
        t.bound_penalty = self.get(P::MpcWBound);
        t.drag = self.get_bool(P::MpcDrag);
        t.failure_limit = self.get_i32(P::MpcFailLimit) as u8;
        t.solve_delay_us = self.get_i32(P::MpcSolveUs) as u32;
        t.thrust_lag_compensation = self.get(P::MpcThrLagComp);
        t.thrust_fraction = self.get(P::MpcThrFrac);
        t.rate_fraction = self.get(P::MpcRateFrac);
        t.penalty_margin = self.get(P::MpcBoundMargin);
        t
    }

    /// The ESKF configuration: the table's fields (`EKF_*`), the rest `EskfConfig::default()`.
    pub fn eskf_config(&self) -> EskfConfig {
        let base = EskfConfig::default();
        let gate = |choice: P, nis: P| {
            self.choice(choice, &GateChoice::ALL, GateChoice::Chi2q999).to_gate(self.get(nis))
        };
        EskfConfig {
            predict_decimation: self.get_i32(P::EkfPredDecim) as u32,
            latency_compensation: self.get_bool(P::EkfLatComp),
            max_imu_dt_s: self.get(P::EkfImuDtMax),
            process_noise: ProcessNoise {
                gyro_noise_density_radps_rthz: self.get(P::EkfGyrNoise),
                gyro_bias_walk_radps2_rthz: self.get(P::EkfGyrBNoise),
                accel_noise_density_mps2_rthz: self.get(P::EkfAccNoise),
                accel_bias_walk_mps3_rthz: self.get(P::EkfAccBNoise),
                inflation: self.get(P::EkfQInflate),
            },
            alignment: AlignmentConfig { window_s: self.get(P::EkfAlignWin), ..base.alignment },
            odometry_floor: OdometryNoiseFloor {
                position_std_m: self.get(P::EkfOdoPosMin),
                attitude_std_rad: self.get(P::EkfOdoAttMin),
                velocity_std_mps: self.get(P::EkfOdoVelMin),
            },
            baro: BaroConfig {
                noise_std_m: self.get(P::EkfBaroNoise),
                offset_std_m: self.get(P::EkfBaroOffStd),
                offset_time_const_s: self.get(P::EkfBaroOffTau),
            },
            mag: MagConfig {
                heading_std_rad: self.get(P::EkfMagHdgStd),
                max_tilt_rad: self.get(P::EkfMagTiltMax),
                ..base.mag
            },
            gates: GateConfig {
                mocap: gate(P::EkfGateMocap, P::EkfNisMocap),
                gnss: gate(P::EkfGateGnss, P::EkfNisGnss),
                baro: gate(P::EkfGateBaro, P::EkfNisBaro),
                mag: gate(P::EkfGateMag, P::EkfNisMag),
            },
            health: HealthConfig {
                converged_position_std_m: self.get(P::EkfHltPosStd),
                fix_timeout_s: self.get(P::EkfFixTimeout),
            },
            ..base
        }
    }

    /// The allocation configuration (`ALLOC_*`; the per-rotor weights keep their default), validated.
    pub fn wls_config(&self) -> Result<WlsConfig, WlsConfigError> {
        let config = WlsConfig {
            thrust_weight: self.get(P::AllocWThrust),
            roll_weight: self.get(P::AllocWRoll),
            pitch_weight: self.get(P::AllocWPitch),
            yaw_weight: self.get(P::AllocWYaw),
            regularisation: self.get(P::AllocEps),
            max_iterations: self.get_i32(P::AllocIterMax) as u8,
            ..WlsConfig::default()
        };
        config.validate().map(|()| config)
    }

    /// The supervisor thresholds and plan limits (`LND_*`, `COM_DISARM_IDLE`, `MIS_*`); a field the table does not hold keeps its default.
    // Assigned field by field so that a field the core adds keeps its default instead of breaking
    // the build (a struct literal listing every field today could not say `..default`).
    #[allow(clippy::field_reassign_with_default)]
    pub fn supervisor_config(&self) -> SupervisorConfig {
        let mut config = SupervisorConfig::default();
        config.landed_speed_mps = self.get(P::LndSpeedMax);
        config.landed_altitude_m = self.get(P::LndAltMax);
        config.landed_hold_s = self.get(P::LndHoldTime);
        config.spool_down_height_m = self.get(P::LndSpoolHgt);
        config.idle_disarm_s = self.get(P::ComDisarmIdle);
        config.takeoff_height_m = self.get(P::MisTakeoffAlt);
        config.takeoff_speed_mps = self.get(P::MisTakeoffSpd);
        config.land_speed_mps = self.get(P::MisLandSpd);
        config.transfer_speed_mps = self.get(P::MisTransferSpd);
        config.start_tolerance_m = self.get(P::MisStartTol);
        config.arm_max_tilt_rad = self.get(P::ComArmTilt).to_radians();
        config
    }

    /// The failsafes' thresholds and actions (`FS_*`, `GF_*`; angles stored in degrees, the
    /// battery charge in percent).
    pub fn failsafe_config(&self) -> FailsafeConfig {
        FailsafeConfig {
            link_timeout_s: self.get(P::FsLinkTimeout),
            link_action: self.link_loss_action().action(),
            position_timeout_s: self.get(P::FsPosTimeout),
            reject_timeout_s: self.get(P::FsEkfRejTime),
            diverged_std_m: self.get(P::FsEkfPosStd),
            outer_fault_limit: self.get(P::FsOuterFaults) as u32,
            fence: GeofenceBox {
                action: self.choice(P::GfAction, &FenceAction::ALL, FenceAction::Land).action(),
                east_m: (self.get(P::GfEastMin), self.get(P::GfEastMax)),
                north_m: (self.get(P::GfNorthMin), self.get(P::GfNorthMax)),
                ceiling_m: self.get(P::GfAltMax),
            },
            esc_timeout_s: self.get(P::FsEscTimeout),
            battery_low_cell_v: self.get(P::FsBatCellV),
            battery_low_fraction: self.get(P::FsBatPct) / 100.0,
            battery_low_time_s: self.get(P::FsBatTime),
            flip_tilt_rad: self.get(P::FsFlipTilt).to_radians(),
            flip_time_s: self.get(P::FsFlipTime),
            crash_accel_mps2: self.get(P::FsCrashAcc),
            crash_min_speed_mps: self.get(P::FsCrashSpd),
            imu_stuck_s: self.get(P::FsImuStuck),
            descent_speed_mps: self.get(P::FsDescentSpd),
        }
    }

    /// The stack configuration: loop rates, estimate timeout, supervisor, geometric gains, the MPC
    /// tuning, the inner loops' tuning and the allocation (what `FlightStack::new` and
    /// `FlightStack::retune` take); a field the table does not hold keeps its default
    /// (`emulate_solve_delay`, `spatial_sampler`). Fails where [`indi_config`](Self::indi_config)
    /// or [`wls_config`](Self::wls_config) does.
    pub fn stack_config(&self) -> Result<StackConfig, Conflict> {
        self.stack_config_over(StackConfig::default())
    }

    /// [`stack_config`](Self::stack_config) over `base` instead of `StackConfig::default()`: every
    /// field the table holds is the table's, every other field `base`'s (a host's own settings,
    /// e.g. the SITL's `emulate_solve_delay`).
    pub fn stack_config_over(&self, base: StackConfig) -> Result<StackConfig, Conflict> {
        let mut config = base;
        config.outer_rate_hz = self.get(P::LoopOuterHz);
        config.mpc_rate_hz = self.get(P::LoopMpcHz);
        config.mpc = self.mpc_tuning();
        config.inner_rate_hz = self.get(P::LoopInnerHz);
        config.estimate_timeout_s = self.get(P::FsEstTimeout);
        config.supervisor = self.supervisor_config();
        config.failsafe = self.failsafe_config();
        config.battery =
            BatteryPack { capacity_mah: self.get(P::BatCapacityMah), cells: self.get(P::BatCells) };
        config.geometric_gains = self.configured_geometric_gains();
        config.inner.pid = self.pid_gains();
        config.inner.indi = self.indi_config().map_err(Conflict::Indi)?;
        config.allocation = self.wls_config().map_err(Conflict::Allocation)?;
        Ok(config)
    }

    /// The outer loop `CTL_OUTER` selects.
    pub fn outer_kind(&self) -> OuterKind {
        self.choice(P::CtlOuter, OuterKind::ALL, OuterKind::Geometric)
    }

    /// The inner loop `CTL_INNER` selects.
    pub fn inner_kind(&self) -> InnerKind {
        self.choice(P::CtlInner, InnerKind::ALL, InnerKind::Indi)
    }

    /// The estimator `CTL_ESTIMATOR` selects.
    pub fn estimator_kind(&self) -> EstimatorKind {
        self.choice(P::CtlEstimator, EstimatorKind::ALL, EstimatorKind::Eskf)
    }

    /// The selection to build the flight stack with (`CTL_*`).
    pub fn selection(&self) -> Selection {
        Selection { outer: self.outer_kind(), inner: self.inner_kind(), estimator: self.estimator_kind() }
    }

    /// What the link failsafe does (`FS_LINK_ACTION`).
    pub fn link_loss_action(&self) -> LinkLossAction {
        self.choice(P::FsLinkAction, &LinkLossAction::ALL, LinkLossAction::Land)
    }

    /// The limits an uploaded trajectory is checked against (`TRJ_*`; the tilt is stored in
    /// degrees), the rest as the core's defaults.
    pub fn feasibility_limits(&self) -> FeasibilityLimits {
        FeasibilityLimits {
            thrust_fraction: self.get(P::TrjThrustFrac),
            max_tilt_rad: self.get(P::TrjMaxTilt).to_radians(),
            rate_fraction: self.get(P::TrjRateFrac),
            ..FeasibilityLimits::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::choices::GeoGainSet;
    use crate::{ParamId as P, ParamTable};
    use cyb_core::allocation::WlsConfig;
    use cyb_core::control::inner::{IndiConfig, PidGains};
    use cyb_core::control::mpc::{MAX_HORIZON, SolverSettings, TrackingWeights};
    use cyb_core::control::outer::{GeometricGains, MpcTuning};
    use cyb_core::estimation::EskfConfig;
    use cyb_core::estimation::eskf::Gate;
    use cyb_core::scheduler::StackConfig;
    use cyb_core::supervisor::SupervisorConfig;
    use cyb_core::variants::{EstimatorKind, InnerKind, OuterKind};
    use cyb_core::vehicle::VehicleParams;

    #[test]
    fn defaults_equal_the_core_constructors() {
        let snap = ParamTable::new(&VehicleParams::reference()).snapshot();
        let stack = StackConfig::default();
        let indi = IndiConfig { sample_rate_hz: stack.inner_rate_hz, ..IndiConfig::default() };
        assert_eq!(snap.indi_config(), Ok(indi));
        assert_eq!(snap.indi_config(), Ok(IndiConfig::default()));
        assert_eq!(snap.pid_gains(), PidGains::default());
        assert_eq!(snap.geometric_gains(InnerKind::Indi), GeometricGains::agile());
        assert_eq!(snap.geometric_gains(InnerKind::Pid), GeometricGains::default());
        assert_eq!(snap.custom_geometric_gains(), GeometricGains::agile());
        assert_eq!(snap.eskf_config(), EskfConfig::default());
        assert_eq!(snap.wls_config(), Ok(WlsConfig::default()));
        assert_eq!(snap.stack_config(), Ok(stack));
        assert_eq!(snap.mpc_tuning(), MpcTuning::default());
        assert_eq!(snap.mpc_weights(), TrackingWeights::default());
        assert_eq!(snap.stack_config().map(|s| s.mpc), Ok(MpcTuning::default()));
        assert_eq!(snap.stack_config().map(|s| s.mpc_rate_hz), Ok(StackConfig::default().mpc_rate_hz));
        assert_eq!(snap.supervisor_config(), SupervisorConfig::default());
        assert_eq!(snap.outer_kind(), OuterKind::Geometric);
        assert_eq!(snap.inner_kind(), InnerKind::Indi);
        assert_eq!(snap.estimator_kind(), EstimatorKind::Eskf);
    }

    #[test]
    fn the_xy_parameters_lose_nothing_of_the_core_sets() {
        for g in [GeometricGains::default(), GeometricGains::agile()] {
            for v in [g.kp_per_s2, g.kv_per_s, g.ki_per_s3, g.k_att_per_s] {
                assert_eq!(v.x, v.y);
            }
        }
        let rate = TrackingWeights::default().rate;
        assert_eq!(rate.x, rate.y, "MPC_W_RATE_XY holds both");
    }

    #[test]
    fn the_gain_set_picks_the_geometric_gains() {
        let mut t = ParamTable::new(&VehicleParams::reference());
        t.set(P::GeoKpXy, 11.0).unwrap();
        t.set(P::GeoKattZ, 4.0).unwrap();
        let pick = |t: &ParamTable, inner| t.snapshot().geometric_gains(inner);
        assert_eq!(t.snapshot().geo_gain_set(), GeoGainSet::Matched);
        assert_eq!(t.snapshot().stack_config().unwrap().geometric_gains, None);
        t.set(P::GeoGainSet, GeoGainSet::Standard.index() as f32).unwrap();
        assert_eq!(pick(&t, InnerKind::Indi), GeometricGains::default());
        t.set(P::GeoGainSet, GeoGainSet::Agile.index() as f32).unwrap();
        assert_eq!(pick(&t, InnerKind::Pid), GeometricGains::agile());
        t.set(P::GeoGainSet, GeoGainSet::Custom.index() as f32).unwrap();
        let custom = pick(&t, InnerKind::Pid);
        assert_eq!(custom.kp_per_s2, nalgebra::Vector3::new(11.0, 11.0, 30.0));
        assert_eq!(custom.k_att_per_s.z, 4.0);
        assert_eq!(t.snapshot().stack_config().unwrap().geometric_gains, Some(custom));
    }

    #[test]
    fn getters_carry_the_values_set() {
        let mut t = ParamTable::new(&VehicleParams::reference());
        t.set(P::CtlInner, 0.0).unwrap();
        t.set(P::EkfGateGnss, 2.0).unwrap();
        t.set(P::EkfNisGnss, 30.0).unwrap();
        t.set(P::EkfGateBaro, 3.0).unwrap();
        t.set(P::EkfPredDecim, 2.0).unwrap();
        t.set(P::PidRateDz, 0.1).unwrap();
        t.set(P::LndHoldTime, 1.5).unwrap();
        t.set(P::MisTakeoffAlt, 2.5).unwrap();
        t.set(P::AllocIterMax, 12.0).unwrap();
        let s = t.snapshot();
        assert_eq!(s.inner_kind(), InnerKind::Pid);
        assert_eq!(s.selection().inner, InnerKind::Pid);
        let eskf = s.eskf_config();
        assert_eq!((eskf.gates.gnss, eskf.gates.baro), (Gate::Nis(30.0), Gate::Off));
        assert_eq!(eskf.predict_decimation, 2);
        assert_eq!(eskf.mag.field_world_gauss, EskfConfig::default().mag.field_world_gauss);
        assert_eq!(s.pid_gains().kd.z, 0.1);
        let stack = s.stack_config().unwrap();
        assert_eq!(stack.supervisor.landed_hold_s, 1.5);
        assert_eq!((stack.inner.pid, stack.inner.indi), (s.pid_gains(), s.indi_config().unwrap()));
        assert_eq!(s.supervisor_config().takeoff_height_m, 2.5);
        assert_eq!(s.wls_config().unwrap().max_iterations, 12);
    }

    #[test]
    fn a_changed_mpc_weight_reaches_the_stack_config() {
        let mut t = ParamTable::new(&VehicleParams::reference());
        t.set(P::MpcWContour, 350.0).unwrap();
        t.set(P::MpcWRateXy, 0.8).unwrap();
        t.set(P::MpcHorizon, 12.0).unwrap();
        t.set(P::MpcDrag, 0.0).unwrap();
        t.set(P::MpcSolveUs, 4000.0).unwrap();
        t.set(P::LoopMpcHz, 50.0).unwrap();
        let stack = t.snapshot().stack_config().unwrap();
        assert_eq!(stack.mpc.weights.contour, 350.0);
        assert_eq!(stack.mpc.weights.lag, TrackingWeights::default().lag, "the others keep their value");
        let rate_z = TrackingWeights::default().rate.z;
        assert_eq!(stack.mpc.weights.rate, nalgebra::Vector3::new(0.8, 0.8, rate_z));
        assert_eq!((stack.mpc.horizon, stack.mpc.drag, stack.mpc.solve_delay_us), (12, false, 4000));
        assert_eq!(stack.mpc_rate_hz, 50.0);
        assert_eq!(stack.mpc, t.snapshot().mpc_tuning());
    }

    #[test]
    fn the_stack_config_over_a_base_keeps_what_the_table_does_not_hold() {
        let mut t = ParamTable::new(&VehicleParams::reference());
        t.set(P::MpcIter, 3.0).unwrap();
        let mut base = StackConfig { emulate_solve_delay: true, ..StackConfig::default() };
        base.spatial_sampler.window_s = 0.5;
        base.mpc.iterations = 7;
        base.outer_rate_hz = 123.0;
        let stack = t.snapshot().stack_config_over(base).unwrap();
        assert!(stack.emulate_solve_delay);
        assert_eq!(stack.spatial_sampler, base.spatial_sampler);
        assert_eq!(stack.mpc.iterations, 3, "a table field is the table's");
        assert_eq!(stack.outer_rate_hz, 250.0);
        let plain = t.snapshot().stack_config().unwrap();
        assert_eq!(
            StackConfig { emulate_solve_delay: true, spatial_sampler: base.spatial_sampler, ..plain },
            stack
        );
    }

    #[test]
    fn mpc_ranges_lie_inside_what_the_core_accepts() {
        // The MPCs refuse a tuning through these checks (`MpcController::set_tuning`); both ends of
        // every range must pass them. (The endpoint's tests fly the bounds through a real MPC.)
        let ends: [fn(&crate::ParamMeta) -> f32; 2] = [|m| m.min, |m| m.max];
        for pick in ends {
            let mut t = ParamTable::new(&VehicleParams::reference());
            for id in P::ALL.into_iter().filter(|id| id.meta().group == crate::Group::Mpc) {
                t.set(id, pick(id.meta())).unwrap();
            }
            let tuning = t.snapshot().mpc_tuning();
            assert_eq!(tuning.weights.invalid_field(), None, "{tuning:?}");
            let settings = SolverSettings {
                horizon: tuning.horizon,
                max_iterations: tuning.iterations,
                regularization: tuning.regularization,
                bound_penalty: tuning.bound_penalty,
                ..SolverSettings::default()
            };
            assert_eq!(settings.validate(MAX_HORIZON), Ok(()), "{tuning:?}");
            assert!(tuning.failure_limit >= 1 && (0.0..=2.0).contains(&tuning.thrust_lag_compensation));
        }
        assert_eq!(P::MpcHorizon.meta().max, MAX_HORIZON as f32);
    }
}
