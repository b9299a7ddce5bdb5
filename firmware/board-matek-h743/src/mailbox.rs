//! What the low-priority tasks hand to the flight task, and what it shows them back.
//!
//! The flight task owns the vehicle; everything else reaches it through these: the latest
//! barometer and compass samples ([`Signal`]: only the newest matters), the pilot's switch moves
//! (a bounded [`Channel`]: every move counts, in order), and for the LEDs whether the motors are
//! armed and the RC link is up.

use crate::rc::switches::SwitchAction;
use core::sync::atomic::{AtomicBool, AtomicU32};
use cyb_core::types::{BaroSample, MagSample};
use embassy_sync::blocking_mutex::raw::CriticalSectionRawMutex;
use embassy_sync::channel::Channel;
use embassy_sync::signal::Signal;

/// A pilot command from the RC task.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RcEvent {
    /// A switch move (`crate::rc::switches`).
    Switch(SwitchAction),
    /// No CRSF frame for [`RC_LOST_MS`] while frames had come.
    Lost,
}

/// How long without a CRSF frame counts as a lost link [ms].
pub const RC_LOST_MS: u64 = 500;

/// The newest barometer sample.
pub static BARO: Signal<CriticalSectionRawMutex, BaroSample> = Signal::new();

/// The newest compass sample.
pub static MAG: Signal<CriticalSectionRawMutex, MagSample> = Signal::new();

/// Pilot commands, oldest first.
pub static RC_EVENTS: Channel<CriticalSectionRawMutex, RcEvent, 8> = Channel::new();

/// The motors are armed (written by the flight task).
pub static ARMED: AtomicBool = AtomicBool::new(false);

/// A CRSF frame came in the last [`RC_LOST_MS`] (written by the RC task).
pub static RC_LINK_UP: AtomicBool = AtomicBool::new(false);

/// Start-up found a sensor missing (written at start-up).
pub static SENSOR_FAULT: AtomicBool = AtomicBool::new(false);

/// Counters of things that went wrong, for a debugger to read.
pub struct FaultCounters {
    /// IMU reads that failed.
    pub imu_errors: AtomicU32,
    /// Inner-loop steps taken without a fresh IMU sample (no data-ready within the timeout).
    pub imu_timeouts: AtomicU32,
    /// CRSF bytes dropped (not an address, bad length, bad CRC).
    pub crsf_errors: AtomicU32,
    /// Pilot commands lost because the channel was full, or refused by the stack.
    pub rc_refused: AtomicU32,
    /// Barometer or compass reads that failed.
    pub slow_sensor_errors: AtomicU32,
}

/// The counters (module docs).
pub static FAULTS: FaultCounters = FaultCounters {
    imu_errors: AtomicU32::new(0),
    imu_timeouts: AtomicU32::new(0),
    crsf_errors: AtomicU32::new(0),
    rc_refused: AtomicU32::new(0),
    slow_sensor_errors: AtomicU32::new(0),
};
