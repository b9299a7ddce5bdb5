//! `cyb tui` and `cyb sim`: the loop around the pure TUI (`crate::tui`).
//!
//! The loop owns all IO. Key presses come from a thread that reads the terminal into a bounded
//! channel. Telemetry comes from one subscription to everything the vehicle sends, and link
//! figures from the client's watch. A tick every [`TICK`] draws the screen. Every input becomes a
//! `Msg` for `update`. Each `Action` it returns is run as its own task on the vehicle client, and
//! its answer comes back as a `Msg::Reply`, so a slow command never freezes the screen.
//!
//! `ratatui::try_init` restores the terminal on a panic, and `ratatui::restore` on every way out:
//! quitting, a closed link, a failed action, SIGTERM and SIGHUP. `cyb sim` holds its SITL child in
//! a guard that stops it on all of those too; only a SIGKILL of `cyb` leaves it running.

use super::error::{CliError, CliResult};
use super::output::Output;
use super::params_cmd::as_toml_line;
use super::sim_child::SitlChild;
use super::{Global, session};
use crate::client::commands::CommandReply;
use crate::client::{Filter, VehicleClient};
use crate::tui::{Action, App, Msg, Reply, render, update};
use cyb_params::choices::{INNER_LABELS, OUTER_LABELS};
use cyb_protocol::dialect::MavCmd;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};
use tokio::sync::mpsc;

/// How often the screen is drawn and the clock ticks.
pub const TICK: Duration = Duration::from_millis(50);
/// Key presses the reader thread may have queued.
const KEY_QUEUE: usize = 256;
/// Answers to actions that may be queued.
const REPLY_QUEUE: usize = 64;
/// Telemetry the subscription may hold between two turns of the loop.
const TELEMETRY_QUEUE: usize = 8192;

/// `cyb tui`: the TUI on `--link`.
pub async fn tui(g: &Global, out: &Output) -> CliResult {
    let client = session::connect(g, out).await?;
    run(client, None).await
}

/// `cyb sim`: a SITL child on a free port, and the TUI on it.
pub async fn sim(g: &Global, out: &Output, args: &[String]) -> CliResult {
    let mut child = SitlChild::start(args)?;
    let mut g = g.clone();
    g.link = child.link.clone();
    g.timeout = g.timeout.max(10.0);
    let client = match session::connect(&g, out).await {
        Ok(c) => c,
        Err(e) => {
            let why = child.exited().unwrap_or_else(|| child.last_lines().join(" | "));
            return Err(CliError::link(format!("{}; the SITL said: {why}", e.message)));
        }
    };
    let r = run(client, Some(&mut child)).await;
    child.stop();
    r
}

/// Reads key presses on a thread until `stop` is set or the channel closes.
fn key_reader(tx: mpsc::Sender<crossterm::event::KeyEvent>, stop: Arc<AtomicBool>) {
    std::thread::spawn(move || {
        while !stop.load(Ordering::Relaxed) {
            match crossterm::event::poll(Duration::from_millis(50)) {
                Ok(true) => {
                    if let Ok(crossterm::event::Event::Key(k)) = crossterm::event::read()
                        && tx.blocking_send(k).is_err()
                    {
                        return;
                    }
                }
                Ok(false) => {}
                Err(_) => return,
            }
        }
    });
}

async fn run(client: VehicleClient, mut child: Option<&mut SitlChild>) -> CliResult {
    use tokio::signal::unix::{SignalKind, signal};
    let signal_err = |e: std::io::Error| CliError::link(format!("cannot watch for signals: {e}"));
    let mut term = signal(SignalKind::terminate()).map_err(signal_err)?;
    let mut hangup = signal(SignalKind::hangup()).map_err(signal_err)?;
    let mut terminal =
        ratatui::try_init().map_err(|e| CliError::input(format!("the TUI needs a terminal: {e}")))?;
    // Pasted text arrives as one paste event, which is ignored, not as key presses that could
    // confirm a dialog.
    let _ = crossterm::execute!(std::io::stdout(), crossterm::event::EnableBracketedPaste);
    let stop = Arc::new(AtomicBool::new(false));
    let (key_tx, mut keys) = mpsc::channel(KEY_QUEUE);
    key_reader(key_tx, stop.clone());
    let (reply_tx, mut replies) = mpsc::channel(REPLY_QUEUE);
    let result = async {
        let mut sub = client.subscribe(Filter::All, TELEMETRY_QUEUE).await?;
        let mut app = App::new(Instant::now());
        let mut tick = tokio::time::interval(TICK);
        tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
        let mut tasks = tokio::task::JoinSet::new();
        loop {
            let msg = tokio::select! {
                _ = term.recv() => return Ok(()),
                _ = hangup.recv() => return Ok(()),
                Some(done) = tasks.join_next() => match done {
                    Ok(()) => continue,
                    Err(e) => return Err(CliError::link(format!("an action failed: {e}"))),
                },
                k = keys.recv() => match k {
                    Some(k) => Msg::Key(k),
                    None => return Err(CliError::link("the terminal closed")),
                },
                m = sub.recv() => match m {
                    Some(m) => Msg::Telemetry(m),
                    None => return Err(CliError::link(format!("the link closed: {}", client.link_state().closed.unwrap_or_default()))),
                },
                r = replies.recv() => match r {
                    Some(r) => Msg::Reply(r),
                    None => continue,
                },
                _ = tick.tick() => {
                    // Drain what queued meanwhile, then draw once.
                    while let Some(m) = sub.try_recv() {
                        update(&mut app, Msg::Telemetry(m));
                    }
                    update(&mut app, Msg::Link(client.link_state()));
                    update(&mut app, Msg::Tick(Instant::now()));
                    terminal.draw(|f| render(&app, f)).map_err(|e| CliError::link(format!("terminal: {e}")))?;
                    if let Some(c) = child.as_deref_mut()
                        && let Some(why) = c.exited()
                    {
                        return Err(CliError::link(why));
                    }
                    continue;
                }
            };
            for action in update(&mut app, msg) {
                if action == Action::Quit {
                    return Ok(());
                }
                let (c, tx) = (client.clone(), reply_tx.clone());
                tasks.spawn(async move {
                    let reply = perform(&c, action).await;
                    let _ = tx.send(reply).await;
                });
            }
        }
    }
    .await;
    stop.store(true, Ordering::Relaxed);
    let _ = crossterm::execute!(std::io::stdout(), crossterm::event::DisableBracketedPaste);
    ratatui::restore();
    result
}

/// Carries out one action on the vehicle.
async fn perform(c: &VehicleClient, action: Action) -> Reply {
    let command = |cmd: MavCmd, params: [f32; 7]| async move { c.command(cmd, params).await };
    let answer: Result<CommandReply, String> = match &action {
        Action::Arm => command(MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
            .await
            .map_err(|e| e.to_string()),
        Action::Disarm => {
            command(MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, [0.0; 7]).await.map_err(|e| e.to_string())
        }
        Action::Takeoff { altitude_m } => {
            let p7 = altitude_m.unwrap_or(f32::NAN);
            command(MavCmd::MAV_CMD_NAV_TAKEOFF, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, p7])
                .await
                .map_err(|e| e.to_string())
        }
        Action::Land => command(MavCmd::MAV_CMD_NAV_LAND, [0.0; 7]).await.map_err(|e| e.to_string()),
        Action::Fly => command(MavCmd::MAV_CMD_MISSION_START, [0.0; 7]).await.map_err(|e| e.to_string()),
        Action::Hold => command(MavCmd::MAV_CMD_DO_PAUSE_CONTINUE, [0.0; 7]).await.map_err(|e| e.to_string()),
        Action::Kill => command(MavCmd::MAV_CMD_DO_FLIGHTTERMINATION, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
            .await
            .map_err(|e| e.to_string()),
        Action::SelectController { outer, inner } => {
            let index = |labels: &[&str], n: &Option<String>| match n {
                None => Ok(-1.0),
                Some(n) => labels
                    .iter()
                    .position(|l| l.eq_ignore_ascii_case(n))
                    .map(|i| i as f32)
                    .ok_or_else(|| format!("no controller '{n}'; known: {}", labels.join(", "))),
            };
            match (index(&OUTER_LABELS, outer), index(&INNER_LABELS, inner)) {
                (Ok(o), Ok(i)) => {
                    command(MavCmd::MAV_CMD_CYB_SELECT_CONTROLLER, [o, i, 0.0, 0.0, 0.0, 0.0, 0.0])
                        .await
                        .map_err(|e| e.to_string())
                }
                (Err(e), _) | (_, Err(e)) => Err(e),
            }
        }
        Action::SetParam { name, value } => return set_param(c, action.clone(), name, value).await,
        Action::StartRecording | Action::StopRecording => {
            Err("recording is not built yet (MCAP logs come next)".to_string())
        }
        Action::Quit => Err("quit is the loop's".to_string()),
    };
    match answer {
        Ok(r) => Reply { action, accepted: r.accepted(), detail: r.describe() },
        Err(e) => Reply { action, accepted: false, detail: e },
    }
}

/// A parameter set, checked on the laptop first as `cyb params set` does.
async fn set_param(c: &VehicleClient, action: Action, name: &str, value: &str) -> Reply {
    let refuse = |detail: String| Reply { action: action.clone(), accepted: false, detail };
    let parsed = match cyb_params::file::parse(&as_toml_line(name, value), "") {
        Ok(p) => p,
        Err(e) => {
            return refuse(e.errors().iter().map(|e| e.problem.to_string()).collect::<Vec<_>>().join("; "));
        }
    };
    let Some(entry) = parsed.entries().first().copied() else { return refuse("nothing to set".into()) };
    let meta = entry.id.meta();
    match c.param_set(meta.name, entry.value, crate::client::params::wire_type(meta.ty.is_integer())).await {
        Ok(r) if r.accepted => Reply {
            action,
            accepted: true,
            detail: format!(
                "{} = {} {}",
                meta.name,
                cyb_params::file::value_to_string(entry.id, r.echo.value),
                meta.unit
            ),
        },
        Ok(r) => refuse(r.texts.last().map_or("refused".into(), |t| t.text.clone())),
        Err(e) => refuse(e.to_string()),
    }
}
