//! `cyb replay FILE [--speed X] [--start S]`: a flight log played in the TUI, the screen `cyb tui`
//! shows of a live vehicle, with pause, seek and speed ([`crate::replay`]).
//!
//! The loop is the live one's without a link: every tick the [`Playback`] clock moves by the
//! wall time that passed (times the speed), the frames up to it go to the `App` as telemetry,
//! and the screen is drawn for the log time reached. The replay keys come back as
//! `Action::Replay`; a seek back starts a fresh `App` (keeping the page, the focus and the loaded
//! trajectory file) and feeds it the log again up to the new position. Nothing is sent anywhere:
//! what would go to a vehicle is refused with a note, and the actions on the laptop (saving the
//! parameter table the log holds, loading a trajectory file) work as live.

use super::error::{CliError, CliResult};
use super::replay_cmd::ReplayArgs;
use super::tui_cmd::{REPLY_QUEUE, perform_local};
use super::tui_terminal::TuiTerminal;
use crate::client::Target;
use crate::replay::{Playback, Timeline};
use crate::tui::action::ReplayControl;
use crate::tui::{Action, App, Msg, Reply, TICK, render, update};
use cyb_flightlog::read_file;
use cyb_protocol::dialect::MavSeverity;
use std::time::{Duration, Instant};
use tokio::sync::mpsc;

/// `cyb replay FILE` without `--to` (module docs).
pub async fn run(a: &ReplayArgs) -> CliResult {
    let name = a.file.display().to_string();
    let log = read_file(&a.file).map_err(|e| CliError::input(e.to_string()))?;
    let timeline = Timeline::of_log(&log);
    if timeline.frames.is_empty() {
        return Err(CliError::input(format!("{name}: no MAVLink frames of our dialect to replay")));
    }
    let span_s = timeline.duration.as_secs_f64();
    if a.start > span_s {
        return Err(CliError::input(format!("--start {}: {name} is {span_s:.1} s long", a.start)));
    }
    let mut notes = vec![format!(
        "replaying {name}: {} frames over {span_s:.1} s; ? lists the keys",
        timeline.frames.len()
    )];
    if let Some(t) = &log.truncated {
        notes.push(format!("{name} was cut short; it plays up to there ({t}); cyb log recover rewrites it"));
    }
    if timeline.undecoded > 0 {
        notes
            .push(format!("{} frames of {name} are not of our dialect and are left out", timeline.undecoded));
    }
    let start = Duration::from_secs_f64(a.start);
    let target = logged_vehicle(&log);
    let mut pb = Playback::new(timeline, name, Instant::now(), a.speed, start, target);
    let mut tt = TuiTerminal::open()?;
    let (reply_tx, mut replies) = mpsc::channel(REPLY_QUEUE);
    let result = async {
        let mut app = App::new(pb.base());
        begin(&mut app, &pb, &notes);
        feed(&mut pb, &mut app, &notes);
        let mut tick = tokio::time::interval(TICK);
        tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
        let mut tasks = tokio::task::JoinSet::new();
        let mut last = Instant::now();
        loop {
            let msg = tokio::select! {
                _ = tt.term.recv() => return Ok(()),
                _ = tt.hangup.recv() => return Ok(()),
                Some(done) = tasks.join_next() => match done {
                    Ok(()) => continue,
                    Err(e) => return Err(CliError::input(format!("an action failed: {e}"))),
                },
                k = tt.keys.recv() => match k {
                    Some(k) => Msg::Key(k),
                    None => return Err(CliError::input("the terminal closed")),
                },
                Some(m) = replies.recv() => m,
                _ = tick.tick() => {
                    let now = Instant::now();
                    pb.advance(now - last);
                    last = now;
                    feed(&mut pb, &mut app, &notes);
                    tt.terminal.draw(|f| render(&app, f)).map_err(|e| CliError::input(format!("terminal: {e}")))?;
                    continue;
                }
            };
            for action in update(&mut app, msg) {
                match action {
                    Action::Quit => return Ok(()),
                    Action::Replay(c) => {
                        control(&mut pb, c);
                        feed(&mut pb, &mut app, &notes);
                    }
                    action if action.needs_vehicle() => {
                        update(&mut app, Msg::Reply(Reply::local(action, false, "a replay has no vehicle")));
                    }
                    action @ (Action::StartRecording | Action::StopRecording) => {
                        let reply = Reply::local(action, false, "a replay records nothing: the log is the record");
                        update(&mut app, Msg::Reply(reply));
                    }
                    action => {
                        let tx = reply_tx.clone();
                        tasks.spawn(async move {
                            if let Some(reply) = perform_local(action, &tx).await {
                                let _ = tx.send(Msg::Reply(reply)).await;
                            }
                        });
                    }
                }
            }
        }
    }
    .await;
    tt.close();
    result
}

/// The vehicle the log's `cyb.vehicle` metadata names, when it names one.
fn logged_vehicle(log: &cyb_flightlog::LogContents) -> Option<Target> {
    let v = log.metadata.get(cyb_flightlog::topics::VEHICLE_METADATA)?;
    let id = |key: &str| v.get(key).and_then(|s| s.parse::<u8>().ok());
    Some(Target { system: id("system_id")?, component: id("component_id")? })
}

/// What a replay key asks of the playback.
fn control(pb: &mut Playback, c: ReplayControl) {
    match c {
        ReplayControl::TogglePause => pb.toggle_pause(),
        ReplayControl::SeekBy(s) => pb.seek_by(s),
        ReplayControl::Restart => pb.seek_to(Duration::ZERO),
        ReplayControl::Speed(up) => pb.step_speed(up),
    }
}

/// A fresh `App` is a replay's before anything of the log reaches it: it is told so first (so it
/// asks the vehicle for nothing), and the replay's own notes open its log.
fn begin(app: &mut App, pb: &Playback, notes: &[String]) {
    update(app, Msg::Replay(pb.status()));
    update(app, Msg::Tick(pb.base()));
    for n in notes {
        app.log.note(pb.base(), MavSeverity::MAV_SEVERITY_INFO, n.clone());
    }
}

/// Brings `app` to the playback's position: after a seek back, a fresh `App` that keeps the
/// page, focus and zoom and the trajectory panel; then the frames due, and the tick.
fn feed(pb: &mut Playback, app: &mut App, notes: &[String]) {
    if pb.take_restart() {
        let mut fresh = App::new(pb.base());
        begin(&mut fresh, pb, notes);
        fresh.ui = std::mem::take(&mut app.ui);
        fresh.trajectory = std::mem::take(&mut app.trajectory);
        fresh.ui.log_scroll = 0;
        *app = fresh;
    }
    // Fed messages ask for nothing in a replay (no parameter download): nothing to carry out.
    pb.feed(|m| {
        update(app, m);
    });
    update(app, Msg::Replay(pb.status()));
    update(app, Msg::Tick(pb.now()));
}
