//! Position fixes from outside the vehicle: a motion-capture system (or a VIO) relayed over
//! MAVLink, the indoor position source of a vehicle on a real board, which has no simulator to
//! feed it.
//!
//! Two messages are taken, as PX4 and ArduPilot take them:
//!
//! - `ODOMETRY` with `frame_id` `MAV_FRAME_LOCAL_NED` or `MAV_FRAME_LOCAL_FRD`, `child_frame_id`
//!   `MAV_FRAME_BODY_FRD`, and `estimator_type` `MAV_ESTIMATOR_TYPE_MOCAP`, `_VISION` or `_VIO`
//!   (so the vehicle's own ODOMETRY telemetry, `_NAIVE`, is never taken back as a fix). Position
//!   and attitude are used; its velocity is not (the ESKF has its own from the IMU).
//! - `ATT_POS_MOCAP`: position and attitude in local NED.
//!
//! Conversion: NED → the core's ENU world (`x_e = y_n, y_n = x_n, z_u = -z_d`), FRD → FLU body
//! (`cyb_protocol::ned::attitude_from_ned_frd`).
//!
//! **Time.** `time_usec` is the sample time in *this vehicle's* clock (boot time, µs): a sender
//! with its own clock maps it with `TIMESYNC`, which the endpoint answers. `0` means "sampled on
//! arrival". A time ahead of the vehicle's clock, or more than [`MAX_AGE_US`] behind it, is
//! refused: a fix of the wrong clock would be fused at the wrong instant.
//!
//! **Noise.** The diagonal of `pose_covariance` when given (its first element not NaN): the
//! larger position variance and the larger attitude variance, as 1-σ; else (and always for
//! ATT_POS_MOCAP, which has no variances) [`DEFAULT_POSITION_STD_M`] and
//! [`DEFAULT_ATTITUDE_STD_RAD`], a MoCap system's.
//!
//! Every refusal is an outcome: counted, and said once per change of reason
//! (`crate::Endpoint`), never a panic.

use cyb_core::time::TimeUs;
use cyb_core::types::{Odometry, OdometrySource};
use cyb_protocol::dialect::{ATT_POS_MOCAP_DATA, MavEstimatorType, MavFrame, ODOMETRY_DATA};
use cyb_protocol::ned::{Ned, attitude_from_ned_frd};

/// The oldest fix taken [µs]: older ones are outside the ESKF's replay window anyway.
pub const MAX_AGE_US: u64 = 250_000;
/// 1-σ position noise of a fix without variances [m] (a MoCap system's).
pub const DEFAULT_POSITION_STD_M: f32 = 0.002;
/// 1-σ attitude noise of a fix without variances [rad] (about 0.5°).
pub const DEFAULT_ATTITUDE_STD_RAD: f32 = 0.0087;

/// Why a fix was not taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PoseRefusal {
    /// `frame_id` is not local NED or FRD.
    Frame,
    /// `child_frame_id` is not body FRD.
    ChildFrame,
    /// `estimator_type` is not MoCap, vision or VIO.
    EstimatorType,
    /// `time_usec` is ahead of the vehicle's clock.
    FromTheFuture,
    /// `time_usec` is more than [`MAX_AGE_US`] old.
    TooOld,
    /// A position, quaternion or variance is not finite, or the quaternion is zero.
    NotFinite,
    /// A variance is negative.
    NegativeVariance,
}

impl core::fmt::Display for PoseRefusal {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            PoseRefusal::Frame => "ODOMETRY frame_id must be MAV_FRAME_LOCAL_NED or MAV_FRAME_LOCAL_FRD",
            PoseRefusal::ChildFrame => "ODOMETRY child_frame_id must be MAV_FRAME_BODY_FRD",
            PoseRefusal::EstimatorType => "ODOMETRY estimator_type must be MOCAP, VISION or VIO",
            PoseRefusal::FromTheFuture => {
                "time_usec is ahead of the vehicle's clock: map it with TIMESYNC, or send 0"
            }
            PoseRefusal::TooOld => {
                "time_usec is over 250 ms behind the vehicle's clock: map it with TIMESYNC, or send 0"
            }
            PoseRefusal::NotFinite => "position, quaternion or covariance not finite (or a zero quaternion)",
            PoseRefusal::NegativeVariance => "pose_covariance has a negative variance",
        })
    }
}

/// The sample time of a fix stamped `time_usec` arriving at `now` (module docs).
fn sample_time(time_usec: u64, now: TimeUs) -> Result<TimeUs, PoseRefusal> {
    if time_usec == 0 {
        return Ok(now);
    }
    if time_usec > now.0 {
        return Err(PoseRefusal::FromTheFuture);
    }
    if now.0 - time_usec > MAX_AGE_US {
        return Err(PoseRefusal::TooOld);
    }
    Ok(TimeUs(time_usec))
}

/// A MoCap fix at `time` from a NED position and an NED/FRD quaternion `[w, x, y, z]`.
fn fix(
    time: TimeUs,
    ned_m: [f32; 3],
    q: [f32; 4],
    position_std_m: f32,
    attitude_std_rad: f32,
) -> Result<Odometry, PoseRefusal> {
    if !ned_m.iter().all(|x| x.is_finite()) {
        return Err(PoseRefusal::NotFinite);
    }
    let attitude = attitude_from_ned_frd(q).ok_or(PoseRefusal::NotFinite)?;
    Ok(Odometry {
        time,
        source: OdometrySource::MoCap,
        position_m: Ned(ned_m).to_world(),
        position_std_m,
        attitude: Some(attitude),
        attitude_std_rad,
        velocity_mps: None,
        velocity_std_mps: 0.0,
    })
}

/// The fix an `ODOMETRY` message carries, arriving at `now` (module docs).
pub fn from_odometry(m: &ODOMETRY_DATA, now: TimeUs) -> Result<Odometry, PoseRefusal> {
    if !matches!(m.frame_id, MavFrame::MAV_FRAME_LOCAL_NED | MavFrame::MAV_FRAME_LOCAL_FRD) {
        return Err(PoseRefusal::Frame);
    }
    if m.child_frame_id != MavFrame::MAV_FRAME_BODY_FRD {
        return Err(PoseRefusal::ChildFrame);
    }
    if !matches!(
        m.estimator_type,
        MavEstimatorType::MAV_ESTIMATOR_TYPE_MOCAP
            | MavEstimatorType::MAV_ESTIMATOR_TYPE_VISION
            | MavEstimatorType::MAV_ESTIMATOR_TYPE_VIO
    ) {
        return Err(PoseRefusal::EstimatorType);
    }
    let time = sample_time(m.time_usec, now)?;
    let (position_std_m, attitude_std_rad) = stds(&m.pose_covariance)?;
    fix(time, [m.x, m.y, m.z], m.q, position_std_m, attitude_std_rad)
}

/// The fix an `ATT_POS_MOCAP` message carries, arriving at `now` (module docs).
pub fn from_att_pos_mocap(m: &ATT_POS_MOCAP_DATA, now: TimeUs) -> Result<Odometry, PoseRefusal> {
    let time = sample_time(m.time_usec, now)?;
    fix(time, [m.x, m.y, m.z], m.q, DEFAULT_POSITION_STD_M, DEFAULT_ATTITUDE_STD_RAD)
}

/// The 1-σ position and attitude noise of a pose covariance (the upper-right triangle of a 6×6
/// matrix, row-major: the diagonal is at 0, 6, 11, 15, 18, 20); the defaults when its first
/// element is NaN ("unknown", as the standard says).
fn stds(triangle: &[f32; 21]) -> Result<(f32, f32), PoseRefusal> {
    if triangle[0].is_nan() {
        return Ok((DEFAULT_POSITION_STD_M, DEFAULT_ATTITUDE_STD_RAD));
    }
    let d = [triangle[0], triangle[6], triangle[11], triangle[15], triangle[18], triangle[20]];
    if !d.iter().all(|x| x.is_finite()) {
        return Err(PoseRefusal::NotFinite);
    }
    if d.iter().any(|x| *x < 0.0) {
        return Err(PoseRefusal::NegativeVariance);
    }
    let position_var = d[0].max(d[1]).max(d[2]);
    let attitude_var = d[3].max(d[4]).max(d[5]);
    Ok((libm::sqrtf(position_var), libm::sqrtf(attitude_var)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use cyb_protocol::ned::quaternion_ned_frd;

    fn odometry(time_usec: u64) -> ODOMETRY_DATA {
        let mut pose_covariance = [0.0; 21];
        pose_covariance[0] = f32::NAN;
        ODOMETRY_DATA {
            time_usec,
            x: 1.0,
            y: 2.0,
            z: -3.0,
            q: [1.0, 0.0, 0.0, 0.0],
            pose_covariance,
            frame_id: MavFrame::MAV_FRAME_LOCAL_NED,
            child_frame_id: MavFrame::MAV_FRAME_BODY_FRD,
            estimator_type: MavEstimatorType::MAV_ESTIMATOR_TYPE_MOCAP,
            ..ODOMETRY_DATA::default()
        }
    }

    /// NED (1, 2, -3) is ENU (2, 1, 3); the identity NED/FRD attitude faces north, which is a yaw
    /// of +90° from east in ENU/FLU, level.
    #[test]
    fn an_ned_fix_is_converted_to_the_enu_world() {
        let f = from_odometry(&odometry(0), TimeUs(5_000)).unwrap();
        assert_eq!(f.time, TimeUs(5_000), "0 is 'on arrival'");
        assert_eq!((f.position_m.x(), f.position_m.y(), f.position_m.z()), (2.0, 1.0, 3.0));
        let a = f.attitude.unwrap();
        assert!((a.yaw_rad() - core::f32::consts::FRAC_PI_2).abs() < 1e-6, "{}", a.yaw_rad());
        assert!(a.tilt_rad() < 1e-6);
        assert_eq!(
            (f.position_std_m, f.attitude_std_rad),
            (DEFAULT_POSITION_STD_M, DEFAULT_ATTITUDE_STD_RAD)
        );
        assert_eq!(f.velocity_mps, None);
    }

    /// Any attitude survives the trip through the NED/FRD quaternion the telemetry sends.
    #[test]
    fn the_attitude_round_trips_through_the_ned_quaternion() {
        let a = cyb_core::frames::Attitude::from_euler_rad(0.3, -0.2, 2.5);
        let mut m = odometry(0);
        m.q = quaternion_ned_frd(&a);
        let got = from_odometry(&m, TimeUs(1)).unwrap().attitude.unwrap();
        let err = (got.matrix() - a.matrix()).abs().max();
        assert!(err < 1e-5, "{err}");
    }

    #[test]
    fn the_sample_time_is_checked_against_the_vehicle_s_clock() {
        let now = TimeUs(1_000_000);
        assert_eq!(from_odometry(&odometry(995_000), now).unwrap().time, TimeUs(995_000));
        assert_eq!(from_odometry(&odometry(1_000_001), now), Err(PoseRefusal::FromTheFuture));
        assert_eq!(from_odometry(&odometry(1_000_000 - MAX_AGE_US - 1), now), Err(PoseRefusal::TooOld));
        assert!(from_odometry(&odometry(1_000_000 - MAX_AGE_US), now).is_ok());
    }

    #[test]
    fn variances_become_standard_deviations() {
        let mut m = odometry(0);
        m.pose_covariance = [0.0; 21];
        m.pose_covariance[0] = 1e-6;
        m.pose_covariance[6] = 4e-6;
        m.pose_covariance[11] = 1e-6;
        m.pose_covariance[15] = 1e-4;
        let f = from_odometry(&m, TimeUs(1)).unwrap();
        assert!((f.position_std_m - 0.002).abs() < 1e-7, "{}", f.position_std_m);
        assert!((f.attitude_std_rad - 0.01).abs() < 1e-7, "{}", f.attitude_std_rad);
        m.pose_covariance[18] = -1.0;
        assert_eq!(from_odometry(&m, TimeUs(1)), Err(PoseRefusal::NegativeVariance));
        m.pose_covariance[18] = f32::INFINITY;
        assert_eq!(from_odometry(&m, TimeUs(1)), Err(PoseRefusal::NotFinite));
    }

    /// The vehicle's own ODOMETRY telemetry (estimator type NAIVE), other frames and broken
    /// numbers are refused, each with its reason.
    #[test]
    fn what_is_not_a_mocap_fix_is_refused_with_its_reason() {
        let now = TimeUs(10);
        let mut m = odometry(0);
        m.estimator_type = MavEstimatorType::MAV_ESTIMATOR_TYPE_NAIVE;
        assert_eq!(from_odometry(&m, now), Err(PoseRefusal::EstimatorType));
        let mut m = odometry(0);
        m.frame_id = MavFrame::MAV_FRAME_GLOBAL;
        assert_eq!(from_odometry(&m, now), Err(PoseRefusal::Frame));
        let mut m = odometry(0);
        m.child_frame_id = MavFrame::MAV_FRAME_LOCAL_NED;
        assert_eq!(from_odometry(&m, now), Err(PoseRefusal::ChildFrame));
        let mut m = odometry(0);
        m.x = f32::NAN;
        assert_eq!(from_odometry(&m, now), Err(PoseRefusal::NotFinite));
        let mut m = odometry(0);
        m.q = [0.0; 4];
        assert_eq!(from_odometry(&m, now), Err(PoseRefusal::NotFinite));
    }

    #[test]
    fn att_pos_mocap_is_taken_with_the_default_noise() {
        let m = ATT_POS_MOCAP_DATA {
            time_usec: 0,
            q: [1.0, 0.0, 0.0, 0.0],
            x: 0.5,
            y: 0.0,
            z: -1.0,
            ..Default::default()
        };
        let f = from_att_pos_mocap(&m, TimeUs(7)).unwrap();
        assert_eq!((f.position_m.x(), f.position_m.y(), f.position_m.z()), (0.0, 0.5, 1.0));
        assert_eq!(f.position_std_m, DEFAULT_POSITION_STD_M);
    }
}
