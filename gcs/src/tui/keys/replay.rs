//! The keys of a replay (`cyb replay FILE`), which go before the focused panel's: Space pauses,
//! Left and Right seek (unless the tuning table has the focus: there they change the group),
//! Shift with them seeks further, `[` and `]` change the speed, `0` starts over.
//!
//! A replay has no vehicle. The keys that would command one say so in the log instead of opening
//! their confirmation, and whatever else would reach the vehicle (a prompt command, a parameter
//! edit, an upload) is kept from it by [`keep_local`], with the state that waited for its answer
//! put back.

use super::{KeyHelp, is_char, is_ctrl, k};
use crate::param_text::parse_setting;
use crate::tui::action::{Action, ReplayControl};
use crate::tui::model::App;
use crate::tui::model::trajectory::Upload;
use crate::tui::model::tuning::Download;
use crate::tui::model::ui::Panel;
use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use cyb_protocol::dialect::MavSeverity;

/// A seek by Left or Right [s].
pub const SEEK_S: f64 = 5.0;
/// A seek by Shift-Left or Shift-Right [s].
pub const LONG_SEEK_S: f64 = 30.0;

/// The replay's keys, for the help overlay.
pub const REPLAY_KEYS: &[KeyHelp] = &[
    k("Space", "pause / play (at the end: from the start)"),
    k("Left Right", "back / ahead 5 s (Shift: 30 s)"),
    k("[ ]", "slower / faster (1/16 to 64 times)"),
    k("0", "back to the start"),
];

/// The replay's answer to `key`; `None` for a key it leaves to the rest.
pub(super) fn on_key(app: &mut App, key: &KeyEvent) -> Option<Vec<Action>> {
    let control = |c| Some(vec![Action::Replay(c)]);
    let shift = key.modifiers.contains(KeyModifiers::SHIFT);
    let seek_s = if shift { LONG_SEEK_S } else { SEEK_S };
    let tuning_owns_arrows = app.ui.focus == Panel::Tuning && !shift;
    match key.code {
        KeyCode::Char(' ') => control(ReplayControl::TogglePause),
        KeyCode::Left if !tuning_owns_arrows => control(ReplayControl::SeekBy(-seek_s)),
        KeyCode::Right if !tuning_owns_arrows => control(ReplayControl::SeekBy(seek_s)),
        _ if is_char(key, '[') => control(ReplayControl::Speed(false)),
        _ if is_char(key, ']') => control(ReplayControl::Speed(true)),
        _ if is_char(key, '0') => control(ReplayControl::Restart),
        _ if is_ctrl(key, 'k') || ['a', 't', 'f', 'd', 'h', 'l'].iter().any(|&c| is_char(key, c)) => {
            no_vehicle(app, "the vehicle keys do nothing");
            Some(Vec::new())
        }
        _ if is_char(key, 'r') => {
            app.log.note(
                app.now,
                MavSeverity::MAV_SEVERITY_INFO,
                "a replay records nothing: the log is the record",
            );
            Some(Vec::new())
        }
        _ => None,
    }
}

fn no_vehicle(app: &mut App, what: &str) {
    app.log.note(
        app.now,
        MavSeverity::MAV_SEVERITY_WARNING,
        format!("this is a replay of a log, with no vehicle: {what}"),
    );
}

/// The actions of a key in a replay: those the vehicle would carry out are dropped, each with a
/// note, and what waited for their answer is put back (module docs).
pub(super) fn keep_local(app: &mut App, actions: Vec<Action>) -> Vec<Action> {
    actions
        .into_iter()
        .filter(|a| {
            if !a.needs_vehicle() {
                return true;
            }
            match a {
                Action::DownloadParams => app.tuning.download = Download::FromLog,
                Action::SetParam { name, value } => {
                    if let Ok((id, asked)) = parse_setting(name, value) {
                        app.tuning.settled(id, asked);
                    }
                }
                Action::UploadTrajectory { seq, .. } => {
                    app.trajectory.upload_report(*seq, Upload::Failed("a replay has no vehicle".into()));
                }
                _ => {}
            }
            no_vehicle(app, &format!("{} was not sent", a.label()));
            false
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::fixture::{hovering, press, replay_status, typed};
    use crate::tui::update::{Msg, update};

    /// The hovering vehicle, as a replay shows it.
    fn replaying() -> App {
        let mut app = hovering();
        update(&mut app, Msg::Replay(replay_status(3.0, false)));
        app
    }

    fn shifted(app: &mut App, code: KeyCode) -> Vec<Action> {
        update(app, Msg::Key(KeyEvent::new(code, KeyModifiers::SHIFT)))
    }

    fn last_note(app: &App) -> String {
        app.log.lines().last().map(|l| l.text.text.clone()).unwrap_or_default()
    }

    #[test]
    fn the_replay_keys_move_the_replay() {
        let mut app = replaying();
        assert_eq!(typed(&mut app, " "), [Action::Replay(ReplayControl::TogglePause)]);
        assert_eq!(press(&mut app, KeyCode::Left), [Action::Replay(ReplayControl::SeekBy(-SEEK_S))]);
        assert_eq!(press(&mut app, KeyCode::Right), [Action::Replay(ReplayControl::SeekBy(SEEK_S))]);
        assert_eq!(shifted(&mut app, KeyCode::Left), [Action::Replay(ReplayControl::SeekBy(-LONG_SEEK_S))]);
        assert_eq!(
            typed(&mut app, "[]0"),
            [
                Action::Replay(ReplayControl::Speed(false)),
                Action::Replay(ReplayControl::Speed(true)),
                Action::Replay(ReplayControl::Restart),
            ]
        );
        // The tuning table keeps its arrows; Shift still seeks there.
        app.ui.show(Panel::Tuning);
        assert_eq!(press(&mut app, KeyCode::Right), []);
        assert_eq!(shifted(&mut app, KeyCode::Right), [Action::Replay(ReplayControl::SeekBy(LONG_SEEK_S))]);
        // Live, the same keys are not the replay's.
        let mut live = hovering();
        assert_eq!(typed(&mut live, " []0"), []);
    }

    #[test]
    fn nothing_reaches_a_vehicle_in_a_replay() {
        let mut app = replaying();
        for c in ["a", "t", "f", "d", "h", "l"] {
            assert_eq!(typed(&mut app, c), [], "{c}");
            assert_eq!(app.ui.overlay, None, "{c} opens no confirmation");
            assert!(last_note(&app).contains("replay of a log"), "{c}: {}", last_note(&app));
        }
        assert_eq!(typed(&mut app, "y"), []);
        assert_eq!(press(&mut app, KeyCode::Char('r')), []);
        assert!(last_note(&app).contains("records nothing"));
        // A prompt command is refused, and the parameter it would have set is not left waiting.
        let mut actions = typed(&mut app, ":set MPC_W_CONTOUR 80");
        actions.extend(press(&mut app, KeyCode::Enter));
        assert_eq!(actions, []);
        let note = last_note(&app);
        assert!(note.contains("set MPC_W_CONTOUR 80") && note.ends_with("was not sent"), "{note}");
        assert!(app.tuning.rows().iter().all(|r| r.pending.is_none()), "nothing waits for an echo");
        // The table says where its values come from; g downloads nothing.
        assert_eq!(app.tuning.download, Download::FromLog);
        app.ui.show(Panel::Tuning);
        assert_eq!(typed(&mut app, "g"), []);
        assert_eq!(app.tuning.download, Download::FromLog);
        // Quitting does not ask, though the logged vehicle is armed: nothing flies.
        app.ui.show(Panel::Flight);
        assert!(app.armed());
        assert_eq!(typed(&mut app, "q"), [Action::Quit]);
    }
}
