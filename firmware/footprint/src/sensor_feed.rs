//! [`SensorFeed`]: the flight stack's inputs, read from memory the compiler cannot see into.
//!
//! Every sample field is a volatile read of `SENSOR_WORDS` (in turn), and the clock a volatile
//! read of `CLOCK_US`. Nothing in the image writes them (a debugger may), so the optimiser must
//! keep every path a real sample can take through the stack: no estimator update, controller or
//! allocation branch is folded away on constant inputs.

use core::hint::black_box;
use cyb_core::frames::{Attitude, Frame, Vec3};
use cyb_core::scheduler::FlightStack;
use cyb_core::time::TimeUs;
use cyb_core::types::{
    BaroSample, ImuSample, MAX_ROTORS, MagSample, Odometry, OdometrySource, RotorFeedback,
};

/// How many words the feed cycles through.
pub const SENSOR_WORD_COUNT: usize = 16;

/// The sample values, in whatever unit the field being filled has.
static mut SENSOR_WORDS: [f32; SENSOR_WORD_COUNT] = [0.0; SENSOR_WORD_COUNT];

/// The board clock [µs since boot].
static mut CLOCK_US: u64 = 0;

/// Fills sensor samples from `SENSOR_WORDS` (module docs).
pub struct SensorFeed {
    next: usize,
}

impl Default for SensorFeed {
    fn default() -> Self {
        Self::new()
    }
}

impl SensorFeed {
    /// A feed starting at the first word.
    pub const fn new() -> Self {
        Self { next: 0 }
    }

    /// The board clock now.
    pub fn clock(&mut self) -> TimeUs {
        // SAFETY: `CLOCK_US` is a valid, aligned u64 that nothing in the image writes; a volatile
        // read of it takes no reference to the `static mut`.
        TimeUs(unsafe { core::ptr::read_volatile(&raw const CLOCK_US) })
    }

    fn word(&mut self) -> f32 {
        let i = self.next;
        self.next = (self.next + 1) % SENSOR_WORD_COUNT;
        // SAFETY: `i < SENSOR_WORD_COUNT`, so the pointer stays inside `SENSOR_WORDS`, a valid,
        // aligned array of f32 that nothing in the image writes.
        unsafe { core::ptr::read_volatile((&raw const SENSOR_WORDS).cast::<f32>().add(i)) }
    }

    fn vec3<F: Frame>(&mut self) -> Vec3<F> {
        Vec3::new(self.word(), self.word(), self.word())
    }

    /// Hands `stack` one sample of every sensor it takes, all stamped `now`: IMU, MoCap odometry
    /// (position and attitude), barometer, magnetometer and rotor-speed feedback.
    pub fn feed(&mut self, now: TimeUs, stack: &mut FlightStack) {
        let imu = ImuSample { time: now, gyro_radps: self.vec3(), accel_mps2: self.vec3() };
        stack.on_imu(&imu);
        // The attitude is constant; `black_box` keeps the compiler from using that.
        let odometry = black_box(Odometry {
            time: now,
            source: OdometrySource::MoCap,
            position_m: self.vec3(),
            position_std_m: self.word(),
            attitude: Some(Attitude::identity()),
            attitude_std_rad: self.word(),
            velocity_mps: None,
            velocity_std_mps: self.word(),
        });
        stack.on_odometry(&odometry);
        stack.on_baro(&BaroSample { time: now, altitude_m: self.word() });
        stack.on_mag(&MagSample { time: now, field_gauss: self.vec3() });
        let mut speed_radps = [0.0; MAX_ROTORS];
        for s in &mut speed_radps {
            *s = self.word();
        }
        stack.on_rotor_feedback(&RotorFeedback { time: now, speed_radps });
    }
}
