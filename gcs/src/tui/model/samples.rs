//! One sample of each history, taken from one telemetry message.
//!
//! Frames are the wire's: positions and velocities local NED (x north, y east, z down), body
//! vectors FRD. Times are the vehicle's clock, seconds since its boot, so gaps in the link show
//! as gaps in time rather than as compressed history.

use cyb_protocol::dialect::{
    ACTUATOR_OUTPUT_STATUS_DATA, CYB_CONTROLLER_STATUS_DATA, CYB_ESTIMATOR_STATUS_DATA,
    CYB_TRAJECTORY_PROGRESS_DATA, CybSourceHealth, CybTrajectoryState, LOCAL_POSITION_NED_DATA,
    POSITION_TARGET_LOCAL_NED_DATA,
};

/// The most rotors shown.
pub const MAX_ROTORS: usize = 8;

/// Milliseconds since boot to seconds.
fn seconds_ms(ms: u32) -> f64 {
    f64::from(ms) * 1e-3
}

/// Microseconds since boot to seconds.
fn seconds_us(us: u64) -> f64 {
    us as f64 * 1e-6
}

fn norm(v: [f32; 3]) -> f32 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// The estimate (LOCAL_POSITION_NED).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionSample {
    /// Vehicle time [s since boot].
    pub time_s: f64,
    /// Position, local NED [m].
    pub position_ned_m: [f32; 3],
    /// Velocity, local NED [m/s].
    pub velocity_ned_mps: [f32; 3],
}

impl PositionSample {
    /// Speed, the norm of the velocity [m/s].
    pub fn speed_mps(&self) -> f32 {
        norm(self.velocity_ned_mps)
    }
}

impl From<&LOCAL_POSITION_NED_DATA> for PositionSample {
    fn from(m: &LOCAL_POSITION_NED_DATA) -> Self {
        Self {
            time_s: seconds_ms(m.time_boot_ms),
            position_ned_m: [m.x, m.y, m.z],
            velocity_ned_mps: [m.vx, m.vy, m.vz],
        }
    }
}

/// The reference the outer loop flies (POSITION_TARGET_LOCAL_NED).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferenceSample {
    /// Vehicle time [s since boot].
    pub time_s: f64,
    /// Reference position, local NED [m].
    pub position_ned_m: [f32; 3],
    /// Reference velocity, local NED [m/s].
    pub velocity_ned_mps: [f32; 3],
}

impl From<&POSITION_TARGET_LOCAL_NED_DATA> for ReferenceSample {
    fn from(m: &POSITION_TARGET_LOCAL_NED_DATA) -> Self {
        Self {
            time_s: seconds_ms(m.time_boot_ms),
            position_ned_m: [m.x, m.y, m.z],
            velocity_ned_mps: [m.vx, m.vy, m.vz],
        }
    }
}

/// The outer loop's figures (CYB_CONTROLLER_STATUS).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerSample {
    /// Vehicle time [s since boot].
    pub time_s: f64,
    /// Distance from the estimate to the reference [m].
    pub tracking_error_m: f32,
    /// Duration of the outer-loop update [µs]; 0 when not measured.
    pub solve_time_us: u32,
    /// Solver iterations (0 for controllers without a solver).
    pub iterations: u8,
}

impl From<&CYB_CONTROLLER_STATUS_DATA> for ControllerSample {
    fn from(m: &CYB_CONTROLLER_STATUS_DATA) -> Self {
        Self {
            time_s: seconds_ms(m.time_boot_ms),
            tracking_error_m: m.tracking_error,
            solve_time_us: m.solve_time_us,
            iterations: m.iterations,
        }
    }
}

/// The estimator's internals (CYB_ESTIMATOR_STATUS). The 1σ are NaN without a covariance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EstimatorSample {
    /// Vehicle time [s since boot].
    pub time_s: f64,
    /// Initialised and healthy.
    pub healthy: bool,
    /// Inputs fresh and passing their gates.
    pub sources: CybSourceHealth,
    /// 1σ of the position, NED [m].
    pub std_position_ned_m: [f32; 3],
    /// 1σ of the velocity, NED [m/s].
    pub std_velocity_ned_mps: [f32; 3],
    /// 1σ of the attitude error, FRD [rad].
    pub std_attitude_frd_rad: [f32; 3],
    /// 1σ of the accelerometer bias, FRD [m/s²].
    pub std_accel_bias_frd_mps2: [f32; 3],
    /// 1σ of the gyroscope bias, FRD [rad/s].
    pub std_gyro_bias_frd_radps: [f32; 3],
    /// Gyroscope bias, FRD [rad/s].
    pub gyro_bias_frd_radps: [f32; 3],
    /// Accelerometer bias, FRD [m/s²].
    pub accel_bias_frd_mps2: [f32; 3],
    /// Last innovation test ratios of the MoCap, GNSS, barometer and magnetometer updates (above
    /// 1: rejected; NaN: none yet).
    pub test_ratio: [f32; 4],
    /// Position fixes applied since boot.
    pub position_applied: u32,
    /// Position fixes rejected by the gate since boot.
    pub position_rejected: u32,
    /// Barometer samples rejected since boot.
    pub baro_rejected: u32,
    /// Magnetometer samples rejected since boot.
    pub mag_rejected: u32,
}

impl From<&CYB_ESTIMATOR_STATUS_DATA> for EstimatorSample {
    fn from(m: &CYB_ESTIMATOR_STATUS_DATA) -> Self {
        let s = &m.std_dev;
        let three = |i: usize| [s[i], s[i + 1], s[i + 2]];
        Self {
            time_s: seconds_ms(m.time_boot_ms),
            healthy: m.healthy != 0,
            sources: m.source_health,
            std_position_ned_m: three(0),
            std_velocity_ned_mps: three(3),
            std_attitude_frd_rad: three(6),
            std_accel_bias_frd_mps2: three(9),
            std_gyro_bias_frd_radps: three(12),
            gyro_bias_frd_radps: m.gyro_bias,
            accel_bias_frd_mps2: m.accel_bias,
            test_ratio: m.test_ratio,
            position_applied: m.position_applied,
            position_rejected: m.position_rejected,
            baro_rejected: m.baro_rejected,
            mag_rejected: m.mag_rejected,
        }
    }
}

/// Rotor commands (ACTUATOR_OUTPUT_STATUS), 0..1, in the order of the active outputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CommandSample {
    /// Vehicle time [s since boot].
    pub time_s: f64,
    /// Rotors reported (the active outputs, at most [`MAX_ROTORS`]).
    pub count: usize,
    /// Their commands, 0..1; the first `count` are meaningful.
    pub command: [f32; MAX_ROTORS],
}

impl From<&ACTUATOR_OUTPUT_STATUS_DATA> for CommandSample {
    fn from(m: &ACTUATOR_OUTPUT_STATUS_DATA) -> Self {
        let mut command = [0.0; MAX_ROTORS];
        let mut count = 0;
        for (i, &c) in m.actuator.iter().enumerate() {
            if count < MAX_ROTORS && m.active & (1 << i) != 0 {
                command[count] = c;
                count += 1;
            }
        }
        Self { time_s: seconds_us(m.time_usec), count, command }
    }
}

impl CommandSample {
    /// The meaningful commands.
    pub fn commands(&self) -> &[f32] {
        &self.command[..self.count]
    }
}

/// Rotor speeds (ESC_STATUS), merged over the messages that report four ESCs each.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RpmSample {
    /// Vehicle time [s since boot].
    pub time_s: f64,
    /// Rotors reported so far (the highest ESC index heard, plus one).
    pub count: usize,
    /// Their speeds [rpm]; the first `count` are meaningful.
    pub rpm: [i32; MAX_ROTORS],
}

impl RpmSample {
    /// `previous` with the four speeds of the ESCs from `first` on replaced, at `time_us`.
    pub fn merged(previous: Option<&RpmSample>, time_us: u64, first: u8, rpm: [i32; 4]) -> Self {
        let mut s = previous.copied().unwrap_or(Self { time_s: 0.0, count: 0, rpm: [0; MAX_ROTORS] });
        s.time_s = seconds_us(time_us);
        for (k, &r) in rpm.iter().enumerate() {
            let i = usize::from(first) + k;
            if i < MAX_ROTORS {
                s.rpm[i] = r;
                s.count = s.count.max(i + 1);
            }
        }
        s
    }

    /// The meaningful speeds [rpm].
    pub fn speeds(&self) -> &[i32] {
        &self.rpm[..self.count]
    }
}

/// The loaded trajectory (CYB_TRAJECTORY_PROGRESS).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProgressSample {
    /// Vehicle time [s since boot].
    pub time_s: f64,
    /// Upload id (0 when none or built onboard).
    pub trajectory_id: u32,
    /// State of the trajectory slot.
    pub state: CybTrajectoryState,
    /// Segment being flown, from 0.
    pub segment: u16,
    /// Segments of the trajectory.
    pub segment_count: u16,
    /// Time along the trajectory [s].
    pub along_s: f32,
    /// Its duration [s].
    pub duration_s: f32,
}

impl ProgressSample {
    /// The fraction flown, 0..1 (0 for a trajectory of no duration).
    pub fn fraction(&self) -> f64 {
        let f = f64::from(self.along_s / self.duration_s);
        // NaN and ±∞ (a bad message, or no duration) count as no progress.
        if self.duration_s > 0.0 && f.is_finite() { f.clamp(0.0, 1.0) } else { 0.0 }
    }
}

impl From<&CYB_TRAJECTORY_PROGRESS_DATA> for ProgressSample {
    fn from(m: &CYB_TRAJECTORY_PROGRESS_DATA) -> Self {
        Self {
            time_s: seconds_ms(m.time_boot_ms),
            trajectory_id: m.trajectory_id,
            state: m.state,
            segment: m.segment,
            segment_count: m.segment_count,
            along_s: m.time,
            duration_s: m.duration,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_follow_the_active_outputs_and_speeds_merge_by_esc_index() {
        let mut actuator = [0.0; 32];
        actuator[..5].copy_from_slice(&[0.1, 0.2, 0.3, 0.4, 0.9]);
        let m = ACTUATOR_OUTPUT_STATUS_DATA { time_usec: 2_500_000, active: 0b1111, actuator };
        let c = CommandSample::from(&m);
        assert_eq!((c.time_s, c.commands()), (2.5, &[0.1, 0.2, 0.3, 0.4][..]));

        let a = RpmSample::merged(None, 1_000_000, 0, [100, 200, 300, 400]);
        let b = RpmSample::merged(Some(&a), 2_000_000, 4, [500, 600, 700, 800]);
        assert_eq!(a.speeds(), [100, 200, 300, 400]);
        assert_eq!(b.speeds(), [100, 200, 300, 400, 500, 600, 700, 800]);
        assert_eq!(b.time_s, 2.0);
    }

    #[test]
    fn the_estimator_sigmas_are_split_in_the_documented_order() {
        let mut std_dev = [0.0; 15];
        for (i, s) in std_dev.iter_mut().enumerate() {
            *s = i as f32;
        }
        let e =
            EstimatorSample::from(&CYB_ESTIMATOR_STATUS_DATA { std_dev, healthy: 1, ..Default::default() });
        assert_eq!(e.std_position_ned_m, [0.0, 1.0, 2.0]);
        assert_eq!(e.std_velocity_ned_mps, [3.0, 4.0, 5.0]);
        assert_eq!(e.std_attitude_frd_rad, [6.0, 7.0, 8.0]);
        assert_eq!(e.std_accel_bias_frd_mps2, [9.0, 10.0, 11.0]);
        assert_eq!(e.std_gyro_bias_frd_radps, [12.0, 13.0, 14.0]);
        assert!(e.healthy);
    }
}
