//! The one bus into the state: every input is a [`Msg`], and [`update`] is the only function that
//! changes the [`App`]. What the outside must then do comes back as [`Action`]s.
//!
//! ```text
//!  client (telemetry, link) ─┐
//!  terminal (keys)          ─┼─ Msg ──> update(&mut App) ──> Vec<Action> ──> client / recorder / quit
//!  timer (ticks), replies   ─┘               │
//!                                            └──> render(&App) (pure)
//! ```

use super::action::Action;
use super::keys;
use super::model::App;
use super::model::replay::ReplayStatus;
use super::model::trajectory::{LoadedTrajectory, Upload};
use super::model::tuning::Download;
use crate::client::{Incoming, LinkState};
use crossterm::event::KeyEvent;
use cyb_params::ParamId;
use cyb_protocol::dialect::MavSeverity;
use std::path::PathBuf;
use std::time::Instant;

/// How an [`Action`] the outside carried out ended, for the log.
#[derive(Clone, Debug, PartialEq)]
pub struct Reply {
    /// What was done.
    pub action: Action,
    /// Whether it was done (the vehicle accepted it, the file was written).
    pub accepted: bool,
    /// A failure on the laptop (a file, a check), not a refusal by the vehicle.
    pub local: bool,
    /// The result in words (`ACCEPTED`, `DENIED: arm denied: estimator not ready`, a link error).
    pub detail: String,
}

impl Reply {
    /// The vehicle's (or the link's) answer.
    pub fn vehicle(action: Action, accepted: bool, detail: impl Into<String>) -> Self {
        Self { action, accepted, local: false, detail: detail.into() }
    }

    /// An outcome on the laptop.
    pub fn local(action: Action, accepted: bool, detail: impl Into<String>) -> Self {
        Self { action, accepted, local: true, detail: detail.into() }
    }
}

/// One input (module docs).
#[derive(Clone, Debug)]
pub enum Msg {
    /// A message of the vehicle's.
    Telemetry(Incoming),
    /// A new copy of the link's state (figures and the last heartbeat).
    Link(LinkState),
    /// A key press.
    Key(KeyEvent),
    /// The clock: the time the screen is drawn for. Ticks should come at least every 100 ms, as
    /// key times and the closing of confirmations go by them.
    Tick(Instant),
    /// Whether telemetry is being recorded, as the recorder reports it.
    Recording(bool),
    /// The planned path, local NED [m], sampled from the uploaded trajectory.
    Plan(Vec<[f32; 3]>),
    /// The answer to an action.
    Reply(Reply),
    /// The trajectory files found at start.
    Catalogue(Vec<PathBuf>),
    /// The parameter download ended: how many values, or why it failed.
    ParamsDownloaded(Result<usize, String>),
    /// Load number `seq` of a trajectory file: read, planned and checked, or why it could not be.
    TrajectoryLoaded {
        /// The load's number ([`TrajectoryPanel::seq`](super::model::trajectory::TrajectoryPanel)).
        seq: u64,
        /// The file, or why it could not be read.
        result: Result<LoadedTrajectory, String>,
    },
    /// Where upload number `seq` is, and how it ended.
    Upload {
        /// The upload's number.
        seq: u64,
        /// Its state.
        state: Upload,
        /// Once accepted: the path as it will be flown, local NED [m].
        plan: Option<Vec<[f32; 3]>>,
    },
    /// A parameter set ended: the value the vehicle echoed, or why it did not take it.
    ParamSet {
        /// Which parameter.
        id: ParamId,
        /// The value asked for.
        asked: f32,
        /// The echo's value, or the refusal.
        result: Result<f32, String>,
    },
    /// Telemetry messages dropped so far because the screen fell behind.
    TelemetryMissed(u64),
    /// The telemetry is a log's, replayed, and this is where the replay is.
    Replay(ReplayStatus),
}

/// Applies `msg` to `app`; returns what the outside must do, in order.
pub fn update(app: &mut App, msg: Msg) -> Vec<Action> {
    match msg {
        Msg::Telemetry(incoming) => app.ingest(&incoming),
        Msg::Link(link) => {
            app.set_link(link);
            // The table is downloaded once the vehicle is known (a replay has no vehicle).
            if app.link.target.is_some()
                && app.tuning.download == Download::NotStarted
                && app.replay.is_none()
            {
                app.tuning.download = Download::Running;
                return vec![Action::DownloadParams];
            }
        }
        Msg::Key(key) => return keys::on_key(app, key),
        Msg::Tick(now) => {
            app.now = app.now.max(now);
            if app.ui.confirm().is_some_and(|c| !c.open_at(app.now)) {
                app.ui.overlay = None;
            }
        }
        Msg::Recording(on) => app.recording = on,
        Msg::Plan(path) => app.plan_ned_m = path,
        Msg::Catalogue(files) => app.trajectory.catalogue = files,
        Msg::ParamsDownloaded(Ok(_)) => app.tuning.download = Download::Done,
        Msg::ParamsDownloaded(Err(e)) => {
            app.log.note(app.now, MavSeverity::MAV_SEVERITY_ERROR, format!("parameter download failed: {e}"));
            app.tuning.download = Download::Failed(e);
        }
        Msg::TrajectoryLoaded { seq, result } => {
            if seq == app.trajectory.seq {
                match &result {
                    Ok(t) => {
                        let (severity, verdict) = match &t.check {
                            Ok(()) => (MavSeverity::MAV_SEVERITY_INFO, "feasible; u uploads it".to_string()),
                            Err(e) => (
                                MavSeverity::MAV_SEVERITY_WARNING,
                                format!("the vehicle would refuse it: {e}"),
                            ),
                        };
                        app.log.note(app.now, severity, format!("loaded {}: {verdict}", t.path.display()));
                    }
                    Err(e) => app.log.note(app.now, MavSeverity::MAV_SEVERITY_ERROR, e.clone()),
                }
            }
            app.trajectory.loaded(seq, result);
        }
        Msg::Upload { seq, state, plan } => {
            if let (Some(plan), true) = (plan, seq == app.trajectory.seq) {
                app.plan_ned_m = plan;
            }
            app.trajectory.upload_report(seq, state);
        }
        Msg::ParamSet { id, asked, result } => match result {
            Ok(echo) => app.tuning.confirmed(id, asked, echo),
            Err(_) => app.tuning.settled(id, asked),
        },
        Msg::TelemetryMissed(n) => app.telemetry_missed = n,
        Msg::Replay(status) => {
            if app.replay.is_none() {
                app.tuning.download = Download::FromLog;
            }
            app.replay = Some(status);
        }
        Msg::Reply(r) => {
            let (severity, text) = match (r.accepted, r.local) {
                (true, _) => (MavSeverity::MAV_SEVERITY_INFO, format!("{}: {}", r.action.label(), r.detail)),
                (false, true) => {
                    (MavSeverity::MAV_SEVERITY_ERROR, format!("{} failed: {}", r.action.label(), r.detail))
                }
                (false, false) => {
                    (MavSeverity::MAV_SEVERITY_ERROR, format!("{} refused: {}", r.action.label(), r.detail))
                }
            };
            app.log.note(app.now, severity, text);
        }
    }
    Vec::new()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::fixture::{self, at, hovering, incoming, link, position};
    use crate::tui::model::history::POSITION_CAPACITY;
    use crate::tui::model::samples::PositionSample;
    use crate::tui::model::ui::Request;
    use cyb_core::supervisor::FlightMode;
    use cyb_protocol::MavMessage;
    use cyb_protocol::dialect::CYB_CONTROLLER_STATUS_DATA;

    #[test]
    fn a_local_position_lands_in_the_history() {
        let mut app = App::new(fixture::t0());
        let actions =
            update(&mut app, incoming(position(12_345, [1.0, -2.0, -3.0], [0.3, 0.4, 0.0]), at(1.0)));
        assert_eq!(actions, []);
        let s = app.history.position.last().copied();
        let want = PositionSample {
            time_s: 12.345,
            position_ned_m: [1.0, -2.0, -3.0],
            velocity_ned_mps: [0.3, 0.4, 0.0],
        };
        assert_eq!(s, Some(want));
        assert!((want.speed_mps() - 0.5).abs() < 1e-6);
    }

    #[test]
    fn the_position_history_stops_at_its_capacity() {
        let mut app = App::new(fixture::t0());
        let extra = 25;
        for i in 0..POSITION_CAPACITY + extra {
            update(&mut app, incoming(position(i as u32, [i as f32, 0.0, 0.0], [0.0; 3]), at(0.0)));
        }
        let h = &app.history.position;
        assert_eq!((h.len(), h.dropped()), (POSITION_CAPACITY, extra as u64));
        assert_eq!(h.iter().next().map(|s| s.position_ned_m[0]), Some(extra as f32), "the oldest went first");
        assert_eq!(h.last().map(|s| s.position_ned_m[0]), Some((POSITION_CAPACITY + extra - 1) as f32));
        const { assert!(POSITION_CAPACITY >= 18_000, "ten minutes at 30 Hz") };
    }

    #[test]
    fn the_flight_rms_counts_while_flying_and_starts_over_at_arming() {
        let status = |err: f32| {
            incoming(
                MavMessage::CYB_CONTROLLER_STATUS(CYB_CONTROLLER_STATUS_DATA {
                    tracking_error: err,
                    ..Default::default()
                }),
                at(1.0),
            )
        };
        let mut app = App::new(fixture::t0());
        update(&mut app, Msg::Link(link(FlightMode::Idle, at(1.0))));
        update(&mut app, status(5.0));
        assert_eq!(app.tracking_rms_m(), None, "on the ground it is not tracking");
        assert_eq!(app.tracking_error_m(), Some(5.0), "but the error now is shown");
        update(&mut app, Msg::Link(link(FlightMode::Hold, at(2.0))));
        update(&mut app, status(0.3));
        update(&mut app, status(0.4));
        assert!((app.tracking_rms_m().unwrap() - (0.125f64).sqrt()).abs() < 1e-6);
        update(&mut app, Msg::Link(link(FlightMode::Disarmed, at(3.0))));
        assert!(app.tracking_rms_m().is_some(), "the last flight's figure stays after disarming");
        update(&mut app, Msg::Link(link(FlightMode::Idle, at(4.0))));
        assert_eq!(app.tracking_rms_m(), None, "a new arming starts a new flight");
    }

    #[test]
    fn the_fixture_figures() {
        let app = hovering();
        assert_eq!((app.armed(), app.mode_name(), app.phase().name()), (true, "hold", "hover"));
        let s = app.solve_time().unwrap();
        assert_eq!((s.mean_us, s.p99_us, s.max_us, s.samples), (1680.0, 5000, 5000, 5));
        assert_eq!(app.flight.rotor_at_limit[..4], [0, 0, 1, 0]);
        assert_eq!(app.log.lines().len(), 3);
    }

    #[test]
    fn the_table_is_downloaded_once_when_the_vehicle_is_first_heard() {
        let mut app = App::new(fixture::t0());
        assert_eq!(update(&mut app, Msg::Link(LinkState::default())), [], "no vehicle yet");
        assert_eq!(
            update(&mut app, Msg::Link(link(FlightMode::Disarmed, at(1.0)))),
            [Action::DownloadParams]
        );
        assert_eq!(update(&mut app, Msg::Link(link(FlightMode::Disarmed, at(2.0)))), [], "only once");
        update(&mut app, Msg::ParamsDownloaded(Err("timed out".into())));
        assert_eq!(
            update(&mut app, Msg::Link(link(FlightMode::Disarmed, at(3.0)))),
            [],
            "a failure is shown, not retried blindly"
        );
        assert!(app.log.lines().last().unwrap().text.text.contains("parameter download failed: timed out"));
    }

    #[test]
    fn ticks_move_the_clock_forward_only_and_close_stale_confirmations() {
        let mut app = App::new(fixture::t0());
        update(&mut app, Msg::Tick(at(5.0)));
        update(&mut app, Msg::Tick(at(4.0)));
        assert_eq!(app.now, at(5.0));
        let confirm = crate::tui::model::ui::Confirm { request: Request::Kill, opened_at: at(5.0) };
        app.ui.overlay = Some(crate::tui::model::ui::Overlay::Confirm(confirm));
        update(&mut app, Msg::Tick(at(5.5)));
        assert!(app.ui.confirm().is_some());
        update(&mut app, Msg::Tick(at(6.5)));
        assert!(app.ui.confirm().is_none());
    }

    #[test]
    fn replies_recording_and_the_plan_are_kept() {
        let mut app = App::new(fixture::t0());
        update(&mut app, Msg::Reply(Reply::vehicle(Action::Arm, false, "DENIED: estimator not ready")));
        update(&mut app, Msg::Reply(Reply::vehicle(Action::Hold, true, "ACCEPTED")));
        let texts: Vec<_> = app.log.lines().iter().map(|l| (l.text.level, l.text.text.clone())).collect();
        assert_eq!(
            texts,
            [
                ("error", "arm refused: DENIED: estimator not ready".to_string()),
                ("info", "hold: ACCEPTED".into())
            ]
        );
        update(&mut app, Msg::Recording(true));
        update(&mut app, Msg::Plan(vec![[0.0, 0.0, -1.0], [1.0, 0.0, -1.0]]));
        assert!(app.recording);
        assert_eq!(app.plan_ned_m.len(), 2);
    }

    #[test]
    fn a_synthetic_history_fills_every_history_through_update() {
        let app = App::synthetic(fixture::t0(), std::time::Duration::from_secs(11 * 60));
        let h = &app.history;
        assert_eq!(h.position.len(), POSITION_CAPACITY, "eleven minutes overflow the ten kept");
        assert!(h.position.dropped() > 0);
        assert!(!h.reference.is_empty() && !h.controller.is_empty() && !h.estimator.is_empty());
        assert!(!h.commands.is_empty() && !h.rpm.is_empty() && !h.progress.is_empty());
        assert!(!app.log.lines().is_empty());
        assert_eq!((app.armed(), app.phase().name()), (true, "trajectory"));
        let rms = app.tracking_rms_m().unwrap();
        assert!((0.03..0.06).contains(&rms), "{rms}");
    }
}
