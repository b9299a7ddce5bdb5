//! The next step, in words: what a new user should press now to get from a vehicle on the
//! ground to a flown trajectory. The footer shows it, so the screen itself guides the way from
//! `cyb sim` to a Split-S: arm, take off, pick a file, upload it, fly it, tune it.

use super::App;
use super::trajectory::Upload;
use super::ui::Page;
use super::vehicle::Phase;
use cyb_protocol::dialect::{CybOuterController, CybTrajectoryState};

/// How important the step is, for its colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tone {
    /// Waiting, nothing to press.
    Wait,
    /// A key to press.
    Do,
    /// Something is wrong.
    Trouble,
}

/// The next step for `app` (module docs).
pub fn next_step(app: &App) -> (Tone, String) {
    let say = |tone, s: &str| (tone, s.to_string());
    if let Some(r) = &app.replay {
        return if r.at_end() {
            say(Tone::Do, "end of the log: Space plays it again, Left goes back 5 s, q quits")
        } else if r.paused {
            say(Tone::Do, "paused: Space plays, Left/Right seek 5 s (Shift: 30 s), [ ] speed, q quits")
        } else {
            say(Tone::Wait, "replaying the log: Space pauses, Left/Right seek, [ ] speed, 0 restarts, ? keys")
        };
    }
    if app.link.closed.is_some() || app.heartbeat().is_none() {
        return say(Tone::Wait, "waiting for the vehicle's heartbeat");
    }
    let estimator_ready = app.history.estimator.last().is_some_and(|e| e.healthy);
    let t = &app.trajectory;
    let state = app.history.progress.last().map(|p| p.state);
    match app.phase() {
        Phase::Failsafe => say(Tone::Trouble, "FAILSAFE: see the messages; l lands, Ctrl-K twice kills"),
        Phase::Unknown => say(Tone::Wait, "waiting for a flight mode this ground station knows"),
        Phase::Disarmed if !estimator_ready => say(Tone::Wait, "waiting for the estimator to be ready"),
        Phase::Disarmed => say(Tone::Do, "press a, then y, to arm"),
        Phase::Idle => say(Tone::Do, "press t, then y, to take off"),
        Phase::Takeoff => say(Tone::Wait, "taking off…"),
        Phase::Landing | Phase::Landed => say(Tone::Wait, "landing…"),
        Phase::Trajectory => {
            let mpc = app.vehicle.controller.as_ref().is_some_and(|c| {
                matches!(
                    c.outer,
                    CybOuterController::CYB_OUTER_CONTROLLER_MPCTC
                        | CybOuterController::CYB_OUTER_CONTROLLER_NMPC
                )
            });
            if mpc {
                say(Tone::Do, "flying it: p tunes the MPC weights live, h holds, l lands")
            } else {
                say(
                    Tone::Do,
                    "flying it: type :ctrl outer mpctc Enter to fly MPCTC, p tunes, h holds, l lands",
                )
            }
        }
        Phase::Hover => {
            let on_plan = app.ui.page == Page::Plan;
            let go = if on_plan { "" } else { "press m, then " };
            match (&t.loaded, &t.upload) {
                (_, Upload::Sending { .. }) => say(Tone::Wait, "uploading…"),
                (Some(_), Upload::Accepted { .. })
                    if state == Some(CybTrajectoryState::CYB_TRAJECTORY_STATE_FINISHED) =>
                {
                    say(Tone::Do, "done: f flies it again, l lands, q quits once landed")
                }
                (Some(_), Upload::Accepted { .. }) => say(Tone::Do, "press f, then y, to fly it"),
                (Some(l), _) if l.check.is_err() => {
                    (Tone::Trouble, format!("{go}pick another file: the loaded one fails its check"))
                }
                (Some(_), Upload::Failed(_)) => {
                    (Tone::Trouble, format!("{go}u uploads again: the last upload failed"))
                }
                (Some(_), _) => (Tone::Do, format!("{go}u uploads it")),
                (None, _) if t.catalogue.is_empty() => (
                    Tone::Do,
                    format!("{go}o opens a trajectory file by its path (or start with --missions DIR)"),
                ),
                (None, _) => {
                    (Tone::Do, format!("{go}/splits_mid Enter, then Enter loads a Split-S (or any file)"))
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::fixture::{self, at, hovering, link};
    use crate::tui::model::trajectory::Upload;
    use crate::tui::update::{Msg, update};
    use cyb_core::supervisor::FlightMode;
    use std::path::PathBuf;

    #[test]
    fn the_steps_from_the_ground_to_a_flown_trajectory() {
        let mut app = App::new(fixture::t0());
        assert_eq!(next_step(&app).0, Tone::Wait);
        app = fixture::on_ground();
        assert!(next_step(&app).1.contains("estimator"), "no estimator status yet");
        let mut h = hovering();
        assert_eq!(
            next_step(&h),
            (
                Tone::Do,
                "press m, then o opens a trajectory file by its path (or start with --missions DIR)".into()
            )
        );
        update(&mut h, Msg::Catalogue(vec![PathBuf::from("m/indoor_splits_mid.toml")]));
        assert_eq!(
            next_step(&h).1,
            "press m, then /splits_mid Enter, then Enter loads a Split-S (or any file)"
        );
        h.ui.open(Page::Plan);
        fixture::load(&mut h, fixture::loaded_line(PathBuf::from("a.toml")));
        assert_eq!(next_step(&h), (Tone::Do, "u uploads it".into()));
        h.trajectory.upload = Upload::Accepted { id: 1, crc32: 2, count: 1, elapsed_ms: 3.0 };
        assert_eq!(next_step(&h).1, "press f, then y, to fly it");
        update(&mut h, Msg::Link(link(FlightMode::Trajectory, at(100.0))));
        assert_eq!(
            next_step(&h).1,
            "flying it: p tunes the MPC weights live, h holds, l lands",
            "the fixture flies MPCTC"
        );
        if let Some(c) = h.vehicle.controller.as_mut() {
            c.outer = CybOuterController::CYB_OUTER_CONTROLLER_GEOMETRIC;
        }
        assert!(next_step(&h).1.contains(":ctrl outer mpctc"));
        update(&mut h, Msg::Link(link(FlightMode::Idle, at(100.0))));
        assert_eq!(next_step(&h).1, "press t, then y, to take off");
    }
}
