//! # cyb-pil-protocol: the processor-in-the-loop link
//!
//! The host (`cyb-sitl fly --pil`) drives the flight stack that runs on the emulated Cortex-M7
//! (`cyb-pil-fw`) over a UART, in lockstep: the host sends one [`Request`], the firmware answers it
//! with exactly one [`Reply`], and nothing else crosses the link. The firmware's clock is the time
//! in the requests; it never reads a timer.
//!
//! ## Framing
//!
//! Every message is [postcard]-encoded and wrapped in one COBS frame ending in a `0x00` byte
//! ([`encode`], [`Decoder`]). The link is a socket chardev (lossless and ordered), so a frame needs
//! no checksum; COBS gives the boundaries, so a reader that starts mid-stream (or after a byte the
//! firmware printed on a panic) finds the next frame. The layout of every message is fixed by
//! [`VERSION`], which the firmware states in its [`Reply::Hello`]: a host refuses any other.
//!
//! ## A flight
//!
//! 1. [`Request::Hello`] → [`Reply::Hello`] (version, frame size).
//! 2. [`Request::StageParams`] (any number of times, [`PARAMS_PER_MESSAGE`] values each) →
//!    [`Reply::Ack`]: parameter values laid over the reference vehicle's table, by index.
//! 3. [`Request::Configure`] → [`Reply::Ack`]: the staged values are committed as one (the table's
//!    consistency check) and the flight stack is built from the table: selection, stack
//!    configuration over the fly mode's base, and the ESKF's configuration.
//! 4. [`Request::ClearTrajectory`], one [`Request::PushSegment`] per polynomial segment, then
//!    [`Request::LoadTrajectory`], each → [`Reply::Ack`].
//! 5. Per physics step, [`Request::Step`] (the time, every sample due, whether to arm and start the
//!    loaded trajectory, whether to send the covariance) → [`Reply::Stepped`] (the rotor commands
//!    and what the host's report reads from the stack).
//! 6. [`Request::Summary`] → [`Reply::Summary`]: the counters and the failsafe history.
//!
//! Any request the firmware cannot act on gets [`Reply::Refused`], saying why; it changes nothing.
//!
//! Every value keeps the unit of the core type it carries (suffixes as in `cyb_core`); times are
//! microseconds since boot ([`TimeUs`]). The conversions to and from the core types are lossless
//! (`f32` bits pass unchanged), so the firmware's stack sees exactly what the SITL's sees.

#![no_std]

use cyb_core::frames::{Attitude, Vec3};
use cyb_core::scheduler::FlightStack;
use cyb_core::time::TimeUs;
use cyb_core::types::{
    BaroSample, BatterySample, ImuBias, ImuSample, MAX_ROTORS, MagSample, Odometry, OdometrySource,
    RotorFeedback, VehicleState,
};

pub mod serve;

/// The bounded vectors the messages hold.
pub use heapless;
use nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector4};
use serde::{Deserialize, Serialize};

/// The layout of every message, and what the firmware serves besides (2: its MAVLink endpoint on
/// UART1); bumped on any change to them.
pub const VERSION: u16 = 2;

/// The largest encoded frame either side sends or accepts [bytes], COBS overhead and terminator
/// included.
pub const MAX_FRAME_BYTES: usize = 2048;

/// Samples one [`Step`] carries at most (a physics step delivers one of each sensor at most).
pub const MAX_SAMPLES: usize = 16;

/// Parameter values per [`Request::StageParams`].
pub const PARAMS_PER_MESSAGE: usize = 32;

/// Failsafe events a [`Summary`] carries at most (the stack keeps fewer).
pub const MAX_FAILSAFES: usize = 16;

/// Dimension of the ESKF's error state (the covariance is this square).
pub const ERROR_STATE_DIM: usize = 15;

/// What the host asks (module docs give the order).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[allow(clippy::large_enum_variant, reason = "no heap to box in: one message is decoded at a time")]
pub enum Request {
    /// Who are you: answered with [`Reply::Hello`], in any state.
    Hello,
    /// Parameter values to lay over the reference table at [`Request::Configure`].
    StageParams(heapless::Vec<ParamValue, PARAMS_PER_MESSAGE>),
    /// Commit the staged values and build the flight stack (a new one, disarmed).
    Configure {
        /// `StackConfig::emulate_solve_delay` (not a parameter): hold each MPC command back by
        /// its solve time, as the host's SITL does.
        emulate_solve_delay: bool,
    },
    /// Empty the trajectory being assembled.
    ClearTrajectory,
    /// Append a segment to the trajectory being assembled.
    PushSegment(Segment),
    /// Hand the assembled trajectory to the stack.
    LoadTrajectory,
    /// One physics step.
    Step(Step),
    /// The counters and failsafes for the report.
    Summary,
}

/// One parameter value, by its index in the table (`cyb_params::ParamId::index`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParamValue {
    /// Index in the table.
    pub index: u16,
    /// The value, in the parameter's unit.
    pub value: f32,
}

/// One polynomial segment (`cyb_core::trajectory::PolySegment`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// Duration [s].
    pub duration_s: f32,
    /// `coeffs[axis][k]` multiplies `τ^k`; axes x, y, z [m], yaw [rad].
    pub coeffs: [[f32; 8]; 4],
}

/// One physics step's inputs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Step {
    /// The time of the step [µs since boot]: the stack ticks at it.
    pub time_us: u64,
    /// Every sample due at this step, in the order the simulator produced them.
    pub samples: heapless::Vec<Sample, MAX_SAMPLES>,
    /// Arm and start the loaded trajectory before the tick ([`StepReply::started`] says how it went).
    pub arm_and_start: bool,
    /// Send the ESKF's covariance in the reply.
    pub covariance: bool,
}

/// One sensor sample, as the stack takes it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Sample {
    /// [`ImuSample`].
    Imu {
        /// Sample time, from the step's [µs].
        dt_us: i64,
        /// Body rate, body FLU [rad/s].
        gyro_radps: [f32; 3],
        /// Specific force, body FLU [m/s²].
        accel_mps2: [f32; 3],
    },
    /// [`BaroSample`].
    Baro {
        /// Sample time, from the step's [µs].
        dt_us: i64,
        /// Altitude above the origin [m].
        altitude_m: f32,
    },
    /// [`MagSample`].
    Mag {
        /// Sample time, from the step's [µs].
        dt_us: i64,
        /// Field, body FLU [gauss].
        field_gauss: [f32; 3],
    },
    /// [`RotorFeedback`] (eRPM telemetry).
    Rotors {
        /// Sample time, from the step's [µs].
        dt_us: i64,
        /// Rotor speeds [rad/s], the trailing zeros (rotors the vehicle does not have) left out.
        speed_radps: heapless::Vec<f32, MAX_ROTORS>,
    },
    /// [`BatterySample`].
    Battery {
        /// Sample time, from the step's [µs].
        dt_us: i64,
        /// Pack voltage [V].
        voltage_v: f32,
        /// Current [A].
        current_a: f32,
        /// Charge used [mAh].
        consumed_mah: f32,
    },
    /// [`Odometry`]: a MoCap pose or a GNSS fix (already in the world frame).
    Odometry(Fix),
    /// The simulator's true state and IMU biases, for the `truth` estimator.
    Truth(Truth),
}

/// The true state ([`VehicleState`]) and IMU biases ([`ImuBias`]) the `truth` estimator takes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Truth {
    /// State time, from the step's [µs].
    pub dt_us: i64,
    /// Position, world ENU [m].
    pub position_m: [f32; 3],
    /// Velocity, world ENU [m/s].
    pub velocity_mps: [f32; 3],
    /// Attitude quaternion as `[i, j, k, w]`.
    pub attitude: [f32; 4],
    /// Body rate, body FLU [rad/s].
    pub body_rate_radps: [f32; 3],
    /// Acceleration, world ENU [m/s²].
    pub acceleration_mps2: [f32; 3],
    /// Gyro bias, body [rad/s].
    pub gyro_bias_radps: [f32; 3],
    /// Accelerometer bias, body [m/s²].
    pub accel_bias_mps2: [f32; 3],
}

/// A position fix ([`Odometry`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fix {
    /// Sample time, from the step's [µs].
    pub dt_us: i64,
    /// `true` for GNSS, `false` for motion capture.
    pub gnss: bool,
    /// Position, world ENU [m].
    pub position_m: [f32; 3],
    /// 1-σ position noise [m].
    pub position_std_m: f32,
    /// Attitude quaternion as `[i, j, k, w]`, when the source measures it.
    pub attitude: Option<[f32; 4]>,
    /// 1-σ attitude noise [rad].
    pub attitude_std_rad: f32,
    /// Velocity, world ENU [m/s], when the source measures it.
    pub velocity_mps: Option<[f32; 3]>,
    /// 1-σ velocity noise [m/s].
    pub velocity_std_mps: f32,
}

/// What the firmware answers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[allow(clippy::large_enum_variant, reason = "no heap to box in: one message is encoded at a time")]
pub enum Reply {
    /// The answer to [`Request::Hello`].
    Hello {
        /// The firmware's [`VERSION`].
        version: u16,
        /// The firmware's [`MAX_FRAME_BYTES`].
        max_frame_bytes: u16,
    },
    /// Done.
    Ack,
    /// Not done, and nothing changed.
    Refused(Refusal),
    /// The answer to [`Request::Step`].
    Stepped(StepReply),
    /// The answer to [`Request::Summary`].
    Summary(Summary),
}

/// Why the firmware did not act on a request.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Refusal {
    /// The frame did not decode as a [`Request`] of this [`VERSION`].
    Malformed,
    /// No parameter has this index.
    UnknownParam(u16),
    /// The parameter's value is out of its range (the index).
    BadValue(u16),
    /// The staged values conflict with each other (the parameter blamed).
    Conflict(u16),
    /// The stack cannot be built from the table.
    Stack,
    /// The request needs a configured stack: send [`Request::Configure`] first.
    NotConfigured,
    /// The segment cannot be appended (invalid, or the trajectory is full); its index.
    Segment(u16),
    /// The stack refused the trajectory (it is flying one).
    Trajectory,
}

impl core::fmt::Display for Refusal {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Refusal::Malformed => write!(f, "the request did not decode (protocol version {VERSION})"),
            Refusal::UnknownParam(i) => write!(f, "no parameter has index {i}"),
            Refusal::BadValue(i) => write!(f, "the value of parameter {i} is out of its range"),
            Refusal::Conflict(i) => write!(f, "the parameter values conflict (parameter {i} blamed)"),
            Refusal::Stack => write!(f, "the flight stack cannot be built from the parameters"),
            Refusal::NotConfigured => write!(f, "no flight stack yet (configure first)"),
            Refusal::Segment(i) => write!(f, "trajectory segment {i} refused (invalid, or too many)"),
            Refusal::Trajectory => write!(f, "the stack refused the trajectory"),
        }
    }
}

/// One physics step's outputs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepReply {
    /// The commands' time [µs].
    pub time_us: u64,
    /// Rotor throttles, normalised to `[0, 1]`.
    pub throttle: [f32; MAX_ROTORS],
    /// The commands' armed flag.
    pub armed: bool,
    /// When [`Step::arm_and_start`] asked: whether both the arm and the trajectory start were
    /// accepted.
    pub started: Option<bool>,
    /// The flight mode after the tick, as its index in `FlightMode::ALL`.
    pub mode: u8,
    /// The estimate after the tick, when the estimator has one.
    pub estimate: Option<Estimate>,
    /// The ESKF's error-state covariance, when [`Step::covariance`] asked and the ESKF flies.
    pub covariance: Option<[[f32; ERROR_STATE_DIM]; ERROR_STATE_DIM]>,
    /// The controllers' tracking error (the estimate's distance to the reference [m]) while the
    /// loaded trajectory flies.
    pub tracking_error_m: Option<f32>,
    /// The MPC outer loop's last solve, when an MPC flies.
    pub mpc: Option<MpcStatus>,
}

/// The estimate ([`cyb_core::types::VehicleState`]) and the ESKF's biases.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// Position, world ENU [m].
    pub position_m: [f32; 3],
    /// Velocity, world ENU [m/s].
    pub velocity_mps: [f32; 3],
    /// Attitude quaternion as `[i, j, k, w]`.
    pub attitude: [f32; 4],
    /// Accelerometer bias, body [m/s²] (zero unless the ESKF flies).
    pub accel_bias_mps2: [f32; 3],
    /// Gyro bias, body [rad/s] (zero unless the ESKF flies).
    pub gyro_bias_radps: [f32; 3],
}

/// The MPC's last solve (`cyb_core::control::mpc::SolveReport`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MpcStatus {
    /// Solves so far.
    pub solves: u32,
    /// How the last ended, as its index: converged, iteration limit, diverged, non-finite, singular.
    pub status: u8,
    /// Its Gauss–Newton iterations.
    pub iterations: u8,
    /// The cost of the plan kept.
    pub cost: f32,
    /// The KKT residual at the last linearisation.
    pub kkt: f32,
}

/// The counters and failsafes the report reads at the end of a flight.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Flights completed (armed, flown, landed and disarmed).
    pub completed_flights: u32,
    /// The flight mode, as its index in `FlightMode::ALL`.
    pub mode: u8,
    /// The geometric gains: 0 the standard set, 1 the agile set, 2 another.
    pub gain_set: u8,
    /// INDI's counters, when INDI flies.
    pub indi: Option<IndiCounts>,
    /// Odometry outcomes: applied, rejected, ignored, not initialised.
    pub odometry: [u32; 4],
    /// Barometer outcomes: applied, rejected.
    pub baro: [u32; 2],
    /// Magnetometer outcomes: applied, rejected.
    pub mag: [u32; 2],
    /// Outer steps served by a fallback.
    pub outer_fallbacks: u32,
    /// Inner steps that fell back.
    pub inner_fallbacks: u32,
    /// Allocations that hit a rotor limit.
    pub saturated_allocations: u32,
    /// The failsafes raised, oldest first.
    pub failsafes: heapless::Vec<Failsafe, MAX_FAILSAFES>,
}

/// INDI's counters (`cyb_core::control::inner::IndiStatus`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct IndiCounts {
    /// Ticks run.
    pub ticks: u32,
    /// Ticks on the motor model's rotor speeds.
    pub model_ticks: u32,
    /// Ticks on the floor.
    pub ground_ticks: u32,
    /// Overruns.
    pub overruns: u32,
    /// Clipped torque increments.
    pub clipped_increments: u32,
    /// Clipped thrust corrections.
    pub clipped_thrust: u32,
}

/// One failsafe raised (`cyb_core::supervisor::failsafe::FailsafeEvent`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Failsafe {
    /// When [µs].
    pub time_us: u64,
    /// Why, as its index in `FailsafeKind::ALL`.
    pub kind: u8,
    /// What the vehicle does: 0 none, 1 hold, 2 land, 3 descend, 4 disarm.
    pub action: u8,
    /// The value that crossed its bound.
    pub value: f32,
}

/// Why a frame could not be encoded or decoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameError {
    /// The message does not fit [`MAX_FRAME_BYTES`].
    TooLong,
    /// The frame is not a message of this [`VERSION`].
    Malformed,
}

/// Encodes `message` as one COBS frame (terminator included) into `buf`; returns the frame.
pub fn encode<'a, T: Serialize>(message: &T, buf: &'a mut [u8]) -> Result<&'a mut [u8], FrameError> {
    postcard::to_slice_cobs(message, buf).map_err(|_| FrameError::TooLong)
}

/// A frame reassembler: push the bytes received, take the messages they complete.
pub struct Decoder {
    buf: [u8; MAX_FRAME_BYTES],
    len: usize,
    overflowed: bool,
}

impl Default for Decoder {
    fn default() -> Self {
        Self::new()
    }
}

impl Decoder {
    /// An empty decoder.
    pub const fn new() -> Self {
        Self { buf: [0; MAX_FRAME_BYTES], len: 0, overflowed: false }
    }

    /// Takes one received byte; at a frame's end returns its message (or why it is not one). A
    /// frame longer than [`MAX_FRAME_BYTES`] is dropped whole and reported at its end.
    pub fn push<T: for<'de> Deserialize<'de>>(&mut self, byte: u8) -> Option<Result<T, FrameError>> {
        if byte != 0 {
            match self.buf.get_mut(self.len) {
                Some(slot) => {
                    *slot = byte;
                    self.len += 1;
                }
                None => self.overflowed = true,
            }
            return None;
        }
        let (len, overflowed) = (self.len, self.overflowed);
        self.len = 0;
        self.overflowed = false;
        if overflowed {
            return Some(Err(FrameError::TooLong));
        }
        if len == 0 {
            // A lone terminator (a resynchronisation byte) is no frame.
            return None;
        }
        let frame = self.buf.get_mut(..len)?;
        Some(postcard::from_bytes_cobs(frame).map_err(|_| FrameError::Malformed))
    }
}

pub(crate) fn v3<F: cyb_core::frames::Frame>(v: &Vec3<F>) -> [f32; 3] {
    let r = v.raw();
    [r.x, r.y, r.z]
}

pub(crate) fn quat(a: &Attitude) -> [f32; 4] {
    let c = a.0.quaternion().coords;
    [c.x, c.y, c.z, c.w]
}

fn attitude(q: &[f32; 4]) -> Attitude {
    // The components are the sender's unit quaternion, bit for bit.
    Attitude(UnitQuaternion::new_unchecked(Quaternion::from(Vector4::new(q[0], q[1], q[2], q[3]))))
}

fn vec3<F: cyb_core::frames::Frame>(v: &[f32; 3]) -> Vec3<F> {
    Vec3::from_raw(Vector3::new(v[0], v[1], v[2]))
}

/// `time` as an offset from `now` (wrapping, so any pair converts back exactly).
fn offset(time: TimeUs, now: TimeUs) -> i64 {
    time.0.wrapping_sub(now.0) as i64
}

/// The time `dt_us` after `now` (the inverse of [`offset`]).
fn at(now: TimeUs, dt_us: i64) -> TimeUs {
    TimeUs(now.0.wrapping_add(dt_us as u64))
}

impl Fix {
    /// The wire form of `o`, delivered at `now`.
    pub fn of(o: &Odometry, now: TimeUs) -> Self {
        Self {
            dt_us: offset(o.time, now),
            gnss: match o.source {
                OdometrySource::MoCap => false,
                OdometrySource::Gnss => true,
            },
            position_m: v3(&o.position_m),
            position_std_m: o.position_std_m,
            attitude: o.attitude.as_ref().map(quat),
            attitude_std_rad: o.attitude_std_rad,
            velocity_mps: o.velocity_mps.as_ref().map(v3),
            velocity_std_mps: o.velocity_std_mps,
        }
    }

    /// The core's form, delivered at `now`.
    pub fn to_core(&self, now: TimeUs) -> Odometry {
        Odometry {
            time: at(now, self.dt_us),
            source: if self.gnss { OdometrySource::Gnss } else { OdometrySource::MoCap },
            position_m: vec3(&self.position_m),
            position_std_m: self.position_std_m,
            attitude: self.attitude.as_ref().map(attitude),
            attitude_std_rad: self.attitude_std_rad,
            velocity_mps: self.velocity_mps.as_ref().map(vec3),
            velocity_std_mps: self.velocity_std_mps,
        }
    }
}

impl Sample {
    /// An IMU sample.
    pub fn imu(s: &ImuSample, now: TimeUs) -> Self {
        Sample::Imu {
            dt_us: offset(s.time, now),
            gyro_radps: v3(&s.gyro_radps),
            accel_mps2: v3(&s.accel_mps2),
        }
    }
    /// A barometer sample.
    pub fn baro(s: &BaroSample, now: TimeUs) -> Self {
        Sample::Baro { dt_us: offset(s.time, now), altitude_m: s.altitude_m }
    }
    /// A magnetometer sample.
    pub fn mag(s: &MagSample, now: TimeUs) -> Self {
        Sample::Mag { dt_us: offset(s.time, now), field_gauss: v3(&s.field_gauss) }
    }
    /// Rotor feedback.
    pub fn rotors(s: &RotorFeedback, now: TimeUs) -> Self {
        let used = s.speed_radps.iter().rposition(|w| w.to_bits() != 0).map_or(0, |i| i + 1);
        let speeds = s.speed_radps.get(..used).unwrap_or_default();
        // `used ≤ MAX_ROTORS`, the capacity, so this cannot fail.
        Sample::Rotors {
            dt_us: offset(s.time, now),
            speed_radps: heapless::Vec::from_slice(speeds).unwrap_or_default(),
        }
    }
    /// A battery sample.
    pub fn battery(s: &BatterySample, now: TimeUs) -> Self {
        Sample::Battery {
            dt_us: offset(s.time, now),
            voltage_v: s.voltage_v,
            current_a: s.current_a,
            consumed_mah: s.consumed_mah,
        }
    }
    /// A position fix.
    pub fn odometry(o: &Odometry, now: TimeUs) -> Self {
        Sample::Odometry(Fix::of(o, now))
    }

    /// The truth estimator's inputs.
    pub fn truth(state: &VehicleState, bias: &ImuBias, now: TimeUs) -> Self {
        Sample::Truth(Truth {
            dt_us: offset(state.time, now),
            position_m: v3(&state.position_m),
            velocity_mps: v3(&state.velocity_mps),
            attitude: quat(&state.attitude),
            body_rate_radps: v3(&state.body_rate_radps),
            acceleration_mps2: v3(&state.acceleration_mps2),
            gyro_bias_radps: v3(&bias.gyro_radps),
            accel_bias_mps2: v3(&bias.accel_mps2),
        })
    }

    /// Hands the sample to `stack` (the same call on the host's SITL stack and on the firmware's).
    /// The sample was delivered at `now`, the step's time.
    pub fn apply(&self, now: TimeUs, stack: &mut FlightStack) {
        match self {
            Sample::Imu { dt_us, gyro_radps, accel_mps2 } => stack.on_imu(&ImuSample {
                time: at(now, *dt_us),
                gyro_radps: vec3(gyro_radps),
                accel_mps2: vec3(accel_mps2),
            }),
            Sample::Baro { dt_us, altitude_m } => {
                stack.on_baro(&BaroSample { time: at(now, *dt_us), altitude_m: *altitude_m })
            }
            Sample::Mag { dt_us, field_gauss } => {
                stack.on_mag(&MagSample { time: at(now, *dt_us), field_gauss: vec3(field_gauss) })
            }
            Sample::Rotors { dt_us, speed_radps } => {
                let mut speeds = [0.0; MAX_ROTORS];
                for (s, w) in speeds.iter_mut().zip(speed_radps) {
                    *s = *w;
                }
                stack.on_rotor_feedback(&RotorFeedback { time: at(now, *dt_us), speed_radps: speeds })
            }
            Sample::Battery { dt_us, voltage_v, current_a, consumed_mah } => {
                stack.on_battery(&BatterySample {
                    time: at(now, *dt_us),
                    voltage_v: *voltage_v,
                    current_a: *current_a,
                    consumed_mah: *consumed_mah,
                })
            }
            Sample::Odometry(f) => stack.on_odometry(&f.to_core(now)),
            Sample::Truth(t) => {
                stack.on_ground_truth(&VehicleState {
                    time: at(now, t.dt_us),
                    position_m: vec3(&t.position_m),
                    velocity_mps: vec3(&t.velocity_mps),
                    attitude: attitude(&t.attitude),
                    body_rate_radps: vec3(&t.body_rate_radps),
                    acceleration_mps2: vec3(&t.acceleration_mps2),
                });
                // The outcome is in the stack's counters.
                let _ = stack.on_ground_truth_imu_bias(&ImuBias {
                    gyro_radps: vec3(&t.gyro_bias_radps),
                    accel_mps2: vec3(&t.accel_bias_mps2),
                });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    extern crate std;
    use std::vec::Vec;

    fn round_trip<T: Serialize + for<'de> Deserialize<'de> + PartialEq + Clone + core::fmt::Debug>(m: &T) {
        let mut buf = [0u8; MAX_FRAME_BYTES];
        let frame = encode(m, &mut buf).unwrap();
        assert_eq!(frame.last(), Some(&0), "a frame ends in its terminator");
        assert!(frame[..frame.len() - 1].iter().all(|b| *b != 0), "no zero inside a frame");
        let mut d = Decoder::new();
        let n = frame.len();
        for b in &frame[..n - 1] {
            assert!(d.push::<T>(*b).is_none());
        }
        assert_eq!(d.push::<T>(0), Some(Ok(m.clone())));
    }

    #[test]
    fn the_largest_messages_fit_a_frame_and_survive_the_trip() {
        let fix = Fix {
            dt_us: i64::MIN,
            gnss: true,
            position_m: [1.0, -2.0, f32::MIN_POSITIVE],
            position_std_m: 0.01,
            attitude: Some([0.0, 0.0, 0.0, 1.0]),
            attitude_std_rad: 0.02,
            velocity_mps: Some([0.5; 3]),
            velocity_std_mps: 0.1,
        };
        let mut samples = heapless::Vec::new();
        for i in 0..MAX_SAMPLES {
            let s = if i % 2 == 0 {
                Sample::Odometry(fix)
            } else {
                Sample::Rotors {
                    dt_us: -(i as i64),
                    speed_radps: heapless::Vec::from_slice(&[1234.5; MAX_ROTORS]).unwrap(),
                }
            };
            samples.push(s).unwrap();
        }
        round_trip(&Request::Step(Step { time_us: 7, samples, arm_and_start: true, covariance: true }));
        let e = Estimate {
            position_m: [1.0; 3],
            velocity_mps: [2.0; 3],
            attitude: [0.5; 4],
            accel_bias_mps2: [0.1; 3],
            gyro_bias_radps: [0.2; 3],
        };
        round_trip(&Reply::Stepped(StepReply {
            time_us: 3,
            throttle: [0.5; MAX_ROTORS],
            armed: true,
            started: Some(true),
            mode: 4,
            estimate: Some(e),
            covariance: Some([[f32::MAX; 15]; 15]),
            tracking_error_m: Some(0.1),
            mpc: Some(MpcStatus { solves: u32::MAX, status: 1, iterations: 3, cost: 1.0, kkt: 2.0 }),
        }));
        let params = (0..PARAMS_PER_MESSAGE as u16).map(|i| ParamValue { index: i, value: -1e30 }).collect();
        round_trip(&Request::StageParams(params));
        round_trip(&Request::PushSegment(Segment { duration_s: 1.0, coeffs: [[f32::MIN; 8]; 4] }));
        let failsafes = (0..MAX_FAILSAFES)
            .map(|i| Failsafe { time_us: i as u64, kind: 3, action: 2, value: 1.5 })
            .collect();
        round_trip(&Reply::Summary(Summary {
            completed_flights: 1,
            mode: 0,
            gain_set: 1,
            indi: Some(IndiCounts {
                ticks: 1,
                model_ticks: 2,
                ground_ticks: 3,
                overruns: 4,
                clipped_increments: 5,
                clipped_thrust: 6,
            }),
            odometry: [u32::MAX; 4],
            baro: [1, 2],
            mag: [3, 4],
            outer_fallbacks: 5,
            inner_fallbacks: 6,
            saturated_allocations: 7,
            failsafes,
        }));
        round_trip(&Reply::Refused(Refusal::Segment(127)));
    }

    #[test]
    fn core_samples_convert_bit_for_bit() {
        let q = UnitQuaternion::from_euler_angles(0.1f32, -0.2, 0.3);
        let o = Odometry {
            time: TimeUs(42),
            source: OdometrySource::MoCap,
            position_m: Vec3::from_raw(Vector3::new(0.1, 0.2, 0.3)),
            position_std_m: 0.001,
            attitude: Some(Attitude(q)),
            attitude_std_rad: 0.01,
            velocity_mps: None,
            velocity_std_mps: 0.0,
        };
        for now in [TimeUs(0), TimeUs(41), TimeUs(43), TimeUs(u64::MAX)] {
            assert_eq!(Fix::of(&o, now).to_core(now), o);
        }
        let g =
            Odometry { source: OdometrySource::Gnss, attitude: None, velocity_mps: Some(Vec3::zeros()), ..o };
        assert_eq!(Fix::of(&g, TimeUs(50)).to_core(TimeUs(50)), g);
        assert!(matches!(Sample::odometry(&o, TimeUs(42)), Sample::Odometry(Fix { dt_us: 0, .. })));
    }

    #[test]
    fn rotor_speeds_leave_out_only_the_trailing_zeros() {
        let mut speed_radps = [0.0; MAX_ROTORS];
        speed_radps[..4].copy_from_slice(&[100.0, 0.0, -0.0, 300.0]);
        let f = RotorFeedback { time: TimeUs(5), speed_radps };
        let Sample::Rotors { speed_radps: sent, dt_us } = Sample::rotors(&f, TimeUs(5)) else { panic!() };
        assert_eq!((sent.len(), dt_us), (4, 0), "the -0.0 inside is kept, the zeros after it are not");
        let full = RotorFeedback { time: TimeUs(5), speed_radps: [7.0; MAX_ROTORS] };
        assert!(
            matches!(Sample::rotors(&full, TimeUs(9)), Sample::Rotors { speed_radps, dt_us: -4 } if speed_radps.len() == MAX_ROTORS)
        );
    }

    #[test]
    fn garbage_and_oversized_frames_are_reported_and_the_next_frame_decodes() {
        let mut d = Decoder::new();
        // A panic message the firmware might print, then a terminator: not a request.
        for b in b"panicked at src/main.rs" {
            assert!(d.push::<Request>(*b).is_none());
        }
        assert_eq!(d.push::<Request>(0), Some(Err(FrameError::Malformed)));
        for _ in 0..MAX_FRAME_BYTES + 10 {
            assert!(d.push::<Request>(7).is_none());
        }
        assert_eq!(d.push::<Request>(0), Some(Err(FrameError::TooLong)));
        assert_eq!(d.push::<Request>(0), None, "a lone terminator is no frame");
        let mut buf = [0u8; MAX_FRAME_BYTES];
        let frame = encode(&Request::Hello, &mut buf).unwrap();
        let got: Vec<_> = frame.iter().filter_map(|b| d.push::<Request>(*b)).collect();
        assert_eq!(got, [Ok(Request::Hello)]);
    }
}
