//! `cyb tui` and `cyb sim`: the loop around the pure TUI (`crate::tui`).
//!
//! The loop owns all IO. Key presses come from a thread that reads the terminal into a bounded
//! channel. Telemetry comes from one subscription to everything the vehicle sends, and link
//! figures from the client's watch. A tick every [`TICK`] draws the screen. Every input becomes a
//! `Msg` for `update`. Each `Action` it returns is run as its own task on the vehicle client, and
//! its answer comes back as a `Msg::Reply`, so a slow command never freezes the screen.
//!
//! Long actions report as they go: a parameter download's values arrive as telemetry, an
//! upload's progress as `Msg::Upload`, a loaded file as `Msg::TrajectoryLoaded`.
//!
//! `ratatui::try_init` restores the terminal on a panic, and `ratatui::restore` on every way out:
//! quitting, a closed link, a failed action, SIGTERM and SIGHUP. `cyb sim` holds its SITL child in
//! a guard that stops it on all of those too; only a SIGKILL of `cyb` leaves it running.

use super::error::{CliError, CliResult};
use super::output::Output;
use super::sim_child::SitlChild;
use super::trajectory_load::load_checked;
use super::tui_recording::{self, TuiRecording};
use super::tui_terminal::TuiTerminal;
use super::{Global, TuiArgs, session};
use crate::client::commands::CommandReply;
use crate::client::upload::result_name;
use crate::client::{Filter, VehicleClient};
use crate::tui::model::trajectory::{Upload, sample_enu_m};
use crate::tui::{Action, App, Msg, Reply, TICK, render, update};
use cyb_core::trajectory::PolySegment;
use cyb_core::trajectory::feasibility::FeasibilityLimits;
use cyb_core::vehicle::VehicleParams;
use cyb_missions::upload::check_for_upload;
use cyb_params::choices::{INNER_LABELS, OUTER_LABELS};
use cyb_protocol::dialect::MavCmd;
use cyb_protocol::ned::Ned;
use cyb_protocol::trajectory_wire::WireSegment;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use tokio::sync::mpsc;

/// Answers and reports of actions that may be queued.
pub(super) const REPLY_QUEUE: usize = 256;
/// Where the plan page looks for trajectory files when no `--missions` is given.
pub const DEFAULT_MISSIONS_DIR: &str = "missions/data";
/// File extensions listed as trajectory files.
const TRAJECTORY_EXTENSIONS: [&str; 3] = ["toml", "yaml", "yml"];
/// Points of the planned path drawn in the flight view.
const PLAN_POINTS: usize = 600;
/// Telemetry the subscription may hold between two turns of the loop.
const TELEMETRY_QUEUE: usize = 8192;

/// `cyb tui`: the TUI on `--link`.
pub async fn tui(g: &Global, out: &Output, args: &TuiArgs) -> CliResult {
    let catalogue = catalogue(&args.mission_dirs)?;
    let viewer = crate::rerun::live::Viewer::start(args.rerun.as_deref()).map_err(CliError::input)?;
    let client = session::connect(g, out).await?;
    run(client, None, catalogue, args.record.clone(), viewer).await
}

/// The trajectory files in `dirs` (or in [`DEFAULT_MISSIONS_DIR`] when none is given and it
/// exists), sorted; a folder given that cannot be read is an error.
fn catalogue(dirs: &[PathBuf]) -> CliResult<Vec<PathBuf>> {
    let default = [PathBuf::from(DEFAULT_MISSIONS_DIR)];
    let (dirs, given) = if dirs.is_empty() { (&default[..], false) } else { (dirs, true) };
    let mut files = Vec::new();
    for dir in dirs {
        let entries = match std::fs::read_dir(dir) {
            Ok(e) => e,
            Err(_) if !given => continue,
            Err(e) => return Err(CliError::input(format!("--missions {}: {e}", dir.display()))),
        };
        files.extend(entries.filter_map(Result::ok).map(|e| e.path()).filter(|p| {
            p.is_file()
                && p.extension().and_then(|x| x.to_str()).is_some_and(|x| TRAJECTORY_EXTENSIONS.contains(&x))
        }));
    }
    files.sort();
    files.dedup();
    Ok(files)
}

/// `cyb sim`: a SITL child on a free port, and the TUI on it.
pub async fn sim(g: &Global, out: &Output, tui: &TuiArgs, args: &[String]) -> CliResult {
    let catalogue = catalogue(&tui.mission_dirs)?;
    let viewer = crate::rerun::live::Viewer::start(tui.rerun.as_deref()).map_err(CliError::input)?;
    // With --key the simulated vehicle is keyed from boot with the same key.
    let mut args = args.to_vec();
    if let Some(k) = &g.key {
        args.extend(["--key".to_string(), k.path.display().to_string()]);
    }
    let mut child = SitlChild::start(&args)?;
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
    let r = run(client, Some(&mut child), catalogue, tui.record.clone(), viewer).await;
    child.stop();
    r
}

async fn run(
    client: VehicleClient,
    mut child: Option<&mut SitlChild>,
    catalogue: Vec<PathBuf>,
    record: Option<PathBuf>,
    mut viewer: crate::rerun::live::Viewer,
) -> CliResult {
    let mut tt = TuiTerminal::open()?;
    let (reply_tx, mut replies) = mpsc::channel(REPLY_QUEUE);
    let mut recording = TuiRecording::default();
    // Recordings being closed; awaited on the way out, so a stop just before a quit still closes.
    let mut closing = tokio::task::JoinSet::new();
    let result = async {
        let mut sub = client.subscribe(Filter::All, TELEMETRY_QUEUE).await?;
        let mut app = App::new(Instant::now());
        update(&mut app, Msg::Catalogue(catalogue));
        if let Some(path) = &record {
            recording.start(&client, path, &app).await.map_err(|e| CliError::input(format!("--record: {e}")))?;
            update(&mut app, Msg::Recording(true));
        }
        let mut tick = tokio::time::interval(TICK);
        tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
        let mut tasks = tokio::task::JoinSet::new();
        loop {
            let msg = tokio::select! {
                _ = tt.term.recv() => return Ok(()),
                _ = tt.hangup.recv() => return Ok(()),
                Some(_) = closing.join_next() => continue,
                Some(done) = tasks.join_next() => match done {
                    Ok(()) => continue,
                    Err(e) => return Err(CliError::link(format!("an action failed: {e}"))),
                },
                k = tt.keys.recv() => match k {
                    Some(k) => Msg::Key(k),
                    None => return Err(CliError::link("the terminal closed")),
                },
                m = sub.recv() => match m {
                    Some(m) => {
                        viewer.telemetry(&m);
                        Msg::Telemetry(m)
                    }
                    None => return Err(CliError::link(format!("the link closed: {}", client.link_state().closed.unwrap_or_default()))),
                },
                r = replies.recv() => match r {
                    Some(m) => m,
                    None => continue,
                },
                _ = tick.tick() => {
                    // Drain what queued meanwhile, then draw once.
                    while let Some(m) = sub.try_recv() {
                        viewer.telemetry(&m);
                        update(&mut app, Msg::Telemetry(m));
                    }
                    update(&mut app, Msg::TelemetryMissed(sub.missed()));
                    if let Some(r) = recording.take_finished() {
                        update(&mut app, Msg::Recording(false));
                        spawn_stop(&mut closing, &reply_tx, r);
                    }
                    let actions = update(&mut app, Msg::Link(client.link_state()));
                    for action in actions {
                        spawn_action(&mut tasks, &client, &reply_tx, action);
                    }
                    update(&mut app, Msg::Tick(Instant::now()));
                    tt.terminal.draw(|f| render(&app, f)).map_err(|e| CliError::link(format!("terminal: {e}")))?;
                    if let Some(c) = child.as_deref_mut()
                        && let Some(why) = c.exited()
                    {
                        return Err(CliError::link(why));
                    }
                    continue;
                }
            };
            if let Msg::Upload { seq, state, plan } = &msg {
                if let Some(p) = plan {
                    viewer.plan(p);
                }
                recording.report(*seq, state, plan.as_ref());
            }
            let actions = update(&mut app, msg);
            recording.after(&app);
            for action in actions {
                match action {
                    Action::Quit => return Ok(()),
                    Action::StartRecording => {
                        let path = tui_recording::default_path(std::time::SystemTime::now());
                        let reply = match recording.start(&client, &path, &app).await {
                            Ok(()) => Reply::local(action, true, format!("recording to {}", path.display())),
                            Err(e) => Reply::local(action, false, e),
                        };
                        update(&mut app, Msg::Recording(recording.active()));
                        update(&mut app, Msg::Reply(reply));
                    }
                    Action::StopRecording => {
                        update(&mut app, Msg::Recording(false));
                        match recording.take() {
                            // Finished in a task of its own: the screen does not wait for the disk.
                            Some(r) => spawn_stop(&mut closing, &reply_tx, r),
                            None => {
                                update(&mut app, Msg::Reply(Reply::local(action, false, "not recording")));
                            }
                        }
                    }
                    Action::UploadTrajectory { ref segments, seq, .. } => {
                        recording.upload_sent(seq, segments);
                        spawn_action(&mut tasks, &client, &reply_tx, action);
                    }
                    action => spawn_action(&mut tasks, &client, &reply_tx, action),
                }
            }
        }
    }
    .await;
    tt.close();
    // A recording ends with the TUI, however it ends: the file gets its summary.
    match recording.stop_within(RECORDING_CLOSE_LIMIT).await {
        Some(Ok(r)) => eprintln!("cyb: {}", r.describe()),
        Some(Err(e)) => eprintln!("cyb: the recording failed: {e}"),
        None => {}
    }
    let closed =
        tokio::time::timeout(RECORDING_CLOSE_LIMIT, async { while closing.join_next().await.is_some() {} });
    if closed.await.is_err() {
        eprintln!(
            "cyb: a recording stopped before the quit did not close in time: cyb log recover rewrites it"
        );
    }
    if let Some(outcome) = viewer.finish() {
        eprintln!("cyb: {outcome}");
    }
    result
}

/// The longest quitting waits for a recording to close.
const RECORDING_CLOSE_LIMIT: Duration = Duration::from_secs(10);

/// Stops a recording in a task; its report comes back as a reply.
fn spawn_stop(tasks: &mut tokio::task::JoinSet<()>, tx: &mpsc::Sender<Msg>, r: crate::recorder::Recording) {
    let tx = tx.clone();
    tasks.spawn(async move {
        let reply = match r.stop().await {
            Ok(r) => Reply::local(Action::StopRecording, true, r.describe()),
            Err(e) => Reply::local(Action::StopRecording, false, e),
        };
        let _ = tx.send(Msg::Reply(reply)).await;
    });
}

/// Runs `action` as its own task; what it reports comes back on `tx`.
fn spawn_action(
    tasks: &mut tokio::task::JoinSet<()>,
    client: &VehicleClient,
    tx: &mpsc::Sender<Msg>,
    action: Action,
) {
    let (c, tx) = (client.clone(), tx.clone());
    tasks.spawn(async move {
        if let Some(reply) = perform(&c, action, &tx).await {
            let _ = tx.send(Msg::Reply(reply)).await;
        }
    });
}

/// Carries out one action; reports on the way go to `tx`. The answer is returned for the log,
/// `None` when a report already said it.
async fn perform(c: &VehicleClient, action: Action, tx: &mpsc::Sender<Msg>) -> Option<Reply> {
    if !action.needs_vehicle() {
        return perform_local(action, tx).await;
    }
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
        Action::SetParam { name, value } => return Some(set_param(c, action.clone(), name, value, tx).await),
        Action::DownloadParams => {
            // The values arrive as telemetry too: the table fills as they come.
            let r = c.param_download(|_| {}).await.map(|d| d.values.len()).map_err(|e| e.to_string());
            let _ = tx.send(Msg::ParamsDownloaded(r)).await;
            return None;
        }
        Action::UploadTrajectory { segments, limits, seq } => {
            return Some(upload(c, action.clone(), segments, limits, *seq, tx).await);
        }
        // On the laptop.
        Action::SaveParams { .. }
        | Action::LoadTrajectory { .. }
        | Action::StartRecording
        | Action::StopRecording
        | Action::Replay(_)
        | Action::Quit => return perform_local(action, tx).await,
    };
    Some(match answer {
        Ok(r) => Reply::vehicle(action, r.accepted(), r.describe()),
        Err(e) => Reply::vehicle(action, false, e),
    })
}

/// Carries out an action that needs no vehicle (a file written, a file read), as [`perform`]
/// does; `None` for the loop's own (recording, replay, quit).
pub(super) async fn perform_local(action: Action, tx: &mpsc::Sender<Msg>) -> Option<Reply> {
    match &action {
        Action::SaveParams { path, text, count } => {
            let (p, t) = (path.clone(), text.clone());
            let written = tokio::task::spawn_blocking(move || write_keeping_backup(&p, &t))
                .await
                .unwrap_or_else(|e| Err(format!("writing failed: {e}")));
            Some(match written {
                Ok(None) => Reply::local(action.clone(), true, format!("{count} values written")),
                Ok(Some(bak)) => Reply::local(
                    action.clone(),
                    true,
                    format!("{count} values written; the file it replaced is {}", bak.display()),
                ),
                Err(e) => Reply::local(action.clone(), false, e),
            })
        }
        Action::LoadTrajectory { path, limits, seq } => {
            let (path, limits, seq) = (path.clone(), *limits, *seq);
            let result = tokio::task::spawn_blocking(move || load_checked(&path, &limits))
                .await
                .unwrap_or_else(|e| Err(format!("reading the file failed: {e}")));
            let _ = tx.send(Msg::TrajectoryLoaded { seq, result }).await;
            None
        }
        _ => None,
    }
}

/// Writes `text` to `path` through a temporary file renamed into place, so a crash leaves the
/// old file or the new one, never half of one. A file already there is kept as `PATH.bak`,
/// whose path is returned.
fn write_keeping_backup(path: &Path, text: &str) -> Result<Option<PathBuf>, String> {
    let name = |p: &Path| p.display().to_string();
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    std::fs::write(&tmp, text).map_err(|e| format!("{}: {e}", name(&tmp)))?;
    let backup = if path.exists() {
        let mut bak = path.as_os_str().to_owned();
        bak.push(".bak");
        let bak = PathBuf::from(bak);
        std::fs::rename(path, &bak).map_err(|e| format!("{} → {}: {e}", name(path), name(&bak)))?;
        Some(bak)
    } else {
        None
    };
    std::fs::rename(&tmp, path).map_err(|e| format!("{} → {}: {e}", name(&tmp), name(path)))?;
    Ok(backup)
}

/// A fresh upload id (the vehicle tells uploads apart by id, count and CRC).
fn upload_id() -> u32 {
    let nanos =
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(1, |d| d.subsec_nanos());
    nanos.max(1)
}

/// Uploads placed segments (upload number `seq`), checked once more; reports progress, the
/// outcome and, once accepted, the planned path.
async fn upload(
    c: &VehicleClient,
    action: Action,
    segments: &[PolySegment],
    limits: &FeasibilityLimits,
    seq: u64,
    tx: &mpsc::Sender<Msg>,
) -> Reply {
    let fail = |why: String, local: bool| {
        let action = action.clone();
        async move {
            let _ = tx.send(Msg::Upload { seq, state: Upload::Failed(why.clone()), plan: None }).await;
            if local { Reply::local(action, false, why) } else { Reply::vehicle(action, false, why) }
        }
    };
    if let Err(e) = check_for_upload(segments, &VehicleParams::reference(), limits) {
        return fail(e.to_string(), true).await;
    }
    let wire: Vec<WireSegment> = segments.iter().map(WireSegment::from_segment).collect();
    let count = wire.len();
    // Progress may be dropped when the queue is full; the outcome is not.
    let progress = |p: crate::client::upload::UploadProgress| {
        let state = Upload::Sending { requested: p.requested, count: p.count };
        let _ = tx.try_send(Msg::Upload { seq, state, plan: None });
    };
    let r = match c.upload_trajectory(&wire, upload_id(), false, progress).await {
        Ok(r) => r,
        Err(e) => return fail(e.to_string(), false).await,
    };
    if !r.accepted() {
        let why = r.texts.last().map_or(String::new(), |t| format!(": {}", t.text));
        let seg = r.failed_segment.map_or(String::new(), |s| format!(" at segment {s}"));
        return fail(format!("{}{seg}{why}", result_name(r.result)), false).await;
    }
    let elapsed_ms = r.elapsed.as_secs_f64() * 1e3;
    let plan = sample_enu_m(segments, PLAN_POINTS)
        .into_iter()
        .map(|p| Ned::from_world(&cyb_core::frames::Vec3::new(p[0], p[1], p[2])).0)
        .collect();
    let state = Upload::Accepted { id: r.id, crc32: r.crc32, count, elapsed_ms };
    let _ = tx.send(Msg::Upload { seq, state, plan: Some(plan) }).await;
    Reply::vehicle(
        action,
        true,
        format!("{count} segments, CRC {:08x} confirmed in {elapsed_ms:.0} ms", r.crc32),
    )
}

/// A parameter set, checked on the laptop first as `cyb params set` does; its outcome also goes
/// to the tuning table as `Msg::ParamSet`.
async fn set_param(
    c: &VehicleClient,
    action: Action,
    name: &str,
    value: &str,
    tx: &mpsc::Sender<Msg>,
) -> Reply {
    let (id, asked) = match crate::param_text::parse_setting(name, value) {
        Ok(v) => v,
        Err(e) => return Reply::local(action, false, e),
    };
    let meta = id.meta();
    let answer = c.param_set(meta.name, asked, crate::client::params::wire_type(meta.ty.is_integer())).await;
    let result = match &answer {
        Ok(r) if r.accepted => Ok(r.echo.value),
        Ok(r) => Err(r.texts.last().map_or("refused".into(), |t| t.text.clone())),
        Err(e) => Err(e.to_string()),
    };
    let _ = tx.send(Msg::ParamSet { id, asked, result: result.clone() }).await;
    match result {
        Ok(echo) => Reply::vehicle(
            action,
            true,
            format!("{} = {} {}", meta.name, cyb_params::file::value_to_string(id, echo), meta.unit),
        ),
        Err(e) => Reply::vehicle(action, false, e),
    }
}
