//! The key map: what each key does, in which state.
//!
//! No single key can arm, take off, fly or kill:
//! - arm, takeoff and fly open a confirmation, which only `y` accepts; any other key cancels it,
//!   and it closes by itself after [`CONFIRM_TIMEOUT`](super::model::ui::CONFIRM_TIMEOUT);
//! - kill is Ctrl-K twice within [`KILL_WINDOW`](super::model::ui::KILL_WINDOW). The first
//!   Ctrl-K works from any state, over any overlay, and opens the kill dialog; any other key
//!   cancels it;
//! - quit asks first while the vehicle is armed.
//!
//! Hold, land and disarm act at once: they are what an operator reaches for when something goes
//! wrong, and the vehicle refuses a disarm in the air. Times are [`App::now`], the latest tick.
//! Only key presses count (not repeats or releases), and a letter with Ctrl or Alt is not the
//! letter.
//!
//! In a replay, the [`replay`] keys come first after the overlay, and nothing reaches a vehicle.
//!
//! Keys go first to the open overlay, then to the focused panel ([`tuning`], [`trajectory`]:
//! the keys they do not use fall through), then to the screen. [`line`] edits the footer's
//! prompts.

mod line;
mod replay;
mod trajectory;
mod tuning;

use super::action::Action;
use super::model::App;
use super::model::ui::{Confirm, Overlay, Page, Panel, Prompt, Request};
use crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

/// One line of the help overlay.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct KeyHelp {
    /// The key or keys, as shown.
    pub keys: &'static str,
    /// What they do.
    pub what: &'static str,
}

pub(super) const fn k(keys: &'static str, what: &'static str) -> KeyHelp {
    KeyHelp { keys, what }
}

/// Every key, in the order the help overlay lists them.
pub const KEY_MAP: &[KeyHelp] = &[
    k("?", "this help (Up Down scroll it, Esc or ? closes it)"),
    k("Esc", "close a dialog, the prompt or the zoom; back to the fly page"),
    k("p", "tune page: the parameter table beside the control panel"),
    k("m", "plan page: trajectory files beside the flight view"),
    k("Tab / Shift-Tab", "focus the next / previous panel of the page"),
    k("1-7", "focus a panel by its number"),
    k("z", "zoom the focused panel"),
    k("Up Down PgUp PgDn Home End", "move in the focused list, scroll the messages"),
    k("c", "clear the drawn paths"),
    k("a then y", "arm"),
    k("d", "disarm (refused in the air)"),
    k("t then y", "take off to the default height"),
    k("f then y", "fly the loaded trajectory"),
    k("h", "hold where the vehicle is"),
    k("l", "land where the vehicle is"),
    k("Ctrl-K Ctrl-K", "KILL the motors (twice within 1 s)"),
    k("r", "start / stop recording"),
    k(":", "command prompt (Enter runs, Esc closes, Ctrl-U clears)"),
    k("q / Ctrl-C", "quit (asks first while armed)"),
];

/// The tuning panel's keys (6 Tuning focused), for the help overlay.
pub const TUNING_KEYS: &[KeyHelp] = &[
    k("Left Right", "previous / next group"),
    k("/", "search the names"),
    k("Enter or e", "edit the value (Up Down step it, Enter applies)"),
    k("u", "revert it to its startup value"),
    k("U", "revert every change (asks first)"),
    k("v", "show only the changes since startup (the diff)"),
    k("w", "save the table to a file"),
    k("g", "download the table again"),
];

/// The trajectory panel's keys (7 Trajectory focused), for the help overlay.
pub const TRAJECTORY_KEYS: &[KeyHelp] = &[
    k("Enter", "load and check the selected file"),
    k("/", "filter the list"),
    k("o", "open a file by its path"),
    k("u", "upload the loaded file, starting where the vehicle is"),
    k("f then y", "fly it"),
    k("s", "stop it: hold where the vehicle is"),
];

/// Lines a page key scrolls the log by, and rows it moves a list's selection by.
const PAGE_LINES: usize = 10;

/// How far a navigation key moves a list's selection (Up, Down, PgUp, PgDn, Home, End), for the
/// panels with a list; `None` for any other key.
pub(super) fn list_step(key: &KeyEvent) -> Option<isize> {
    Some(match key.code {
        KeyCode::Up => -1,
        KeyCode::Down => 1,
        KeyCode::PageUp => -(PAGE_LINES as isize),
        KeyCode::PageDown => PAGE_LINES as isize,
        KeyCode::Home => isize::MIN,
        KeyCode::End => isize::MAX,
        _ => return None,
    })
}

/// Whether `key` is the character `c`, typed without Ctrl or Alt (Shift is part of the
/// character).
pub(super) fn is_char(key: &KeyEvent, c: char) -> bool {
    key.code == KeyCode::Char(c) && !key.modifiers.intersects(KeyModifiers::CONTROL | KeyModifiers::ALT)
}

/// Whether `key` is Ctrl and the letter `c`.
pub(super) fn is_ctrl(key: &KeyEvent, c: char) -> bool {
    key.modifiers.contains(KeyModifiers::CONTROL)
        && matches!(key.code, KeyCode::Char(k) if k.eq_ignore_ascii_case(&c))
}

pub use replay::REPLAY_KEYS;

/// Handles one key (module docs).
pub fn on_key(app: &mut App, key: KeyEvent) -> Vec<Action> {
    if key.kind != KeyEventKind::Press {
        return Vec::new();
    }
    if app.replay.is_none() {
        return dispatch(app, key);
    }
    if app.ui.overlay.is_none()
        && let Some(actions) = replay::on_key(app, &key)
    {
        return actions;
    }
    let actions = dispatch(app, key);
    replay::keep_local(app, actions)
}

/// The overlay's, the focused panel's or the screen's answer to a key press.
fn dispatch(app: &mut App, key: KeyEvent) -> Vec<Action> {
    // Over everything, a prompt too: the first Ctrl-K closes it and opens the kill dialog.
    if is_ctrl(&key, 'k') {
        return kill_key(app);
    }
    match app.ui.overlay.take() {
        Some(Overlay::Confirm(c)) => confirm_key(app, c, &key),
        Some(Overlay::Help) => {
            let closes =
                key.code == KeyCode::Esc || is_char(&key, '?') || is_char(&key, 'q') || is_ctrl(&key, 'c');
            let s = &mut app.ui.help_scroll;
            match key.code {
                KeyCode::Up => *s = s.saturating_sub(1),
                KeyCode::Down => *s = s.saturating_add(1),
                KeyCode::PageUp => *s = s.saturating_sub(PAGE_LINES),
                KeyCode::PageDown => *s = s.saturating_add(PAGE_LINES),
                KeyCode::Home => *s = 0,
                _ => {}
            }
            if !closes {
                app.ui.overlay = Some(Overlay::Help);
            }
            Vec::new()
        }
        Some(Overlay::Prompt(p)) => line::on_key(app, p, &key),
        None => {
            let focused = match app.ui.focus {
                Panel::Tuning => tuning::on_key(app, &key),
                Panel::Trajectory => trajectory::on_key(app, &key),
                _ => None,
            };
            focused.unwrap_or_else(|| screen_key(app, &key))
        }
    }
}

/// The first Ctrl-K opens the kill dialog; a second one while it is open kills.
fn kill_key(app: &mut App) -> Vec<Action> {
    if let Some(c) = app.ui.confirm()
        && c.request == Request::Kill
        && c.open_at(app.now)
    {
        app.ui.overlay = None;
        return vec![Action::Kill];
    }
    ask(app, Request::Kill);
    Vec::new()
}

pub(super) fn ask(app: &mut App, request: Request) {
    app.ui.overlay = Some(Overlay::Confirm(Confirm { request, opened_at: app.now }));
}

/// `y` accepts an open confirmation (but not the kill dialog); any other key closes it.
fn confirm_key(app: &mut App, c: Confirm, key: &KeyEvent) -> Vec<Action> {
    if !is_char(key, 'y') || !c.open_at(app.now) {
        return Vec::new();
    }
    match c.request {
        Request::Arm => vec![Action::Arm],
        Request::Takeoff { altitude_m } => vec![Action::Takeoff { altitude_m }],
        Request::Fly => vec![Action::Fly],
        Request::Quit => vec![Action::Quit],
        Request::Revert { id, value } => tuning::revert(app, id, value),
        Request::RevertAll { .. } => tuning::revert_all(app),
        Request::Kill => Vec::new(),
    }
}

/// The keys of the whole screen.
fn screen_key(app: &mut App, key: &KeyEvent) -> Vec<Action> {
    if is_ctrl(key, 'c') || is_char(key, 'q') {
        // A replay's armed vehicle is the log's: quitting stops nothing (and a dialog would close
        // by log time, in a blink at 64×).
        if app.armed() && app.replay.is_none() {
            ask(app, Request::Quit);
            return Vec::new();
        }
        return vec![Action::Quit];
    }
    let KeyCode::Char(c) = key.code else {
        navigation_key(app, key);
        return Vec::new();
    };
    if key.modifiers.intersects(KeyModifiers::CONTROL | KeyModifiers::ALT) {
        return Vec::new();
    }
    match c {
        '?' => {
            app.ui.overlay = Some(Overlay::Help);
            app.ui.help_scroll = 0;
        }
        ':' => app.ui.overlay = Some(Overlay::Prompt(Prompt::default())),
        'p' => app.ui.open(if app.ui.page == Page::Tune { Page::Fly } else { Page::Tune }),
        'm' => app.ui.open(if app.ui.page == Page::Plan { Page::Fly } else { Page::Plan }),
        'a' => ask(app, Request::Arm),
        't' => ask(app, Request::Takeoff { altitude_m: None }),
        'f' => ask(app, Request::Fly),
        'd' => return vec![Action::Disarm],
        'h' => return vec![Action::Hold],
        'l' => return vec![Action::Land],
        'r' => return vec![if app.recording { Action::StopRecording } else { Action::StartRecording }],
        'c' => app.history.clear_paths(),
        'z' => app.ui.zoomed = !app.ui.zoomed,
        d @ '1'..='9' => {
            if let Some(p) = d.to_digit(10).and_then(|n| Panel::numbered(n as usize)) {
                app.ui.show(p);
            }
        }
        _ => {}
    }
    Vec::new()
}

/// Focus, zoom and scrolling.
fn navigation_key(app: &mut App, key: &KeyEvent) {
    let ui = &mut app.ui;
    let newest_line = app.log.lines().len().saturating_sub(1);
    let scroll = |by: isize, ui: &mut super::model::ui::Ui| {
        if ui.focus == Panel::Messages {
            ui.log_scroll = ui.log_scroll.saturating_add_signed(by).min(newest_line);
        }
    };
    match key.code {
        KeyCode::Tab => ui.cycle_focus(true),
        KeyCode::BackTab => ui.cycle_focus(false),
        KeyCode::Esc if ui.zoomed => ui.zoomed = false,
        KeyCode::Esc => ui.open(Page::Fly),
        KeyCode::Up => scroll(1, ui),
        KeyCode::Down => scroll(-1, ui),
        KeyCode::PageUp => scroll(PAGE_LINES as isize, ui),
        KeyCode::PageDown => scroll(-(PAGE_LINES as isize), ui),
        KeyCode::Home => scroll(isize::MAX, ui),
        KeyCode::End => scroll(isize::MIN, ui),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::fixture::{self, at, hovering, link};
    use crate::tui::update::{Msg, update};
    use cyb_core::supervisor::FlightMode;
    use std::time::Duration;

    fn press(code: KeyCode, modifiers: KeyModifiers) -> Msg {
        Msg::Key(KeyEvent::new(code, modifiers))
    }
    fn ch(c: char) -> Msg {
        press(KeyCode::Char(c), KeyModifiers::NONE)
    }
    fn ctrl(c: char) -> Msg {
        press(KeyCode::Char(c), KeyModifiers::CONTROL)
    }
    /// A disarmed vehicle, heard at 10 s, the clock at 10 s.
    fn disarmed() -> App {
        let mut app = App::new(fixture::t0());
        update(&mut app, Msg::Link(link(FlightMode::Disarmed, at(10.0))));
        update(&mut app, Msg::Tick(at(10.0)));
        app
    }
    fn keys(app: &mut App, msgs: impl IntoIterator<Item = Msg>) -> Vec<Action> {
        msgs.into_iter().flat_map(|m| update(app, m)).collect()
    }

    #[test]
    fn arming_needs_a_then_y_and_anything_else_cancels() {
        let mut app = disarmed();
        assert_eq!(keys(&mut app, [ch('a')]), []);
        assert_eq!(app.ui.confirm().map(|c| c.request), Some(Request::Arm));
        assert_eq!(keys(&mut app, [ch('y')]), [Action::Arm]);
        assert_eq!(app.ui.overlay, None, "the dialog closes once answered");
        assert_eq!(keys(&mut app, [ch('a'), ch('n'), ch('y')]), [], "n cancels; a later y is only a y");
        assert_eq!(keys(&mut app, [ch('a'), ch('x'), ch('y')]), []);
        assert_eq!(keys(&mut app, [ch('a'), press(KeyCode::Esc, KeyModifiers::NONE), ch('y')]), []);
        assert_eq!(keys(&mut app, [ch('a'), press(KeyCode::Char('y'), KeyModifiers::CONTROL)]), []);
        assert_eq!(keys(&mut app, [ctrl('a'), ch('y')]), [], "Ctrl-A is not a");
    }

    #[test]
    fn a_confirmation_left_open_closes_by_itself() {
        let mut app = disarmed();
        keys(&mut app, [ch('a')]);
        update(&mut app, Msg::Tick(at(15.0)));
        assert!(app.ui.confirm().is_some(), "still open after 5 s");
        update(&mut app, Msg::Tick(at(21.0)));
        assert_eq!(app.ui.overlay, None);
        assert_eq!(keys(&mut app, [ch('y')]), []);
    }

    #[test]
    fn takeoff_and_fly_ask_first_hold_land_and_disarm_do_not() {
        let mut app = hovering();
        assert_eq!(keys(&mut app, [ch('t')]), []);
        assert_eq!(keys(&mut app, [ch('y')]), [Action::Takeoff { altitude_m: None }]);
        assert_eq!(keys(&mut app, [ch('f'), ch('y')]), [Action::Fly]);
        assert_eq!(keys(&mut app, [ch('h'), ch('l'), ch('d')]), [Action::Hold, Action::Land, Action::Disarm]);
        assert_eq!(keys(&mut app, [ch('r')]), [Action::StartRecording]);
        update(&mut app, Msg::Recording(true));
        assert_eq!(keys(&mut app, [ch('r')]), [Action::StopRecording]);
    }

    #[test]
    fn quit_asks_first_only_while_armed() {
        let mut app = disarmed();
        assert_eq!(keys(&mut app, [ch('q')]), [Action::Quit]);
        assert_eq!(keys(&mut app, [ctrl('c')]), [Action::Quit]);
        let mut app = hovering();
        assert!(app.armed());
        assert_eq!(keys(&mut app, [ch('q')]), []);
        assert_eq!(app.ui.confirm().map(|c| c.request), Some(Request::Quit));
        assert_eq!(keys(&mut app, [ch('n')]), [], "n stays");
        assert_eq!(keys(&mut app, [ctrl('c'), ch('y')]), [Action::Quit]);
    }

    #[test]
    fn kill_is_ctrl_k_twice_within_a_second() {
        let mut app = hovering();
        assert_eq!(keys(&mut app, [ctrl('k')]), []);
        assert_eq!(app.ui.confirm().map(|c| c.request), Some(Request::Kill));
        assert_eq!(keys(&mut app, [ctrl('k')]), [Action::Kill]);
        assert_eq!(app.ui.overlay, None);
        // Too slow: the first one has expired, the second opens the dialog again.
        keys(&mut app, [ctrl('k')]);
        let later = app.now + Duration::from_millis(1500);
        update(&mut app, Msg::Tick(later));
        assert_eq!(keys(&mut app, [ctrl('k')]), []);
        assert_eq!(app.ui.confirm().map(|c| c.request), Some(Request::Kill));
        // Any other key cancels it; y does not kill.
        assert_eq!(keys(&mut app, [ch('y'), ctrl('k')]), []);
        assert_eq!(keys(&mut app, [ch('x'), ctrl('k')]), []);
        // It works over any overlay, a prompt too (the parameter edit of the tune page above all).
        let mut app = hovering();
        assert_eq!(keys(&mut app, [ch('?'), ctrl('k'), ctrl('k')]), [Action::Kill]);
        assert_eq!(keys(&mut app, [ch(':'), ch('s'), ctrl('k'), ctrl('k')]), [Action::Kill]);
        let mut app = fixture::tuned(hovering());
        assert_eq!(keys(&mut app, [ch('p'), press(KeyCode::Enter, KeyModifiers::NONE)]), []);
        assert!(matches!(app.ui.overlay, Some(Overlay::Prompt(_))), "editing a value");
        assert_eq!(keys(&mut app, [ctrl('k'), ctrl('k')]), [Action::Kill]);
        assert_eq!(keys(&mut app, [ch('a'), ctrl('k'), ctrl('k')]), [Action::Kill]);
        assert_eq!(keys(&mut app, [ch('K'), ch('k'), ch('K')]), [], "K alone is nothing");
    }

    #[test]
    fn no_single_key_arms_takes_off_flies_or_kills() {
        let dangerous = |a: &Action| {
            matches!(a, Action::Arm | Action::Kill | Action::Fly | Action::Takeoff { .. } | Action::Quit)
        };
        let mut codes: Vec<KeyCode> = (' '..='~').map(KeyCode::Char).collect();
        codes.extend([
            KeyCode::Enter,
            KeyCode::Esc,
            KeyCode::Tab,
            KeyCode::BackTab,
            KeyCode::Backspace,
            KeyCode::F(1),
        ]);
        // Every panel of every page focused, with a table heard, a file loaded and a value changed,
        // so that the panels' own keys have something to act on.
        let focused: Vec<Panel> = Panel::ALL.to_vec();
        for armed in [false, true] {
            for &panel in &focused {
                for &code in &codes {
                    for modifiers in
                        [KeyModifiers::NONE, KeyModifiers::CONTROL, KeyModifiers::ALT, KeyModifiers::SHIFT]
                    {
                        let mut app = fixture::tuned(if armed { hovering() } else { disarmed() });
                        fixture::load(&mut app, fixture::loaded_line("m/a.toml".into()));
                        fixture::heard(&mut app, "CTL_OUTER", 0.0);
                        fixture::heard(&mut app, "MPC_W_CONTOUR", 100.0);
                        app.ui.show(panel);
                        let actions = keys(&mut app, [press(code, modifiers)]);
                        let quit_when_disarmed = !armed && actions == [Action::Quit];
                        let set_when_disarmed =
                            !armed && actions.iter().all(|a| matches!(a, Action::SetParam { .. }));
                        let sets_in_flight =
                            armed && actions.iter().any(|a| matches!(a, Action::SetParam { .. }));
                        assert!(
                            (quit_when_disarmed || !actions.iter().any(dangerous))
                                && (set_when_disarmed || !sets_in_flight),
                            "{code:?} {modifiers:?} on {panel:?} (armed {armed}) gave {actions:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn releases_and_repeats_are_not_presses() {
        let mut app = disarmed();
        let release = KeyEvent::new_with_kind(KeyCode::Char('a'), KeyModifiers::NONE, KeyEventKind::Release);
        update(&mut app, Msg::Key(release));
        assert_eq!(app.ui.overlay, None);
        keys(&mut app, [ch('a')]);
        let repeat = KeyEvent::new_with_kind(KeyCode::Char('y'), KeyModifiers::NONE, KeyEventKind::Repeat);
        assert_eq!(update(&mut app, Msg::Key(repeat)), []);
        assert!(app.ui.confirm().is_some());
    }

    #[test]
    fn help_focus_zoom_and_scroll() {
        let mut app = hovering();
        keys(&mut app, [ch('?')]);
        assert_eq!(app.ui.overlay, Some(Overlay::Help));
        keys(&mut app, [ch('a')]);
        assert_eq!(app.ui.overlay, Some(Overlay::Help), "keys do not act behind the help");
        keys(&mut app, [press(KeyCode::Esc, KeyModifiers::NONE)]);
        assert_eq!(app.ui.overlay, None);
        assert_eq!(app.ui.focus, Panel::Flight);
        keys(&mut app, [press(KeyCode::Tab, KeyModifiers::NONE)]);
        assert_eq!(app.ui.focus, Panel::Estimator);
        keys(
            &mut app,
            [press(KeyCode::BackTab, KeyModifiers::SHIFT), press(KeyCode::BackTab, KeyModifiers::SHIFT)],
        );
        assert_eq!(app.ui.focus, Panel::Messages);
        keys(&mut app, [ch('3')]);
        assert_eq!(app.ui.focus, Panel::Control);
        keys(&mut app, [ch('z')]);
        assert!(app.ui.zoomed);
        keys(&mut app, [press(KeyCode::Esc, KeyModifiers::NONE)]);
        assert!(!app.ui.zoomed);
        keys(
            &mut app,
            [ch('5'), press(KeyCode::Up, KeyModifiers::NONE), press(KeyCode::PageUp, KeyModifiers::NONE)],
        );
        assert_eq!(app.ui.log_scroll, 2, "three lines: at most two back");
        keys(&mut app, [press(KeyCode::End, KeyModifiers::NONE)]);
        assert_eq!(app.ui.log_scroll, 0);
        keys(&mut app, [ch('c')]);
        assert!(app.history.position.is_empty() && app.history.reference.is_empty());
        assert!(!app.history.controller.is_empty(), "only the paths are cleared");
    }

    #[test]
    fn the_prompt_runs_commands_and_asks_before_a_takeoff() {
        let mut app = hovering();
        let typed = |s: &str| s.chars().map(ch).collect::<Vec<_>>();
        let enter = || press(KeyCode::Enter, KeyModifiers::NONE);
        let mut msgs = vec![ch(':')];
        msgs.extend(typed("set INDI_RATE_K_X 40"));
        msgs.push(enter());
        assert_eq!(
            keys(&mut app, msgs),
            [Action::SetParam { name: "INDI_RATE_K_X".into(), value: "40.0".into() }]
        );
        assert_eq!(app.ui.overlay, None);
        let mut msgs = vec![ch(':')];
        msgs.extend(typed("takeoff 2x"));
        msgs.extend([press(KeyCode::Backspace, KeyModifiers::NONE), enter()]);
        assert_eq!(keys(&mut app, msgs), []);
        assert_eq!(app.ui.confirm().map(|c| c.request), Some(Request::Takeoff { altitude_m: Some(2.0) }));
        assert_eq!(keys(&mut app, [ch('y')]), [Action::Takeoff { altitude_m: Some(2.0) }]);
        let mut msgs = vec![ch(':')];
        msgs.extend(typed("fly"));
        msgs.push(enter());
        assert_eq!(keys(&mut app, msgs), []);
        let error = app.ui.prompt().and_then(|p| p.error.clone()).unwrap_or_default();
        assert!(error.contains("unknown command 'fly'"), "{error}");
        keys(&mut app, [press(KeyCode::Esc, KeyModifiers::NONE)]);
        assert_eq!(app.ui.overlay, None);
    }
}
