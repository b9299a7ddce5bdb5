//! Filter-level tests: convergence, latency compensation, gating, robustness, history capacity.

extern crate std;

use super::*;
use crate::frames::{Attitude, Body, Vec3, World};
use crate::vehicle::GRAVITY_MPS2;
use nalgebra::{UnitQuaternion, Vector3};

/// A tiny deterministic pseudo-noise source (64-bit LCG, Knuth's constants).
struct Lcg(u64);

impl Lcg {
    /// Uniform in `[-1, 1)`.
    fn uniform(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
    }
    /// Zero mean, standard deviation `std` (uniform, so `√3·std` wide).
    fn noise(&mut self, std: f32) -> f32 {
        self.uniform() * std * 1.732_050_8
    }
    fn noise3(&mut self, std: f32) -> Vector3<f32> {
        Vector3::new(self.noise(std), self.noise(std), self.noise(std))
    }
}

/// A rigid truth: attitude fixed, world acceleration `accel_world` along x from `accel_from_s`.
struct Truth {
    attitude: UnitQuaternion<f32>,
    accel_bias: Vector3<f32>,
    gyro_bias: Vector3<f32>,
    accel_world_x: f32,
    accel_from_s: f32,
}

impl Truth {
    fn still() -> Self {
        Self {
            attitude: UnitQuaternion::from_euler_angles(0.0, 0.0, 0.7),
            accel_bias: Vector3::new(0.1, -0.08, 0.0),
            gyro_bias: Vector3::new(0.01, -0.005, 0.008),
            accel_world_x: 0.0,
            accel_from_s: f32::INFINITY,
        }
    }
    fn accel_x(&self, t_s: f32) -> f32 {
        if t_s >= self.accel_from_s { self.accel_world_x } else { 0.0 }
    }
    fn position_m(&self, t_s: f32) -> Vector3<f32> {
        let dt = (t_s - self.accel_from_s).max(0.0);
        Vector3::new(0.5 * self.accel_world_x * dt * dt, 0.0, 0.0)
    }
    fn imu(&self, k: u64, rng: &mut Lcg) -> ImuSample {
        let t_s = k as f32 * 1e-3;
        let a_w = Vector3::new(self.accel_x(t_s), 0.0, GRAVITY_MPS2);
        let f = self.attitude.inverse_transform_vector(&a_w) + self.accel_bias + rng.noise3(0.126);
        let w = self.gyro_bias + rng.noise3(0.0108);
        ImuSample { time: TimeUs(k * 1000), gyro_radps: Vec3::from_raw(w), accel_mps2: Vec3::from_raw(f) }
    }
    fn mocap(&self, k: u64, rng: &mut Lcg, with_attitude: bool) -> Odometry {
        let t_s = k as f32 * 1e-3;
        let q = self.attitude * UnitQuaternion::from_scaled_axis(rng.noise3(0.0087));
        Odometry {
            time: TimeUs(k * 1000),
            source: OdometrySource::MoCap,
            position_m: Vec3::from_raw(self.position_m(t_s) + rng.noise3(0.001)),
            position_std_m: 0.001,
            attitude: with_attitude.then_some(Attitude(q)),
            attitude_std_rad: 0.0087,
            velocity_mps: None,
            velocity_std_mps: 0.0,
        }
    }
}

/// Feeds IMU samples `from..to` (ms) and a MoCap fix every 10 ms from `mocap_from` on.
fn run(f: &mut Eskf, truth: &Truth, rng: &mut Lcg, from: u64, to: u64, mocap_from: u64, attitude: bool) {
    for k in from..to {
        f.on_imu(&truth.imu(k, rng));
        if k >= mocap_from && k % 10 == 0 {
            f.on_odometry(&truth.mocap(k, rng, attitude));
        }
    }
}

fn converged_still_filter() -> (Eskf, Truth, Lcg) {
    let truth = Truth::still();
    let mut rng = Lcg(7);
    let mut f = Eskf::new(EskfConfig::default());
    run(&mut f, &truth, &mut rng, 0, 3000, 300, true);
    (f, truth, rng)
}

#[test]
fn print_size() {
    assert!(core::mem::size_of::<Eskf>() < 60 * 1024, "{} bytes", core::mem::size_of::<Eskf>());
}

#[test]
fn uninitialised_until_alignment_and_a_fix() {
    let truth = Truth::still();
    let mut rng = Lcg(1);
    let mut f = Eskf::new(EskfConfig::default());
    assert_eq!(f.on_odometry(&truth.mocap(0, &mut rng, true)), UpdateOutcome::NotInitialised);
    assert_eq!(f.on_imu(&truth.imu(0, &mut rng)), UpdateOutcome::NotInitialised);
    assert!(f.state().is_none() && !f.healthy());
    assert_eq!(f.on_baro(&BaroSample { time: TimeUs(0), altitude_m: 0.0 }), UpdateOutcome::NotInitialised);
    run(&mut f, &truth, &mut rng, 1, 250, 10_000, true);
    assert!(f.state().is_none());
    assert_eq!(f.on_odometry(&truth.mocap(250, &mut rng, true)), UpdateOutcome::Applied);
    assert!(f.state().is_some() && f.health().initialised);
    assert_eq!(f.diagnostics().mocap.not_initialised, 1);
}

/// Static vehicle, MoCap pose at 100 Hz: the gyro bias (reset to zero after alignment) and the
/// horizontal accelerometer bias both converge, because MoCap pins the attitude.
#[test]
fn static_filter_converges_on_both_biases() {
    let truth = Truth::still();
    let mut rng = Lcg(42);
    let mut f = Eskf::new(EskfConfig::default());
    run(&mut f, &truth, &mut rng, 0, 301, 300, true);
    assert!(f.health().initialised);
    // Make the gyro bias a real estimation problem: forget what the alignment averaged.
    f.nominal.gyro_bias_radps = Vector3::zeros();
    for i in 0..3 {
        f.covariance[(IDX_GYRO_BIAS + i, IDX_GYRO_BIAS + i)] = 0.02 * 0.02;
    }
    run(&mut f, &truth, &mut rng, 301, 30_000, 301, true);
    let bg = f.gyro_bias_radps().into_raw();
    let ba = f.accel_bias_mps2().into_raw();
    assert!((bg - truth.gyro_bias).norm() < 0.1 * truth.gyro_bias.norm(), "b_g {bg:?}");
    let (ba_h, truth_h) = (ba.xy(), truth.accel_bias.xy());
    assert!((ba_h - truth_h).norm() < 0.15 * truth_h.norm(), "b_a {ba:?}");
    assert!(f.healthy());
    let d = f.diagnostics().mocap;
    assert!(d.rejected * 100 < d.applied, "{d:?}");
    // Position σ far below the health threshold, and the attitude within MoCap noise.
    assert!(f.health().position_std_m < 0.01);
    assert!(f.attitude().0.angle_to(&truth.attitude) < 0.01);
}

/// Position-only MoCap at rest: horizontal accelerometer bias and tilt cannot be told apart, so
/// the filter must keep them uncertain; the vertical bias is observable.
#[test]
fn without_attitude_fixes_horizontal_accel_bias_stays_unobservable() {
    let truth = Truth::still();
    let mut rng = Lcg(3);
    let mut f = Eskf::new(EskfConfig::default());
    run(&mut f, &truth, &mut rng, 0, 20_000, 300, false);
    let d = f.covariance_diagonal();
    let sigma = |i: usize| libm::sqrtf(d[i]);
    // The linearised filter gains some spurious information here (the null direction
    // `δb_a = −[ā]×δθ` moves with the noisy measured `ā`), so the bound is loose.
    assert!(sigma(IDX_ACCEL_BIAS) > 0.03 && sigma(IDX_ACCEL_BIAS + 1) > 0.03, "{d:?}");
    assert!(sigma(IDX_ACCEL_BIAS + 2) < 0.01, "{d:?}");
    let (pinned, _, _) = converged_still_filter();
    let pinned_sigma = libm::sqrtf(pinned.covariance_diagonal()[IDX_ACCEL_BIAS]);
    assert!(
        pinned_sigma < sigma(IDX_ACCEL_BIAS) / 3.0,
        "pose {pinned_sigma} vs position-only {}",
        sigma(IDX_ACCEL_BIAS)
    );
}

fn assert_close(a: &Eskf, b: &Eskf, rel: f32) {
    let xa = a.nominal.boxminus(&b.nominal);
    let scale = 1.0 + a.nominal.position_m.norm() + a.nominal.velocity_mps.norm();
    assert!(xa.amax() <= rel * scale, "state differs by {xa:?}");
    let dp = (a.covariance - b.covariance).amax();
    assert!(dp <= rel * a.covariance.amax(), "P differs by {dp}");
}

/// A fix received 50 ms late is fused at its own time: the result equals in-order fusion.
#[test]
fn delayed_fusion_equals_fusion_at_the_right_time() {
    let mut truth = Truth::still();
    truth.accel_world_x = 2.0;
    truth.accel_from_s = 2.0;
    let mut rng = Lcg(11);
    let mut base = Eskf::new(EskfConfig::default());
    run(&mut base, &truth, &mut rng, 0, 2000, 300, true);
    let mut late_off = base.clone();
    late_off.config.latency_compensation = false;
    // Fused on arrival, the stale fix is a 5 cm outlier (NIS ≈ 300) that the gate would refuse;
    // open the gate to see what fusing it would do.
    late_off.config.gates.mocap = Gate::Off;
    let (mut in_order, mut late) = (base.clone(), base);
    let imu: std::vec::Vec<ImuSample> = (2000..2700).map(|k| truth.imu(k, &mut rng)).collect();
    let fix = truth.mocap(2500, &mut rng, true);
    for s in &imu {
        for f in [&mut in_order, &mut late, &mut late_off] {
            f.on_imu(s);
        }
        if s.time == fix.time {
            assert_eq!(in_order.on_odometry(&fix), UpdateOutcome::Applied);
        }
        if s.time == TimeUs(fix.time.0 + 50_000) {
            assert_eq!(late.on_odometry(&fix), UpdateOutcome::Applied);
            assert_eq!(late_off.on_odometry(&fix), UpdateOutcome::Applied);
        }
    }
    assert_close(&in_order, &late, 1e-5);
    assert!(late.diagnostics().imu.replayed_steps >= 50);
    // Without compensation the 1 m/s motion over 50 ms shows up as a position error of centimetres.
    let off = (in_order.position_m() - late_off.position_m()).norm();
    assert!(off > 5e-3, "compensation off differs only by {off}");
}

/// A stream of late fixes (every 5 ms, each 5 ms late) and one fix 50 ms late among on-time ones:
/// rolling back for one late fix must replay every fix fused after its checkpoint, not drop them.
#[test]
fn replay_keeps_the_measurements_fused_after_the_checkpoint() {
    let mut truth = Truth::still();
    truth.accel_world_x = 2.0;
    truth.accel_from_s = 2.0;
    let mut rng = Lcg(5);
    let mut base = Eskf::new(EskfConfig::default());
    run(&mut base, &truth, &mut rng, 0, 2000, 300, true);
    let (mut in_order, mut late) = (base.clone(), base);
    let imu: std::vec::Vec<ImuSample> = (2000..2400).map(|k| truth.imu(k, &mut rng)).collect();
    let fixes: std::vec::Vec<Odometry> =
        (2000..2400).step_by(5).map(|k| truth.mocap(k, &mut rng, true)).collect();
    let slow = truth.mocap(2203, &mut rng, true);
    for s in &imu {
        for f in [&mut in_order, &mut late] {
            f.on_imu(s);
        }
        for fix in &fixes {
            if s.time == fix.time {
                in_order.on_odometry(fix);
            }
            if s.time == TimeUs(fix.time.0 + 5_000) {
                late.on_odometry(fix);
            }
        }
        if s.time == slow.time {
            in_order.on_odometry(&slow);
        }
        if s.time == TimeUs(slow.time.0 + 50_000) {
            late.on_odometry(&slow);
        }
    }
    // The last fix of the stream has not arrived at the late filter yet; fuse it to compare.
    if let Some(last) = fixes.last() {
        late.on_odometry(last);
    }
    assert_eq!(late.diagnostics().mocap.applied, in_order.diagnostics().mocap.applied);
    assert_close(&in_order, &late, 1e-4);
}

/// Measurements stamped ahead of the IMU (a sensor read before the IMU FIFO) and barometer and
/// magnetometer samples between a late fix's checkpoint and now are each re-applied exactly once.
#[test]
fn replay_applies_early_and_mixed_measurements_exactly_once() {
    let mut truth = Truth::still();
    truth.accel_world_x = 1.0;
    truth.accel_from_s = 2.0;
    let mut rng = Lcg(9);
    let mut base = Eskf::new(EskfConfig::default());
    run(&mut base, &truth, &mut rng, 0, 2000, 300, true);
    // A sharp magnetometer that disagrees with the state by 0.2° of yaw, so every heading update
    // visibly moves the state and a lost or doubled one shows.
    base.config.mag.heading_std_rad = 3e-3;
    let (mut in_order, mut late) = (base.clone(), base);
    let imu: std::vec::Vec<ImuSample> = (2000..2200).map(|k| truth.imu(k, &mut rng)).collect();
    let fix = truth.mocap(2150, &mut rng, true);
    let world = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.0035) * Vector3::new(0.0, 0.21, -0.43);
    let field = in_order.attitude().0.inverse_transform_vector(&world);
    for (i, s) in imu.iter().enumerate() {
        for f in [&mut in_order, &mut late] {
            f.on_imu(s);
            if i % 20 == 3 {
                // Stamped 3 ms after the newest IMU sample.
                let m = MagSample { time: TimeUs(s.time.0 + 3_000), field_gauss: Vec3::from_raw(field) };
                f.on_mag(&m);
                f.on_baro(&BaroSample { time: s.time, altitude_m: 1.0 + 0.01 * i as f32 });
            }
        }
        if s.time == fix.time {
            in_order.on_odometry(&fix);
        }
        if s.time == TimeUs(fix.time.0 + 20_000) {
            assert_eq!(late.on_odometry(&fix), UpdateOutcome::Applied);
        }
    }
    assert!(late.diagnostics().imu.replayed_steps >= 20);
    assert_eq!(late.diagnostics().mag.applied, in_order.diagnostics().mag.applied);
    assert!(in_order.diagnostics().mag.applied >= 9, "{:?}", in_order.diagnostics().mag);
    // The replay performs the same operations in the same order: equal to f32 rounding.
    assert_close(&in_order, &late, 1e-6);
}

/// A 1 m outlier is refused with its NIS and leaves the state untouched.
#[test]
fn a_one_metre_outlier_is_gated() {
    let (mut f, truth, mut rng) = converged_still_filter();
    let mut fix = truth.mocap(3000, &mut rng, true);
    fix.position_m += Vec3::<World>::new(1.0, 0.0, 0.0);
    let (x0, p0) = (f.nominal, f.covariance);
    let out = f.on_odometry(&fix);
    let UpdateOutcome::Rejected { nis } = out else { panic!("not rejected: {out:?}") };
    assert!(nis > CHI2_999[5]);
    assert_eq!(f.diagnostics().mocap.last_nis, Some(nis));
    assert_eq!((f.nominal, f.covariance), (x0, p0));
}

#[test]
fn non_finite_inputs_become_outcomes() {
    let (mut f, truth, mut rng) = converged_still_filter();
    let inf = UpdateOutcome::Rejected { nis: f32::INFINITY };
    let mut imu = truth.imu(3000, &mut rng);
    imu.gyro_radps = Vec3::<Body>::new(f32::NAN, 0.0, 0.0);
    assert_eq!(f.on_imu(&imu), inf);
    let mut fix = truth.mocap(3000, &mut rng, true);
    fix.position_m = Vec3::new(f32::INFINITY, 0.0, 0.0);
    assert_eq!(f.on_odometry(&fix), inf);
    let mut fix = truth.mocap(3000, &mut rng, true);
    fix.attitude_std_rad = f32::NAN;
    assert_eq!(f.on_odometry(&fix), inf);
    let mut fix = truth.mocap(3000, &mut rng, true);
    fix.source = OdometrySource::Gnss;
    fix.velocity_mps = Some(Vec3::new(0.0, f32::NAN, 0.0));
    assert_eq!(f.on_odometry(&fix), inf);
    assert_eq!(f.on_baro(&BaroSample { time: TimeUs(2_999_000), altitude_m: f32::NAN }), inf);
    let mag = MagSample { time: TimeUs(2_999_000), field_gauss: Vec3::new(f32::NAN, 0.0, 0.0) };
    assert_eq!(f.on_mag(&mag), inf);
    // A zero field has no heading: singular, not a panic.
    let mag = MagSample { time: TimeUs(2_999_000), field_gauss: Vec3::zeros() };
    assert_eq!(f.on_mag(&mag), UpdateOutcome::Singular);
    // dt faults: a repeated stamp and a 100 ms gap.
    let imu = truth.imu(2999, &mut rng);
    assert_eq!(f.on_imu(&imu), UpdateOutcome::Ignored);
    assert_eq!(f.on_imu(&truth.imu(3100, &mut rng)), UpdateOutcome::Ignored);
    assert_eq!(f.on_imu(&truth.imu(3101, &mut rng)), UpdateOutcome::Applied);
    assert_eq!(f.diagnostics().imu.dt_faults, 2);
    assert!(f.state().is_some_and(|s| s.is_finite()));
    let d = f.diagnostics();
    assert_eq!((d.imu.non_finite, d.mocap.non_finite, d.gnss.non_finite, d.mag.singular), (1, 2, 1, 1));
}

#[test]
fn a_measurement_older_than_the_history_is_too_old() {
    let (mut f, truth, mut rng) = converged_still_filter();
    let old = truth.mocap(3000 - 300, &mut rng, true);
    assert_eq!(f.on_odometry(&old), UpdateOutcome::Ignored);
    assert_eq!(f.diagnostics().mocap.too_old, 1);
    let recent = truth.mocap(3000 - 250, &mut rng, true);
    assert_eq!(f.on_odometry(&recent), UpdateOutcome::Applied);
}

#[test]
fn baro_sets_its_offset_then_fuses() {
    let (mut f, _, _) = converged_still_filter();
    let b = |t: u64, h: f32| BaroSample { time: TimeUs(t), altitude_m: h };
    assert_eq!(f.on_baro(&b(2_999_000, 5.0)), UpdateOutcome::Applied);
    assert!(f.baro_offset_m().is_some_and(|o| (o - 5.0).abs() < 0.01));
    assert_eq!(f.on_baro(&b(2_999_500, 5.05)), UpdateOutcome::Applied);
    assert!(f.diagnostics().baro.last_nis.is_some());
    assert!(matches!(f.on_baro(&b(2_999_900, 9.0)), UpdateOutcome::Rejected { .. }));
}

/// GNSS start: yaw from the magnetometer, then heading updates keep it.
#[test]
fn gnss_start_takes_yaw_from_the_magnetometer() {
    let truth = Truth::still();
    let mut rng = Lcg(5);
    let cfg = EskfConfig::default();
    let mut f = Eskf::new(cfg);
    let field = |rng: &mut Lcg| {
        truth.attitude.inverse_transform_vector(&cfg.mag.field_world_gauss) + rng.noise3(0.002)
    };
    for k in 0..2000u64 {
        f.on_imu(&truth.imu(k, &mut rng));
        if k % 20 == 0 {
            f.on_mag(&MagSample { time: TimeUs(k * 1000), field_gauss: Vec3::from_raw(field(&mut rng)) });
        }
        if k >= 300 && k % 100 == 0 {
            let fix = Odometry {
                time: TimeUs(k * 1000),
                source: OdometrySource::Gnss,
                position_m: Vec3::from_raw(rng.noise3(0.02)),
                position_std_m: 0.02,
                velocity_mps: Some(Vec3::from_raw(rng.noise3(0.05))),
                velocity_std_mps: 0.05,
                ..Odometry::default()
            };
            f.on_odometry(&fix);
        }
    }
    let yaw_err = mag::wrap_pi(f.attitude().yaw_rad() - truth.attitude.euler_angles().2);
    assert!(yaw_err.abs() < 0.05, "yaw error {yaw_err}");
    assert!(f.diagnostics().mag.applied > 50 && f.diagnostics().gnss.applied > 10);
}

#[test]
fn decimated_prediction_still_converges() {
    let truth = Truth::still();
    let mut rng = Lcg(9);
    let mut f = Eskf::new(EskfConfig { predict_decimation: 4, ..EskfConfig::default() });
    run(&mut f, &truth, &mut rng, 0, 5000, 300, true);
    assert!(f.healthy());
    assert!(f.diagnostics().imu.predict_steps < 1200);
    assert!(f.attitude().0.angle_to(&truth.attitude) < 0.01);
}
