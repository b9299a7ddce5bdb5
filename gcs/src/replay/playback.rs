//! [`Playback`]: where a replay is in its log, how fast it goes, and the messages that bring an
//! [`App`](crate::tui::App) there.
//!
//! The messages are a function of the log and the position only, never of how the position was
//! reached: frames go out in log order; the link figures are published as the client publishes
//! them (when the target or its heartbeat changes, and at a frame [`LINK_PUBLISH`] after the last
//! publication), the rate window closes every second of log time, a tick goes out every
//! [`TICK`] of log time, and a planned path (an upload the vehicle accepted) once its time
//! comes. So playing a log through in steps of 50 ms, or seeking straight to its end, leaves the
//! same state. Seeking back starts over: the caller makes a fresh `App`
//! ([`Playback::take_restart`]) and the frames up to the new position are fed again at once.

use super::timeline::Timeline;
use crate::client::link_stats::{LinkCounter, observe};
use crate::client::{LinkState, Target};
use crate::tui::model::replay::ReplayStatus;
use crate::tui::{Msg, TICK};
use std::time::{Duration, Instant};

/// The speeds `[` and `]` step through.
pub const SPEEDS: [f64; 11] = [0.0625, 0.125, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0];
/// How often the client publishes its link figures while frames arrive.
pub const LINK_PUBLISH: Duration = Duration::from_millis(20);
/// The link's rate window.
const SECOND: Duration = Duration::from_secs(1);

/// A replay's position and the state of the link up to it (module docs).
#[derive(Debug)]
pub struct Playback {
    timeline: Timeline,
    file: String,
    /// Log time 0 as an `Instant`: a frame at offset `t` arrives at `base + t`.
    base: Instant,
    position: Duration,
    speed: f64,
    paused: bool,
    /// The next frame to feed.
    cursor: usize,
    /// The next plan to feed.
    plan_cursor: usize,
    link: LinkState,
    counter: LinkCounter,
    /// Where the open second of the rate window began.
    second_start: Duration,
    /// The last link publication.
    last_link: Option<Duration>,
    /// The next tick due.
    next_tick: Duration,
    /// Set when a seek went back: the state fed so far must be thrown away.
    restart: bool,
    /// The vehicle the log names (its metadata), known before its first heartbeat in the log.
    target: Option<Target>,
}

impl Playback {
    /// A replay of `timeline` (from the file `file`) at `speed` that starts at `start` (clamped
    /// to the log); `base` is log time 0. Nothing is fed until [`Playback::feed`].
    ///
    /// `target` is the vehicle the log says it recorded. A recorder that starts on a link already
    /// talking to the vehicle logs its frames before the next heartbeat (the parameter download of
    /// a TUI recording among them); with the target known they count from the first frame, as
    /// they did live. Without one, the first vehicle heard is the target, as for the client.
    pub fn new(
        timeline: Timeline,
        file: String,
        base: Instant,
        speed: f64,
        start: Duration,
        target: Option<Target>,
    ) -> Self {
        let position = start.min(timeline.duration);
        let speed = if speed.is_finite() && speed > 0.0 { speed } else { 1.0 };
        let mut p = Self {
            timeline,
            file,
            base,
            position,
            speed,
            paused: false,
            cursor: 0,
            plan_cursor: 0,
            link: LinkState::default(),
            counter: LinkCounter::default(),
            second_start: Duration::ZERO,
            last_link: None,
            next_tick: Duration::ZERO,
            restart: false,
            target,
        };
        p.rewind();
        p.restart = false;
        p
    }

    /// The log's frames.
    pub fn timeline(&self) -> &Timeline {
        &self.timeline
    }

    /// Log time 0.
    pub fn base(&self) -> Instant {
        self.base
    }

    /// The time the screen is drawn for: `base + position`.
    pub fn now(&self) -> Instant {
        self.base + self.position
    }

    /// The figures for the status bar.
    pub fn status(&self) -> ReplayStatus {
        ReplayStatus {
            file: self.file.clone(),
            position: self.position,
            duration: self.timeline.duration,
            speed: self.speed,
            paused: self.paused || self.position >= self.timeline.duration,
        }
    }

    /// `wall` has passed: the position moves by `speed × wall` unless paused, up to the end, where
    /// the replay pauses.
    pub fn advance(&mut self, wall: Duration) {
        if self.paused {
            return;
        }
        let step = Duration::try_from_secs_f64(wall.as_secs_f64() * self.speed).unwrap_or(Duration::MAX);
        self.position = self.position.saturating_add(step).min(self.timeline.duration);
        if self.position >= self.timeline.duration {
            self.paused = true;
        }
    }

    /// Pauses, or goes on; at the end it starts over from the beginning.
    pub fn toggle_pause(&mut self) {
        if self.position >= self.timeline.duration {
            self.seek_to(Duration::ZERO);
            self.paused = false;
        } else {
            self.paused = !self.paused;
        }
    }

    /// Moves by `delta_s` seconds of log time (back when negative), within the log.
    pub fn seek_by(&mut self, delta_s: f64) {
        let to = self.position.as_secs_f64() + delta_s;
        self.seek_to(Duration::try_from_secs_f64(to.max(0.0)).unwrap_or(Duration::MAX));
    }

    /// Moves to `to` (clamped to the log), paused or not as before. Going back marks a restart
    /// ([`Playback::take_restart`]).
    pub fn seek_to(&mut self, to: Duration) {
        let to = to.min(self.timeline.duration);
        if to < self.position {
            self.rewind();
        }
        self.position = to;
    }

    /// One step along [`SPEEDS`]: faster when `up`; a speed between two steps goes to the next.
    pub fn step_speed(&mut self, up: bool) {
        let next = if up {
            SPEEDS.iter().copied().find(|&s| s > self.speed * 1.0001)
        } else {
            SPEEDS.iter().rev().copied().find(|&s| s < self.speed / 1.0001)
        };
        if let Some(s) = next {
            self.speed = s;
        }
    }

    /// Whether a seek went back since the last call: the caller then feeds a fresh `App`.
    pub fn take_restart(&mut self) -> bool {
        std::mem::take(&mut self.restart)
    }

    fn rewind(&mut self) {
        self.cursor = 0;
        self.plan_cursor = 0;
        self.link = LinkState {
            target: self.target,
            counting_since: self.target.map(|_| self.base),
            ..LinkState::default()
        };
        self.counter = LinkCounter::default();
        self.second_start = Duration::ZERO;
        self.last_link = None;
        self.next_tick = Duration::ZERO;
        self.restart = true;
    }

    /// Hands `sink` every message due up to the position, in order (module docs); returns how
    /// many frames went. The caller then ticks the screen at [`Playback::now`].
    pub fn feed(&mut self, mut sink: impl FnMut(Msg)) -> usize {
        let start = self.cursor;
        while let Some(offset) = self.timeline.frames.get(self.cursor).map(|f| f.offset) {
            if offset > self.position {
                break;
            }
            self.clock_until(offset, &mut sink);
            let f = &self.timeline.frames[self.cursor];
            let at = self.base + f.offset;
            let changed = observe(&mut self.link, &mut self.counter, None, f.header, &f.message, at);
            if self.link.target.is_some_and(|t| u32::from(t.system) == f.header.system_id) {
                sink(Msg::Telemetry(f.incoming(self.base)));
            }
            if changed || self.last_link.is_none_or(|t| f.offset >= t + LINK_PUBLISH) {
                self.last_link = Some(f.offset);
                sink(Msg::Link(self.link.clone()));
            }
            self.cursor += 1;
        }
        self.clock_until(self.position, &mut sink);
        self.cursor - start
    }

    /// The plans, ticks and rate-window closes due up to `offset`, each at its own log time.
    fn clock_until(&mut self, offset: Duration, sink: &mut impl FnMut(Msg)) {
        while let Some((at, plan)) = self.timeline.plans.get(self.plan_cursor)
            && *at <= offset
        {
            sink(Msg::Plan(plan.clone()));
            self.plan_cursor += 1;
        }
        loop {
            let second_due = self.second_start + SECOND;
            let next = self.next_tick.min(second_due);
            if next > offset {
                return;
            }
            if second_due <= self.next_tick {
                self.counter.tick_second(&mut self.link, SECOND);
                self.second_start = second_due;
                sink(Msg::Link(self.link.clone()));
            } else {
                sink(Msg::Tick(self.base + self.next_tick));
                self.next_tick += TICK;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::fixture::{heartbeat, position, statustext};
    use crate::tui::{App, update};
    use cyb_core::supervisor::FlightMode;
    use cyb_flightlog::{LogContents, LoggedFrame, LoggedPlan};
    use cyb_protocol::MavMessage;
    use cyb_protocol::dialect::{CYB_CONTROLLER_STATUS_DATA, MavSeverity};
    use cyb_protocol::framing::Encoder;

    const LOG_S: u64 = 20;

    /// 20 s of a flight, as a recorder would have logged it: a heartbeat a second (armed, flying
    /// the trajectory), the position at 30 Hz, the controller at 20 Hz, a status text at 3 s, and
    /// every 50th frame lost on the way.
    fn log() -> LogContents {
        let mut enc = Encoder::new(1, 1);
        let t0_ns = 1_700_000_000_000_000_000u64;
        let mut frames = Vec::new();
        let mut sent = 0u32;
        let mut send = |ms: u64, m: MavMessage| {
            let raw = enc.encode(&m);
            sent += 1;
            if !sent.is_multiple_of(50) {
                frames
                    .push(LoggedFrame { log_time_ns: t0_ns + ms * 1_000_000, raw: raw.raw_bytes().to_vec() });
            }
        };
        for ms in (0..=LOG_S * 1000).step_by(10) {
            let t = ms as f32 * 1e-3;
            if ms % 1000 == 0 {
                send(ms, MavMessage::HEARTBEAT(heartbeat(FlightMode::Trajectory)));
            }
            if ms == 3000 {
                send(ms, statustext(MavSeverity::MAV_SEVERITY_WARNING, "gust"));
            }
            if ms % 30 == 0 {
                send(ms, position(ms as u32, [t.sin(), t.cos(), -1.5], [t.cos(), -t.sin(), 0.0]));
            }
            if ms % 50 == 0 {
                send(
                    ms,
                    MavMessage::CYB_CONTROLLER_STATUS(CYB_CONTROLLER_STATUS_DATA {
                        time_boot_ms: ms as u32,
                        tracking_error: 0.02 + 0.01 * t.sin(),
                        solve_time_us: 900 + (ms % 70) as u32,
                        ..Default::default()
                    }),
                );
            }
        }
        // An upload accepted at 2 s: a path 2 m east and 1 m up, world ENU.
        let plans = vec![LoggedPlan {
            log_time_ns: t0_ns + 2_000_000_000,
            points_enu_m: vec![[0.0, 0.0, 1.0], [2.0, 0.0, 1.0]],
        }];
        LogContents { frames, plans, ..Default::default() }
    }

    fn playback() -> Playback {
        Playback::new(
            Timeline::of_log(&log()),
            "a.mcap".into(),
            crate::tui::fixture::t0(),
            1.0,
            Duration::ZERO,
            None,
        )
    }

    /// What the screen shows of a flight, for comparing two ways of getting there.
    fn state(app: &App) -> String {
        format!(
            "{:?}",
            (&app.flight, &app.history, &app.vehicle, &app.link, app.log.lines(), &app.plan_ned_m, app.now)
        )
    }

    /// Feeds an `App` the way the replay loop does, a fresh one after a seek back.
    fn feed(pb: &mut Playback, app: &mut App) {
        if pb.take_restart() {
            *app = fresh(pb);
        }
        pb.feed(|m| {
            assert_eq!(update(app, m), [], "a replay asks for nothing");
        });
        update(app, Msg::Replay(pb.status()));
        update(app, Msg::Tick(pb.now()));
    }

    fn fresh(pb: &Playback) -> App {
        let mut app = App::new(pb.base());
        update(&mut app, Msg::Replay(pb.status()));
        app
    }

    #[test]
    fn playing_through_in_ticks_and_seeking_to_the_end_leave_the_same_screen() {
        let mut played = playback();
        let mut a = fresh(&played);
        while !played.status().at_end() {
            played.advance(Duration::from_millis(50));
            feed(&mut played, &mut a);
        }
        let mut jumped = playback();
        let mut b = fresh(&jumped);
        jumped.seek_to(Duration::from_secs(LOG_S));
        feed(&mut jumped, &mut b);
        assert_eq!(state(&a), state(&b));
        // And the state is the flight's: every logged frame in, the losses counted, the rate
        // over a second of log time.
        // (The screen's copy of the link figures is the one published last, as live: up to
        // 20 ms of frames behind.)
        let frames = jumped.timeline().frames.len() as u64;
        assert_eq!(jumped.link.received, frames);
        assert!((frames - 3..=frames).contains(&b.link.received), "{} of {frames}", b.link.received);
        assert!(b.link.lost > 0 && b.link.lost <= frames / 45);
        let rate = b.link.msgs_per_s;
        assert!((40.0..60.0).contains(&rate), "about 54 msg/s logged, got {rate}");
        assert!(b.armed());
        assert!(b.log.lines().iter().any(|l| l.text.text.contains("gust")));
        assert_eq!(b.now, jumped.base() + Duration::from_secs(LOG_S));
    }

    #[test]
    fn a_seek_back_starts_over_and_ends_where_a_straight_play_would() {
        let mut straight = playback();
        let mut a = fresh(&straight);
        straight.seek_to(Duration::from_secs(8));
        feed(&mut straight, &mut a);
        let mut wandering = playback();
        let mut b = fresh(&wandering);
        wandering.seek_to(Duration::from_secs(15));
        feed(&mut wandering, &mut b);
        wandering.seek_by(-7.0);
        assert!(wandering.restart, "back means starting over");
        feed(&mut wandering, &mut b);
        assert_eq!(wandering.status().position, Duration::from_secs(8));
        assert_eq!(state(&a), state(&b));
        // A seek ahead does not start over.
        wandering.seek_by(5.0);
        assert!(!wandering.take_restart());
    }

    #[test]
    fn pause_speed_and_the_end() {
        let mut pb = playback();
        pb.advance(Duration::from_secs(2));
        assert_eq!(pb.status().position, Duration::from_secs(2));
        pb.toggle_pause();
        pb.advance(Duration::from_secs(5));
        assert_eq!(pb.status().position, Duration::from_secs(2), "paused");
        pb.toggle_pause();
        pb.step_speed(true);
        pb.step_speed(true);
        assert_eq!(pb.status().speed, 4.0);
        pb.advance(Duration::from_secs(1));
        assert_eq!(pb.status().position, Duration::from_secs(6));
        for _ in 0..20 {
            pb.step_speed(false);
        }
        assert_eq!(pb.status().speed, SPEEDS[0], "the slowest step holds");
        pb.step_speed(true);
        assert_eq!(pb.status().speed, SPEEDS[1]);
        pb.advance(Duration::from_secs(3600));
        let s = pb.status();
        assert!(s.at_end() && s.paused, "the end pauses: {s:?}");
        assert_eq!(s.position, Duration::from_secs(LOG_S));
        pb.toggle_pause();
        assert!(pb.take_restart(), "play at the end starts over");
        assert_eq!(pb.status().position, Duration::ZERO);
        assert!(!pb.status().paused);
        pb.seek_by(-3.0);
        assert_eq!(pb.status().position, Duration::ZERO, "no seeking before the start");
        pb.seek_by(1e9);
        assert_eq!(pb.status().position, Duration::from_secs(LOG_S), "nor past the end");
    }

    #[test]
    fn a_start_and_a_speed_between_steps() {
        let t = Timeline::of_log(&log());
        let mut pb = Playback::new(
            t.clone(),
            "a.mcap".into(),
            crate::tui::fixture::t0(),
            3.0,
            Duration::from_secs(99),
            None,
        );
        assert_eq!(pb.status().position, t.duration, "a start past the end is the end");
        pb.step_speed(true);
        assert_eq!(pb.status().speed, 4.0);
        let mut pb =
            Playback::new(t, "a.mcap".into(), crate::tui::fixture::t0(), 3.0, Duration::from_secs(5), None);
        pb.step_speed(false);
        assert_eq!(pb.status().speed, 2.0);
        let mut app = fresh(&pb);
        feed(&mut pb, &mut app);
        let newest = app.history.position.last().map(|p| p.time_s);
        assert!(newest.is_some_and(|s| (4.9..=5.0).contains(&s)), "fed up to the start: {newest:?}");
    }

    #[test]
    fn the_vehicle_the_log_names_counts_from_the_first_frame() {
        let mut enc = Encoder::new(1, 1);
        let mut frame = |ms: u64, m: MavMessage| LoggedFrame {
            log_time_ns: ms * 1_000_000,
            raw: enc.encode(&m).raw_bytes().to_vec(),
        };
        let log = LogContents {
            frames: vec![
                frame(0, crate::tui::fixture::param_value("MPC_W_CONTOUR", 2500.0)),
                frame(500, MavMessage::HEARTBEAT(heartbeat(FlightMode::Hold))),
                frame(600, position(600, [1.0, 2.0, -1.0], [0.0; 3])),
            ],
            ..Default::default()
        };
        let heard = |target| {
            let mut pb = Playback::new(
                Timeline::of_log(&log),
                "a".into(),
                crate::tui::fixture::t0(),
                1.0,
                Duration::ZERO,
                target,
            );
            let mut app = fresh(&pb);
            pb.seek_to(Duration::from_secs(1));
            feed(&mut pb, &mut app);
            (app.tuning.row(cyb_params::ParamId::MpcWContour).map(|r| r.value), app.link.received)
        };
        assert_eq!(heard(Some(Target { system: 1, component: 1 })), (Some(2500.0), 3));
        assert_eq!(heard(None), (None, 2), "without it, the vehicle is known from its heartbeat on");
    }

    #[test]
    fn the_logged_plan_is_drawn_from_its_time_on() {
        let mut pb = playback();
        let mut app = fresh(&pb);
        pb.seek_to(Duration::from_millis(1990));
        feed(&mut pb, &mut app);
        assert!(app.plan_ned_m.is_empty(), "not uploaded yet at 1.99 s");
        pb.seek_to(Duration::from_secs(2));
        feed(&mut pb, &mut app);
        assert_eq!(app.plan_ned_m, [[0.0, 0.0, -1.0], [0.0, 2.0, -1.0]], "ENU to local NED");
        pb.seek_to(Duration::from_secs(1));
        feed(&mut pb, &mut app);
        assert!(app.plan_ned_m.is_empty(), "a seek back to before the upload forgets it");
    }
}
