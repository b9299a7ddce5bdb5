//! Failsafes: what the vehicle does by itself when an input it flies on goes bad.
//!
//! The [`FailsafeMonitor`] watches one [`Observations`] per outer step and raises a
//! [`FailsafeEvent`] the first time a condition holds; the [`crate::scheduler::FlightStack`]
//! carries out its [`FailsafeAction`], queues the event for the endpoint (a STATUSTEXT, so it is
//! in every log) and clears the condition once it no longer holds.
//!
//! | kind | condition (parameters) | action |
//! |---|---|---|
//! | [`LinkLost`](FailsafeKind::LinkLost) | no ground-station heartbeat for `FS_LINK_TIMEOUT`, once one was heard, while flying | `FS_LINK_ACTION`: none, hold or land (default) |
//! | [`PositionLost`](FailsafeKind::PositionLost) | no position fix fused for `FS_POS_TIMEOUT` | land on the dead-reckoned estimate |
//! | [`EstimatorDiverged`](FailsafeKind::EstimatorDiverged) | the position σ above `FS_EKF_POS_STD` | descend on attitude alone |
//! | [`FixesRefused`](FailsafeKind::FixesRefused) | every fix refused by the innovation gate for `FS_EKF_REJ_TIME` (the estimate and its source disagree: a jump, a stuck source) | land |
//! | [`OuterFailed`](FailsafeKind::OuterFailed) | `FS_OUTER_FAULTS` failed outer steps in a row | the geometric controller takes over, and the vehicle lands |
//! | [`Geofence`](FailsafeKind::Geofence) | the estimate outside the `GF_*` box or above `GF_ALT_MAX` | `GF_ACTION`: none, hold, land (default) or kill |
//! | [`EscFeedbackLost`](FailsafeKind::EscFeedbackLost) | no rotor-speed feedback for `FS_ESC_TIMEOUT`, once some was received | the PID inner loop takes over from INDI, and the vehicle lands |
//! | [`BatteryLow`](FailsafeKind::BatteryLow) | the cell voltage under `BAT_LOW_CELL_V`, or the remaining charge under `BAT_LOW_PCT` | land |
//! | [`ImuStuck`](FailsafeKind::ImuStuck) | the IMU repeats one sample bit for bit for `FS_IMU_STUCK` (a working one always has noise): nothing is left to fly on | disarm |
//! | [`Flip`](FailsafeKind::Flip) | the body z axis more than `FS_FLIP_TILT` from the thrust direction the reference asks for, for `FS_FLIP_TIME` (a trajectory may loop; a flipped vehicle does not follow it) | disarm |
//! | [`Crash`](FailsafeKind::Crash) | a specific force above `FS_CRASH_ACC` (more than the rotors can make) at more than `FS_CRASH_SPD` (a touchdown is slower) | disarm |
//!
//! Actions are ordered ([`FailsafeAction`]): a condition never replaces a more severe action in
//! progress by a milder one.

mod config;
mod monitor;

pub use config::{FailsafeConfig, GeofenceBox};
pub use monitor::{BatteryLevel, FailsafeMonitor, Observations};

use crate::time::TimeUs;

/// What raised a failsafe.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FailsafeKind {
    /// The ground station's heartbeats stopped.
    LinkLost,
    /// No position fix reaches the estimator.
    PositionLost,
    /// The estimator's uncertainty grew past a bound.
    EstimatorDiverged,
    /// The estimator disagrees with its position source: the gate refuses every fix.
    FixesRefused,
    /// The selected outer loop keeps failing.
    OuterFailed,
    /// The vehicle left the geofence.
    Geofence,
    /// The rotor-speed feedback (ESC telemetry) stopped.
    EscFeedbackLost,
    /// The battery is low.
    BatteryLow,
    /// The IMU repeats the same sample: stuck (a real one always has noise).
    ImuStuck,
    /// The vehicle tipped over: its thrust axis far from the reference's for a while.
    Flip,
    /// The vehicle hit something: a specific force no flight produces.
    Crash,
}

impl FailsafeKind {
    /// Every kind, in the order of [`FailsafeKind::bit`].
    pub const ALL: [FailsafeKind; 11] = [
        FailsafeKind::LinkLost,
        FailsafeKind::PositionLost,
        FailsafeKind::EstimatorDiverged,
        FailsafeKind::FixesRefused,
        FailsafeKind::OuterFailed,
        FailsafeKind::Geofence,
        FailsafeKind::EscFeedbackLost,
        FailsafeKind::BatteryLow,
        FailsafeKind::ImuStuck,
        FailsafeKind::Flip,
        FailsafeKind::Crash,
    ];

    /// This kind's bit in a set of active failsafes.
    pub const fn bit(self) -> u16 {
        1 << (self as u16)
    }

    /// The name in messages and logs.
    pub const fn name(self) -> &'static str {
        match self {
            FailsafeKind::LinkLost => "ground link lost",
            FailsafeKind::PositionLost => "position source lost",
            FailsafeKind::EstimatorDiverged => "estimator diverged",
            FailsafeKind::FixesRefused => "position fixes refused",
            FailsafeKind::OuterFailed => "outer controller failed",
            FailsafeKind::Geofence => "geofence breached",
            FailsafeKind::EscFeedbackLost => "rotor feedback lost",
            FailsafeKind::BatteryLow => "battery low",
            FailsafeKind::ImuStuck => "IMU stuck",
            FailsafeKind::Flip => "flip detected",
            FailsafeKind::Crash => "crash detected",
        }
    }
}

/// What the vehicle does about a failsafe, mildest first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub enum FailsafeAction {
    /// Report only.
    #[default]
    None,
    /// Brake and hold where the vehicle stops.
    Hold,
    /// Brake, descend and disarm on touchdown, on the estimate.
    Land,
    /// Descend level on attitude and vertical speed alone (the horizontal estimate is not
    /// trusted), disarming on touchdown.
    Descend,
    /// Stop the motors.
    Disarm,
}

impl FailsafeAction {
    /// The name in messages.
    pub const fn name(self) -> &'static str {
        match self {
            FailsafeAction::None => "reporting only",
            FailsafeAction::Hold => "holding",
            FailsafeAction::Land => "landing",
            FailsafeAction::Descend => "descending on attitude alone",
            FailsafeAction::Disarm => "disarming",
        }
    }
}

/// One failsafe raised: when, why, what the vehicle does, and the value that crossed its bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FailsafeEvent {
    /// When it was raised.
    pub time: TimeUs,
    /// Why.
    pub kind: FailsafeKind,
    /// What the vehicle does.
    pub action: FailsafeAction,
    /// The value that crossed its bound (its unit is in the event's `Display`).
    pub value: f32,
}

impl core::fmt::Display for FailsafeEvent {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let v = self.value;
        match self.kind {
            FailsafeKind::LinkLost => write!(f, "failsafe: no ground station for {v:.1} s"),
            FailsafeKind::PositionLost => write!(f, "failsafe: no position fix for {v:.1} s"),
            FailsafeKind::EstimatorDiverged => {
                write!(f, "failsafe: estimator diverged (position σ {v:.2} m)")
            }
            FailsafeKind::FixesRefused => write!(f, "failsafe: every position fix refused for {v:.1} s"),
            FailsafeKind::OuterFailed => write!(f, "failsafe: outer loop failed {v:.0} steps in a row"),
            FailsafeKind::Geofence => write!(f, "failsafe: geofence breached by {v:.1} m"),
            FailsafeKind::EscFeedbackLost => write!(f, "failsafe: no rotor feedback for {v:.2} s"),
            FailsafeKind::BatteryLow => write!(f, "failsafe: battery low ({v:.2} V/cell)"),
            FailsafeKind::ImuStuck => write!(f, "failsafe: IMU stuck for {v:.2} s"),
            FailsafeKind::Flip => write!(f, "failsafe: flipped ({v:.0}° off)"),
            FailsafeKind::Crash => write!(f, "failsafe: impact ({v:.0} m/s²)"),
        }?;
        write!(f, ": {}", self.action.name())
    }
}

/// A small queue of events for the endpoint; the oldest is dropped when it is full, and counted.
#[derive(Clone, Copy, Debug, Default)]
pub struct EventQueue {
    events: [Option<FailsafeEvent>; EventQueue::CAPACITY],
    head: usize,
    len: usize,
    /// Events dropped because nobody drained the queue.
    pub dropped: u32,
}

impl EventQueue {
    /// Events held at most.
    pub const CAPACITY: usize = 8;

    /// Appends `e`, dropping the oldest when full.
    pub fn push(&mut self, e: FailsafeEvent) {
        if self.len == Self::CAPACITY {
            let _ = self.pop();
            self.dropped = self.dropped.saturating_add(1);
        }
        self.events[(self.head + self.len) % Self::CAPACITY] = Some(e);
        self.len += 1;
    }

    /// The oldest event, removed.
    pub fn pop(&mut self) -> Option<FailsafeEvent> {
        if self.len == 0 {
            return None;
        }
        let e = self.events[self.head].take();
        self.head = (self.head + 1) % Self::CAPACITY;
        self.len -= 1;
        e
    }

    /// Events waiting.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when no event waits.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;

    fn event(k: u32) -> FailsafeEvent {
        FailsafeEvent {
            time: TimeUs(u64::from(k)),
            kind: FailsafeKind::LinkLost,
            action: FailsafeAction::Land,
            value: 0.0,
        }
    }

    #[test]
    fn the_queue_keeps_the_newest_and_counts_what_it_dropped() {
        let mut q = EventQueue::default();
        for k in 0..10 {
            q.push(event(k));
        }
        assert_eq!(q.len(), EventQueue::CAPACITY);
        assert_eq!(q.dropped, 2);
        let times: std::vec::Vec<u64> = core::iter::from_fn(|| q.pop()).map(|e| e.time.0).collect();
        assert_eq!(times, (2..10).collect::<std::vec::Vec<_>>());
        assert!(q.is_empty());
    }

    #[test]
    fn actions_are_ordered_by_severity() {
        use FailsafeAction::*;
        assert!(None < Hold && Hold < Land && Land < Descend && Descend < Disarm);
    }

    #[test]
    fn every_kind_has_its_own_bit() {
        let all = FailsafeKind::ALL.iter().fold(0u16, |acc, k| {
            assert_eq!(acc & k.bit(), 0, "{k:?}");
            acc | k.bit()
        });
        assert_eq!(all.count_ones() as usize, FailsafeKind::ALL.len());
    }

    #[test]
    fn an_event_says_what_why_and_what_next() {
        let e = FailsafeEvent {
            time: TimeUs(0),
            kind: FailsafeKind::BatteryLow,
            action: FailsafeAction::Land,
            value: 3.41,
        };
        assert_eq!(std::format!("{e}"), "failsafe: battery low (3.41 V/cell): landing");
    }
}
