//! What the vehicle client knows of the link: the vehicle it talks to, its last heartbeat, and
//! the counts behind loss and rate.
//!
//! Loss is counted from MAVLink 2 sequence numbers, per sending component of the vehicle: a jump
//! of `d` (modulo 256) after the newest frame means `d − 1` frames are missing. A frame up to
//! [`REORDER_WINDOW`] behind the newest one is either a duplicate, when its number was seen
//! already, or a late (reordered) one, which was counted missing and is now taken back: a bit
//! window remembers which numbers were seen. After a silence of [`OUTAGE`] any number counts as
//! ahead: an outage that lost 128 frames or more would otherwise look like one late frame. So reordering is not loss, and duplicates are not
//! traffic. The loss percentage is `lost / (lost + received)` over the last [`WINDOW_S`] seconds,
//! and since connect; `received` counts distinct frames. Frames that arrive but do not decode
//! (counted in `parse_errors`) count as lost, as their numbers are never seen.

use cyb_protocol::dialect::{HEARTBEAT_DATA, MavAutopilot, MavModeFlag, MavState, MavType};
use cyb_protocol::{MavHeader, MavMessage};
use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::time::{Duration, Instant};

/// Seconds the recent figures cover.
pub const WINDOW_S: usize = 5;

/// The vehicle the client talks to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Target {
    /// System id.
    pub system: u8,
    /// Component id of its autopilot.
    pub component: u8,
}

/// The last heartbeat of the target.
#[derive(Clone, Debug)]
pub struct Heartbeat {
    /// When it arrived.
    pub at: Instant,
    /// Its content.
    pub data: HEARTBEAT_DATA,
}

impl Heartbeat {
    /// Whether the vehicle says it is armed.
    pub fn armed(&self) -> bool {
        self.data.base_mode.contains(MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED)
    }
}

/// A copy of the link's state, published by the client task at most every 20 ms while frames
/// arrive, on every change of target or heartbeat, and once a second.
#[derive(Clone, Debug, Default)]
pub struct LinkState {
    /// The vehicle, once one has sent a heartbeat.
    pub target: Option<Target>,
    /// Its last heartbeat.
    pub heartbeat: Option<Heartbeat>,
    /// Other vehicles heard (systems that sent an autopilot's heartbeat, or anything from an
    /// autopilot component), not the target.
    pub other_systems: BTreeSet<u32>,
    /// Distinct frames received from the target since connect.
    pub received: u64,
    /// Frames lost since connect (module docs).
    pub lost: u64,
    /// Frames that arrived again.
    pub duplicated: u64,
    /// Frames that arrived after a later one.
    pub late: u64,
    /// Received frames that did not decode (CRC-valid, unknown to our dialect or malformed).
    pub parse_errors: u32,
    /// Loss over the last [`WINDOW_S`] s [%].
    pub loss_recent_pct: f64,
    /// Messages per second from the target over the last second.
    pub msgs_per_s: f64,
    /// Bytes per second received over the last second.
    pub bytes_per_s: f64,
    /// Frames we could not send (nowhere to send yet, or a full serial queue).
    pub unsent: u64,
    /// Frames dropped because they were not signed with our key, or were replays
    /// ([`ClientConfig::verify`](super::ClientConfig::verify)).
    pub unauthenticated: u64,
    /// Frames received signed (MAVLink 2 signing), verified or not.
    pub signed_received: u64,
    /// Why the link closed, once it has.
    pub closed: Option<String>,
    /// Since when frames of the target are counted (its first heartbeat).
    pub counting_since: Option<Instant>,
}

impl LinkState {
    /// Age of the last heartbeat.
    pub fn heartbeat_age(&self, now: Instant) -> Option<Duration> {
        self.heartbeat.as_ref().map(|h| now.saturating_duration_since(h.at))
    }
    /// Messages per second: over the last second, or since the target was found during the first.
    pub fn msgs_per_s_at(&self, now: Instant) -> f64 {
        match self.counting_since {
            Some(t) if now.saturating_duration_since(t) < Duration::from_secs(1) => {
                self.received as f64 / now.saturating_duration_since(t).as_secs_f64().max(1e-3)
            }
            _ => self.msgs_per_s,
        }
    }
    /// Loss since connect [%].
    pub fn loss_total_pct(&self) -> f64 {
        pct(self.lost, self.received)
    }
}

fn pct(lost: u64, received: u64) -> f64 {
    if lost + received == 0 { 0.0 } else { 100.0 * lost as f64 / (lost + received) as f64 }
}

/// Whether a heartbeat comes from a vehicle's autopilot (not a ground station, not a gimbal).
pub fn is_vehicle(h: &HEARTBEAT_DATA) -> bool {
    h.autopilot != MavAutopilot::MAV_AUTOPILOT_INVALID
        && !matches!(h.mavtype, MavType::MAV_TYPE_GCS | MavType::MAV_TYPE_ONBOARD_CONTROLLER)
}

/// Whether the heartbeat says the vehicle is in an emergency or critical state.
pub fn is_failsafe(h: &HEARTBEAT_DATA) -> bool {
    matches!(h.system_status, MavState::MAV_STATE_CRITICAL | MavState::MAV_STATE_EMERGENCY)
}

/// How far behind the newest frame a frame may arrive and still count as late rather than as a
/// jump ahead (half the sequence space).
pub const REORDER_WINDOW: u32 = 128;
/// A silence after which the next frame counts as ahead, whatever its number.
pub const OUTAGE: Duration = Duration::from_millis(250);

/// The newest sequence number of a component, and which of the [`REORDER_WINDOW`] before it were
/// seen (bit `i`: `newest − i`).
#[derive(Clone, Copy, Debug)]
struct SeqWindow {
    newest: u8,
    seen: u128,
    at: Instant,
}

/// The counting behind [`LinkState`] (module docs).
#[derive(Debug, Default)]
pub struct LinkCounter {
    windows: BTreeMap<u8, SeqWindow>,
    /// Per-second (received, lost) of the last seconds, newest last.
    seconds: VecDeque<(i64, i64)>,
    this_second: (i64, i64),
    bytes_this_second: u64,
}

impl LinkCounter {
    /// Counts a frame of the target's component `component` with sequence number `seq`.
    pub fn frame(&mut self, state: &mut LinkState, component: u8, seq: u8, now: Instant) {
        let Some(w) = self.windows.get_mut(&component) else {
            // What came before the first frame was never counted missing: mark it seen.
            self.windows.insert(component, SeqWindow { newest: seq, seen: u128::MAX, at: now });
            state.received += 1;
            self.this_second.0 += 1;
            return;
        };
        let back = w.newest.wrapping_sub(seq); // how far behind the newest, modulo 256
        let after_outage = now.saturating_duration_since(w.at) >= OUTAGE;
        if back == 0 && !after_outage {
            state.duplicated += 1;
            return;
        }
        if u32::from(back) >= REORDER_WINDOW || after_outage {
            // Ahead of the newest by d (losses of 256 frames or more cannot be told from fewer:
            // the numbers wrap).
            let d = seq.wrapping_sub(w.newest);
            let d = if d == 0 { 256 } else { u32::from(d) };
            w.newest = seq;
            w.at = now;
            w.seen = w.seen.checked_shl(d).unwrap_or(0) | 1;
            state.received += 1;
            state.lost += u64::from(d - 1);
            self.this_second.0 += 1;
            self.this_second.1 += i64::from(d - 1);
            return;
        }
        if w.seen & (1u128 << back) == 0 {
            // Counted missing when its successor came; it was only late.
            w.seen |= 1u128 << back;
            state.late += 1;
            state.received += 1;
            state.lost = state.lost.saturating_sub(1);
            self.this_second.0 += 1;
            self.this_second.1 -= 1;
        } else {
            state.duplicated += 1;
        }
    }

    /// Counts received bytes (of any sender).
    pub fn bytes(&mut self, n: usize) {
        self.bytes_this_second += n as u64;
    }

    /// Closes a second: updates the rates and the recent loss.
    pub fn tick_second(&mut self, state: &mut LinkState, elapsed: Duration) {
        let s = elapsed.as_secs_f64().max(1e-3);
        state.msgs_per_s = self.this_second.0.max(0) as f64 / s;
        state.bytes_per_s = self.bytes_this_second as f64 / s;
        self.seconds.push_back(self.this_second);
        while self.seconds.len() > WINDOW_S {
            self.seconds.pop_front();
        }
        let (r, l) = self.seconds.iter().fold((0, 0), |(r, l), &(a, b)| (r + a, l + b));
        state.loss_recent_pct = pct(l.max(0) as u64, r.max(0) as u64);
        self.this_second = (0, 0);
        self.bytes_this_second = 0;
    }
}

/// `MAV_COMP_ID_AUTOPILOT1`.
const AUTOPILOT_COMPONENT: u8 = 1;

/// Updates `state` for one decoded message that arrived at `now`: the target is the first
/// vehicle heard (of `want_system`, when given), its frames are counted and its heartbeat kept;
/// other vehicles are noted. True when the target or its heartbeat changed. The client task calls
/// it for every frame, and a replay for every frame of a log.
pub fn observe(
    state: &mut LinkState,
    counter: &mut LinkCounter,
    want_system: Option<u8>,
    header: MavHeader,
    message: &MavMessage,
    now: Instant,
) -> bool {
    if state.target.is_none()
        && let MavMessage::HEARTBEAT(h) = message
        && is_vehicle(h)
        && let Ok(system) = u8::try_from(header.system_id)
        && want_system.is_none_or(|s| s == system)
    {
        state.target = Some(Target { system, component: header.component_id });
        state.counting_since = Some(now);
        state.other_systems.remove(&header.system_id);
    }
    // Another vehicle: its heartbeat says so, or it speaks as an autopilot (component 1), which
    // its telemetry does hundreds of times a second, long before its next heartbeat.
    let other_vehicle = header.component_id == AUTOPILOT_COMPONENT
        || matches!(message, MavMessage::HEARTBEAT(h) if is_vehicle(h));
    let Some(target) = state.target.filter(|t| u32::from(t.system) == header.system_id) else {
        if other_vehicle {
            state.other_systems.insert(header.system_id);
        }
        return false;
    };
    counter.frame(state, header.component_id, header.sequence, now);
    match message {
        MavMessage::HEARTBEAT(h) if header.component_id == target.component => {
            state.heartbeat = Some(Heartbeat { at: now, data: h.clone() });
            true
        }
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Counts frames that arrive `ms` after a start.
    fn count_at(frames: &[(u8, u64)]) -> LinkState {
        let t0 = Instant::now();
        let mut state = LinkState::default();
        let mut c = LinkCounter::default();
        for &(s, ms) in frames {
            c.frame(&mut state, 1, s, t0 + Duration::from_millis(ms));
        }
        c.tick_second(&mut state, Duration::from_secs(1));
        state
    }

    /// Counts frames that arrive 1 ms apart.
    fn count(seqs: &[u8]) -> LinkState {
        count_at(&seqs.iter().enumerate().map(|(i, &s)| (s, i as u64)).collect::<Vec<_>>())
    }

    #[test]
    fn gaps_are_losses_and_repeats_or_late_frames_are_not() {
        let s = count(&[0, 1, 2, 3]);
        assert_eq!((s.received, s.lost, s.duplicated, s.late), (4, 0, 0, 0));
        let s = count(&[0, 1, 4, 5]);
        assert_eq!((s.lost, s.duplicated), (2, 0));
        assert!((s.loss_total_pct() - 100.0 * 2.0 / 6.0).abs() < 1e-9);
        let s = count(&[0, 1, 1, 2, 1]);
        assert_eq!((s.received, s.lost, s.duplicated), (3, 0, 2));
        // 3 arrives after 4: late, not lost; 4 stays the newest; a second 3 is a duplicate.
        let s = count(&[1, 2, 4, 3, 5, 3]);
        assert_eq!((s.received, s.lost, s.late, s.duplicated), (5, 0, 1, 1));
        assert_eq!(s.loss_recent_pct, 0.0);
        let s = count(&[254, 255, 0, 1]);
        assert_eq!(s.lost, 0);
        assert_eq!(s.msgs_per_s, 4.0);
    }

    #[test]
    fn a_seeded_lossy_reordering_stream_shows_the_true_loss() {
        // 20 % dropped, 10 % of the rest delivered 60 places late (a held frame in a burst), 5 %
        // duplicated.
        let mut rng = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng % 1000) as f64 / 1000.0
        };
        let (mut out, mut held, mut dropped) = (Vec::new(), Vec::new(), 0);
        for i in 0..20_000u32 {
            let seq = (i % 256) as u8;
            if next() < 0.2 {
                dropped += 1;
                continue;
            }
            if next() < 0.1 {
                held.push((out.len() + 60, seq));
            } else {
                out.push(seq);
                if next() < 0.05 {
                    out.push(seq);
                }
            }
            while let Some(&(at, s)) = held.first().filter(|(at, _)| *at <= out.len()) {
                let _ = at;
                out.push(s);
                held.remove(0);
            }
        }
        let s = count(&out);
        let truth = 100.0 * dropped as f64 / 20_000.0;
        assert!((s.loss_total_pct() - truth).abs() < 0.5, "{} vs {truth}", s.loss_total_pct());
        assert!(s.late > 1000 && s.duplicated > 500, "{s:?}");
    }

    #[test]
    fn a_long_outage_is_loss_and_a_frame_from_before_the_first_is_not_late() {
        // 200 frames lost in an outage of 0.6 s: 202 is ahead, not 55 behind.
        let s = count_at(&[(0, 0), (1, 1), (202, 600), (203, 601)]);
        assert_eq!((s.received, s.lost, s.late, s.duplicated), (4, 200, 0, 0));
        // 256 lost: the same number again, after the outage.
        let s = count_at(&[(7, 0), (7, 900)]);
        assert_eq!((s.received, s.lost, s.duplicated), (2, 255, 0));
        let s = count(&[10, 9, 11]);
        assert_eq!((s.received, s.lost, s.late), (2, 0, 0), "9 was never counted missing");
    }

    #[test]
    fn components_are_counted_apart() {
        let mut state = LinkState::default();
        let mut c = LinkCounter::default();
        for (comp, seq) in [(1, 10), (2, 200), (1, 11), (2, 201)] {
            c.frame(&mut state, comp, seq, Instant::now());
        }
        assert_eq!(state.lost, 0);
    }
}
