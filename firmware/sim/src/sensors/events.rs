//! What the sensor suite hands out: one enum over the core's sample types, collected into a reusable
//! buffer.

use cyb_core::time::TimeUs;
use cyb_core::types::{BaroSample, BatterySample, GnssFix, ImuSample, MagSample, Odometry, RotorFeedback};

/// One delivered sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SensorEvent {
    /// Gyro and accelerometer.
    Imu(ImuSample),
    /// Barometric altitude.
    Baro(BaroSample),
    /// Magnetic field.
    Mag(MagSample),
    /// ESC rotor-speed telemetry.
    RotorFeedback(RotorFeedback),
    /// MoCap pose, already in the world frame.
    Odometry(Odometry),
    /// GNSS receiver fix (WGS-84, NED velocity); a
    /// [`GnssAdapter`](cyb_core::sensors::GnssAdapter) turns it into world-frame odometry.
    Gnss(GnssFix),
    /// Battery monitor: pack voltage, current and charge drawn.
    Battery(BatterySample),
}

impl SensorEvent {
    /// The instant the sample was taken.
    pub fn time(&self) -> TimeUs {
        match self {
            SensorEvent::Imu(s) => s.time,
            SensorEvent::Baro(s) => s.time,
            SensorEvent::Mag(s) => s.time,
            SensorEvent::RotorFeedback(s) => s.time,
            SensorEvent::Odometry(s) => s.time,
            SensorEvent::Gnss(s) => s.time,
            SensorEvent::Battery(s) => s.time,
        }
    }
}

/// A reusable buffer of delivered samples: [`Simulator::poll_sensors`](crate::Simulator::poll_sensors)
/// clears and refills it, so a caller that keeps one buffer allocates nothing per step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SensorEvents {
    events: Vec<SensorEvent>,
}

impl SensorEvents {
    /// An empty buffer with room for a typical step's samples.
    pub fn new() -> Self {
        Self { events: Vec::with_capacity(32) }
    }

    /// Removes every event (keeps the allocation).
    pub fn clear(&mut self) {
        self.events.clear();
    }

    /// Appends one event.
    pub fn push(&mut self, e: SensorEvent) {
        self.events.push(e);
    }

    /// The events, grouped by sensor, each sensor's in sample-time order.
    pub fn as_slice(&self) -> &[SensorEvent] {
        &self.events
    }

    /// Keeps the events `keep` returns true for, in order; `keep` may change them.
    pub fn retain_mut(&mut self, keep: impl FnMut(&mut SensorEvent) -> bool) {
        self.events.retain_mut(keep);
    }

    /// Iterates the events.
    pub fn iter(&self) -> core::slice::Iter<'_, SensorEvent> {
        self.events.iter()
    }

    /// Number of events.
    pub fn len(&self) -> usize {
        self.events.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.events.is_empty()
    }
}

impl<'a> IntoIterator for &'a SensorEvents {
    type Item = &'a SensorEvent;
    type IntoIter = core::slice::Iter<'a, SensorEvent>;
    fn into_iter(self) -> Self::IntoIter {
        self.events.iter()
    }
}
