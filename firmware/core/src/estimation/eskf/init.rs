//! Initialisation: static alignment from the IMU, then the first position fix.
//!
//! **Alignment.** IMU samples are averaged over windows of `alignment.window_s`. A window counts
//! when the vehicle was still (per-axis σ of gyro and accelerometer below their limits, and
//! `| ‖f̄‖ − g |` small); it then gives
//!
//! ```text
//! roll  = atan2(f̄_y, f̄_z),   pitch = atan2(−f̄_x, √(f̄_y² + f̄_z²)),   b_g = ω̄
//! ```
//!
//! (at rest `f = R(q)ᵀ g e_z`). Windows repeat until the first fix, so the newest still window wins;
//! a moving window is discarded and the filter keeps waiting.
//!
//! **First fix.** MoCap with attitude sets `q` (yaw included). Otherwise (GNSS, or MoCap without
//! attitude) `q = Rz(ψ) ⊗ q_tilt`, with `ψ` from a recent magnetometer sample, else `ψ = 0` with the
//! large `yaw_unknown_std_rad`. `p` from the fix, `v` from GNSS velocity when present, else 0.
//! The accelerometer bias starts at zero.
//!
//! **Initial covariance.** Diagonal for position, velocity and the biases. The attitude block is
//! diagonal in world axes (tilt, tilt, yaw), rotated into the body-axis error:
//! `P_θθ = Rᵀ diag(σ_t², σ_t², σ_ψ²) R`, with `σ_t` = `tilt_std_rad` when MoCap gave the attitude.
//!
//! When the alignment levelled the vehicle it also took the accelerometer bias `b` for gravity: it
//! found the attitude whose gravity reaction `f̂ = R̂ᵀ g e_z` points along `f̄ = Rᵀ g e_z + b`. With
//! `R = R̂ (I + [δθ]×)`, `Rᵀ g e_z = f̂ − δθ × f̂`, so `δθ × f̂ = b⊥` and
//!
//! ```text
//! δθ = A b + n,   A = [f̂]× / g² = [R̂ᵀ e_z]× / g
//! ```
//!
//! with `n` what the bias does not explain (`σ_t` = `alignment_tilt_std_rad`). So
//! `P_θθ += σ_b² A Aᵀ` and `P_θb = σ_b² A`: at rest such a tilt error and its bias cancel in
//! everything the filter predicts, and only a change of the specific force separates them. How well
//! a GNSS start knows its tilt before the mission's accelerations is therefore bounded by the bias
//! prior, `σ_b/g`.

use super::config::{AlignmentConfig, EskfConfig};
use super::mag::yaw_from_field;
use super::nominal::{
    IDX_ACCEL_BIAS, IDX_ATTITUDE, IDX_GYRO_BIAS, IDX_POSITION, IDX_VELOCITY, Matrix15, NominalState,
};
use crate::time::TimeUs;
use crate::types::{ImuSample, MagSample, Odometry, OdometrySource};
use crate::vehicle::GRAVITY_MPS2;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// The outcome of one still window.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aligned {
    /// Roll and pitch, yaw zero.
    pub tilt: UnitQuaternion<f32>,
    /// Mean gyro rate, taken as the bias, body [rad/s].
    pub gyro_bias_radps: Vector3<f32>,
}

/// Running window statistics (deviations from the window's first sample, for f32 accuracy).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Alignment {
    start: Option<TimeUs>,
    count: u32,
    gyro_ref: Vector3<f32>,
    accel_ref: Vector3<f32>,
    gyro_sum: Vector3<f32>,
    gyro_sq: Vector3<f32>,
    accel_sum: Vector3<f32>,
    accel_sq: Vector3<f32>,
    result: Option<Aligned>,
    windows_rejected: u32,
}

impl Alignment {
    /// The newest still window, if any.
    pub fn result(&self) -> Option<Aligned> {
        self.result
    }

    /// Windows refused because the vehicle moved.
    pub fn windows_rejected(&self) -> u32 {
        self.windows_rejected
    }

    /// Adds a finite IMU sample.
    pub fn push(&mut self, imu: &ImuSample, cfg: &AlignmentConfig) {
        let g = imu.gyro_radps.into_raw();
        let a = imu.accel_mps2.into_raw();
        let start = match self.start {
            Some(s) => s,
            None => {
                *self = Self { start: Some(imu.time), gyro_ref: g, accel_ref: a, ..*self };
                imu.time
            }
        };
        let dg = g - self.gyro_ref;
        let da = a - self.accel_ref;
        self.count += 1;
        self.gyro_sum += dg;
        self.gyro_sq += dg.component_mul(&dg);
        self.accel_sum += da;
        self.accel_sq += da.component_mul(&da);
        if imu.time.secs_since(start) >= cfg.window_s {
            self.close_window(cfg);
        }
    }

    fn close_window(&mut self, cfg: &AlignmentConfig) {
        let n = self.count.max(1) as f32;
        let std = |sum: &Vector3<f32>, sq: &Vector3<f32>| {
            let mean = sum / n;
            (sq / n - mean.component_mul(&mean)).map(|v| libm::sqrtf(v.max(0.0))).max()
        };
        let gyro_mean = self.gyro_ref + self.gyro_sum / n;
        let f = self.accel_ref + self.accel_sum / n;
        let still = std(&self.gyro_sum, &self.gyro_sq) <= cfg.max_gyro_std_radps
            && std(&self.accel_sum, &self.accel_sq) <= cfg.max_accel_std_mps2
            && (f.norm() - GRAVITY_MPS2).abs() <= cfg.max_gravity_error_mps2;
        if still && self.count >= 2 {
            let roll = libm::atan2f(f.y, f.z);
            let pitch = libm::atan2f(-f.x, libm::sqrtf(f.y * f.y + f.z * f.z));
            self.result = Some(Aligned {
                tilt: UnitQuaternion::from_euler_angles(roll, pitch, 0.0),
                gyro_bias_radps: gyro_mean,
            });
        } else {
            self.windows_rejected += 1;
        }
        *self = Self { result: self.result, windows_rejected: self.windows_rejected, ..Self::default() };
    }
}

/// The initial `(x̂, P)` from an alignment and a first fix (module docs). `mag` is used only when
/// it is finite and at most `mag.init_max_age_s` older than `now`.
pub fn initial_state(
    aligned: &Aligned,
    fix: &Odometry,
    mag: Option<&MagSample>,
    now: TimeUs,
    cfg: &EskfConfig,
) -> (NominalState, Matrix15) {
    let init = &cfg.initial;
    let mocap_attitude = match (fix.source, fix.attitude) {
        (OdometrySource::MoCap, Some(a)) if a.is_finite() => Some(a.0),
        _ => None,
    };
    let mag_yaw = mag
        .filter(|m| m.field_gauss.is_finite() && now.secs_since(m.time) <= cfg.mag.init_max_age_s)
        .and_then(|m| yaw_from_field(&aligned.tilt, &m.field_gauss.into_raw(), &cfg.mag));
    let from_alignment = mocap_attitude.is_none();
    let (attitude, yaw_std) = match (mocap_attitude, mag_yaw) {
        (Some(q), _) => (q, init.yaw_std_rad),
        (None, Some(yaw)) => {
            (UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw) * aligned.tilt, init.yaw_std_rad)
        }
        (None, None) => (aligned.tilt, init.yaw_unknown_std_rad),
    };
    let velocity = fix.velocity_mps.filter(|v| v.is_finite());
    let x = NominalState {
        position_m: fix.position_m.into_raw(),
        velocity_mps: velocity.map(|v| v.into_raw()).unwrap_or_default(),
        attitude,
        accel_bias_mps2: Vector3::zeros(),
        gyro_bias_radps: aligned.gyro_bias_radps,
        baro_offset: None,
    };
    let pos_std = if fix.position_std_m.is_finite() {
        init.position_std_m.max(fix.position_std_m)
    } else {
        init.position_std_m
    };
    let vel_std = match velocity {
        Some(_) if fix.velocity_std_mps.is_finite() => fix.velocity_std_mps.max(1e-3),
        _ => init.velocity_std_mps,
    };
    let mut p = Matrix15::zeros();
    let set = |p: &mut Matrix15, at: usize, std: f32| {
        for i in 0..3 {
            p[(at + i, at + i)] = std * std;
        }
    };
    set(&mut p, IDX_POSITION, pos_std);
    set(&mut p, IDX_VELOCITY, vel_std);
    set(&mut p, IDX_ACCEL_BIAS, init.accel_bias_std_mps2);
    set(&mut p, IDX_GYRO_BIAS, init.gyro_bias_std_radps);
    let tilt_std = if from_alignment { init.alignment_tilt_std_rad } else { init.tilt_std_rad };
    let world =
        Matrix3::from_diagonal(&Vector3::new(tilt_std * tilt_std, tilt_std * tilt_std, yaw_std * yaw_std));
    let r = attitude.to_rotation_matrix().into_inner();
    let mut p_att = r.transpose() * world * r;
    if from_alignment {
        let var_b = init.accel_bias_std_mps2 * init.accel_bias_std_mps2;
        let a = attitude.inverse_transform_vector(&Vector3::z()).cross_matrix() / GRAVITY_MPS2;
        p_att += a * a.transpose() * var_b;
        let cross = a * var_b;
        p.fixed_view_mut::<3, 3>(IDX_ATTITUDE, IDX_ACCEL_BIAS).copy_from(&cross);
        p.fixed_view_mut::<3, 3>(IDX_ACCEL_BIAS, IDX_ATTITUDE).copy_from(&cross.transpose());
    }
    p.fixed_view_mut::<3, 3>(IDX_ATTITUDE, IDX_ATTITUDE).copy_from(&p_att);
    (x, p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::{Body, Vec3};

    #[test]
    fn still_window_gives_tilt_and_gyro_bias() {
        let cfg = AlignmentConfig::default();
        let truth = UnitQuaternion::from_euler_angles(0.1, -0.05, 0.0);
        let f = truth.inverse_transform_vector(&Vector3::new(0.0, 0.0, GRAVITY_MPS2));
        let mut al = Alignment::default();
        for k in 0..=200u64 {
            let imu = ImuSample {
                time: TimeUs(k * 1000),
                gyro_radps: Vec3::<Body>::new(0.01, -0.02, 0.005),
                accel_mps2: Vec3::from_raw(f),
            };
            al.push(&imu, &cfg);
        }
        let a = al.result();
        assert!(a.is_some_and(|a| a.tilt.angle_to(&truth) < 1e-4));
        assert!(a.is_some_and(|a| (a.gyro_bias_radps - Vector3::new(0.01, -0.02, 0.005)).norm() < 1e-6));
    }

    /// Levelled on a biased accelerometer, the tilt error is `A b` (module docs), and the initial
    /// covariance carries exactly that pair: `P_θb = σ_b² A`.
    #[test]
    fn a_gnss_start_correlates_the_tilt_error_with_the_accelerometer_bias() {
        let cfg = EskfConfig::default();
        let truth = UnitQuaternion::from_euler_angles(0.08, -0.05, 0.0);
        let bias = Vector3::new(0.05, -0.03, 0.02);
        let f = truth.inverse_transform_vector(&Vector3::new(0.0, 0.0, GRAVITY_MPS2)) + bias;
        let mut al = Alignment::default();
        for k in 0..=200u64 {
            let imu = ImuSample {
                time: TimeUs(k * 1000),
                gyro_radps: Vec3::zeros(),
                accel_mps2: Vec3::from_raw(f),
            };
            al.push(&imu, &cfg.alignment);
        }
        let aligned = al.result().expect("a still window");
        let fix = Odometry {
            time: TimeUs(200_000),
            source: OdometrySource::Gnss,
            position_m: Vec3::zeros(),
            position_std_m: 0.02,
            attitude: None,
            attitude_std_rad: 0.0,
            velocity_mps: Some(Vec3::zeros()),
            velocity_std_mps: 0.05,
        };
        let (x, p) = initial_state(&aligned, &fix, None, TimeUs(200_000), &cfg);
        let a = x.attitude.inverse_transform_vector(&Vector3::z()).cross_matrix() / GRAVITY_MPS2;
        // The true error δθ = Log(q̂⁻¹ q), tilt part (q has the estimate's zero yaw).
        let err = (x.attitude.inverse() * truth).scaled_axis();
        let predicted = a * bias;
        let up = x.attitude.inverse_transform_vector(&Vector3::z());
        let tilt = |v: Vector3<f32>| v - up * up.dot(&v);
        assert!((tilt(err) - tilt(predicted)).norm() < 2e-5, "{err:?} vs {predicted:?}");
        let var_b = cfg.initial.accel_bias_std_mps2 * cfg.initial.accel_bias_std_mps2;
        let cross = p.fixed_view::<3, 3>(IDX_ATTITUDE, IDX_ACCEL_BIAS).into_owned();
        assert!((cross - a * var_b).norm() < 1e-9);
        assert_eq!(cross.transpose(), p.fixed_view::<3, 3>(IDX_ACCEL_BIAS, IDX_ATTITUDE).into_owned());
        // Still a covariance: symmetric, with no negative eigenvalue.
        assert!((p - p.transpose()).norm() < 1e-12);
        let eig = p.cast::<f64>().symmetric_eigenvalues();
        assert!(eig.iter().all(|&l| l > -1e-12), "{eig:?}");
        // With MoCap attitude there is no alignment tilt, so no correlation.
        let mocap = Odometry {
            source: OdometrySource::MoCap,
            attitude: Some(crate::frames::Attitude(truth)),
            attitude_std_rad: 0.01,
            ..fix
        };
        let (_, p) = initial_state(&aligned, &mocap, None, TimeUs(200_000), &cfg);
        assert_eq!(p.fixed_view::<3, 3>(IDX_ATTITUDE, IDX_ACCEL_BIAS).norm(), 0.0);
    }

    #[test]
    fn a_moving_window_is_refused() {
        let cfg = AlignmentConfig::default();
        let mut al = Alignment::default();
        for k in 0..=200u64 {
            let w = if k % 2 == 0 { 0.5 } else { -0.5 };
            let imu = ImuSample {
                time: TimeUs(k * 1000),
                gyro_radps: Vec3::<Body>::new(w, 0.0, 0.0),
                accel_mps2: Vec3::new(0.0, 0.0, GRAVITY_MPS2),
            };
            al.push(&imu, &cfg);
        }
        assert!(al.result().is_none());
        assert_eq!(al.windows_rejected(), 1);
    }
}
