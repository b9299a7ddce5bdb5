//! `cyb-bench-tui`: the terminal ground station's two costs that decide whether it keeps up.
//!
//! - Drawing one frame of the whole screen (200×60 cells, ratatui's `TestBackend`) with 10 minutes
//!   of flight history in every panel (`App::with_synthetic_history`), on each page: fly, tune
//!   (the whole parameter table heard) and plan (the Split-S `indoor_splits_mid` loaded, checked
//!   and drawn as the planned path). Target ≤ 5 ms on every page.
//! - Taking in telemetry at 2000 messages/s: each 50 ms tick of the TUI's loop updates the state
//!   with 100 messages (a realistic mix) and draws once. The tick must stay far below 50 ms for the
//!   screen to stay responsive; the table gives its median and p99, and what share of the tick
//!   budget that is.
//!
//! - Seeking in a replay (`cyb replay FILE`): a 10-minute log at the vehicle's rate (300 frames/s,
//!   a heartbeat a second) decoded once, then played from its start to its end into a fresh
//!   state in one go, as a seek back to the end costs (the worst seek of that log).
//!
//! Medians over `--frames` draws and `--seeks` seeks (the machine is shared and noisy). Run it in
//! release mode.

use clap::Parser;
use cyb_core::supervisor::FlightMode;
use cyb_flightlog::{LogContents, LoggedFrame};
use cyb_gcs::cli::trajectory_load::load_checked;
use cyb_gcs::client::Incoming;
use cyb_gcs::client::params::wire_type;
use cyb_gcs::replay::{Playback, Timeline};
use cyb_gcs::tui::model::ui::Page;
use cyb_gcs::tui::{App, Msg, render, update};
use cyb_params::ParamMeta;
use cyb_protocol::MavHeader;
use cyb_protocol::MavMessage;
use cyb_protocol::conventions::param_field;
use cyb_protocol::dialect::{
    ATTITUDE_QUATERNION_DATA, CYB_CONTROLLER_STATUS_DATA, ESC_STATUS_DATA, HEARTBEAT_DATA, HIGHRES_IMU_DATA,
    LOCAL_POSITION_NED_DATA, MavModeFlag, MavState, PARAM_VALUE_DATA, POSITION_TARGET_LOCAL_NED_DATA,
};
use cyb_protocol::framing::Encoder;
use cyb_tools::{median, workspace_root};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use std::process::ExitCode;
use std::time::{Duration, Instant};

#[derive(Parser)]
#[command(name = "cyb-bench-tui", about = "TUI frame and telemetry-intake cost (medians)")]
struct Args {
    /// Frames drawn per measurement.
    #[arg(long, default_value_t = 200)]
    frames: usize,
    /// Seeks through the 10-minute log measured.
    #[arg(long, default_value_t = 5)]
    seeks: usize,
    /// Fail (exit 1) when the median frame with 10 minutes of history takes longer [ms].
    #[arg(long)]
    max_frame_ms: Option<f64>,
}

fn p99(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.total_cmp(b));
    s[((s.len() as f64 * 0.99).ceil() as usize).saturating_sub(1).min(s.len() - 1)]
}

/// Message `i` of a mix like the vehicle's streams (position, target, attitude, IMU, controller,
/// rotors).
fn message(i: u32) -> MavMessage {
    let t = i as f32 * 1e-3;
    match i % 6 {
        0 => MavMessage::LOCAL_POSITION_NED(LOCAL_POSITION_NED_DATA {
            time_boot_ms: i,
            x: t.sin(),
            y: t.cos(),
            z: -1.5,
            vx: 1.0,
            ..Default::default()
        }),
        1 => MavMessage::POSITION_TARGET_LOCAL_NED(POSITION_TARGET_LOCAL_NED_DATA {
            time_boot_ms: i,
            x: t.sin(),
            y: t.cos(),
            z: -1.5,
            ..Default::default()
        }),
        2 => MavMessage::ATTITUDE_QUATERNION(ATTITUDE_QUATERNION_DATA {
            time_boot_ms: i,
            q1: 1.0,
            ..Default::default()
        }),
        3 => MavMessage::HIGHRES_IMU(HIGHRES_IMU_DATA {
            time_usec: u64::from(i) * 1000,
            zacc: -9.81,
            ..Default::default()
        }),
        4 => MavMessage::CYB_CONTROLLER_STATUS(CYB_CONTROLLER_STATUS_DATA {
            time_boot_ms: i,
            solve_time_us: 900,
            tracking_error: 0.04,
            ..Default::default()
        }),
        _ => MavMessage::ESC_STATUS(ESC_STATUS_DATA {
            time_usec: u64::from(i) * 1000,
            rpm: [11000; 4],
            ..Default::default()
        }),
    }
}

/// Fills the tune and plan pages: every parameter heard at its default, and the Split-S loaded,
/// checked and uploaded (its planned path drawn).
fn with_table_and_trajectory(app: &mut App) -> Result<(), String> {
    let now = app.now;
    let header = MavHeader { system_id: 1, component_id: 1, sequence: 0 };
    for m in ParamMeta::all() {
        let message = MavMessage::PARAM_VALUE(PARAM_VALUE_DATA {
            param_value: app.tuning.default_value(m.id),
            param_count: cyb_params::COUNT as u16,
            param_index: m.id.index() as u16,
            param_id: param_field(m.name).into(),
            param_type: wire_type(m.ty.is_integer()),
        });
        update(app, Msg::Telemetry(Incoming::unframed(header, message, now)));
    }
    let path = workspace_root().join("missions/data/indoor_splits_mid.toml");
    let limits = app.tuning.table().snapshot().feasibility_limits();
    let loaded = load_checked(&path, &limits)?;
    let plan = loaded.preview_enu_m.iter().map(|&[e, n, u]| [n, e, -u]).collect();
    let seq = app.trajectory.next_seq();
    update(app, Msg::TrajectoryLoaded { seq, result: Ok(loaded) });
    update(app, Msg::Plan(plan));
    Ok(())
}

/// A 10-minute log as a recorder writes it: [`message`]'s mix at 300 frames/s, and a heartbeat of
/// a vehicle flying a trajectory every second.
fn ten_minute_log() -> LogContents {
    let mut enc = Encoder::new(1, 1);
    let heartbeat = MavMessage::HEARTBEAT(HEARTBEAT_DATA {
        custom_mode: FlightMode::Trajectory as u32,
        base_mode: MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED | MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
        system_status: MavState::MAV_STATE_ACTIVE,
        ..Default::default()
    });
    let t0_ns = 1_700_000_000_000_000_000u64;
    let mut frames = Vec::new();
    for i in 0..600 * 300u32 {
        let log_time_ns = t0_ns + u64::from(i) * 1_000_000_000 / 300;
        if i % 300 == 0 {
            frames.push(LoggedFrame { log_time_ns, raw: enc.encode(&heartbeat).raw_bytes().to_vec() });
        }
        frames.push(LoggedFrame { log_time_ns, raw: enc.encode(&message(i)).raw_bytes().to_vec() });
    }
    LogContents { frames, ..Default::default() }
}

fn main() -> ExitCode {
    let args = Args::parse();
    if cfg!(debug_assertions) {
        eprintln!("warning: a debug build measures the compiler; use --release");
    }
    let mut app = App::with_synthetic_history(10.0);
    if let Err(e) = with_table_and_trajectory(&mut app) {
        eprintln!("cyb-bench-tui: {e}");
        return ExitCode::FAILURE;
    }
    let mut terminal = match Terminal::new(TestBackend::new(200, 60)) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("cyb-bench-tui: {e}");
            return ExitCode::FAILURE;
        }
    };
    let frames = args.frames.max(10);
    let mut pages = Vec::new();
    for page in [Page::Tune, Page::Plan, Page::Fly] {
        app.ui.open(page);
        let mut draw_ms = Vec::with_capacity(frames);
        for _ in 0..frames {
            let t0 = Instant::now();
            if terminal.draw(|f| render(&app, f)).is_err() {
                return ExitCode::FAILURE;
            }
            draw_ms.push(t0.elapsed().as_secs_f64() * 1e3);
        }
        pages.push((page, draw_ms));
    }
    // 2000 messages/s: 100 per 50 ms tick, then one frame.
    let mut tick_ms = Vec::with_capacity(frames);
    let mut update_us = Vec::with_capacity(frames);
    let mut now = Instant::now();
    let mut n = 0u32;
    for _ in 0..frames {
        now += Duration::from_millis(50);
        let t0 = Instant::now();
        for _ in 0..100 {
            n += 1;
            let header = MavHeader { system_id: 1, component_id: 1, sequence: n as u8 };
            update(&mut app, Msg::Telemetry(Incoming::unframed(header, message(n), now)));
        }
        let t1 = Instant::now();
        update(&mut app, Msg::Tick(now));
        if terminal.draw(|f| render(&app, f)).is_err() {
            return ExitCode::FAILURE;
        }
        update_us.push((t1 - t0).as_secs_f64() * 1e6 / 100.0);
        tick_ms.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    // A replay's worst seek in a 10-minute log: from the start to the end into a fresh state.
    let log = ten_minute_log();
    let mut decode_ms = Vec::new();
    let mut seek_ms = Vec::new();
    let mut fed = 0;
    for _ in 0..args.seeks.max(1) {
        let t0 = Instant::now();
        let timeline = Timeline::of_log(&log);
        decode_ms.push(t0.elapsed().as_secs_f64() * 1e3);
        let base = Instant::now();
        let mut pb = Playback::new(timeline, "bench".into(), base, 1.0, Duration::ZERO, None);
        let mut replayed = App::new(base);
        update(&mut replayed, Msg::Replay(pb.status()));
        let t0 = Instant::now();
        pb.seek_to(Duration::from_secs(600));
        fed = pb.feed(|m| {
            update(&mut replayed, m);
        });
        seek_ms.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    println!("| measurement (200×60 cells, 10 min of history) | median | p99 | target |");
    println!("|---|---:|---:|---|");
    let mut frame = 0.0f64;
    for (page, draw_ms) in &pages {
        let m = median(draw_ms);
        frame = frame.max(m);
        println!("| draw one frame, {} page [ms] | {m:.2} | {:.2} | ≤ 5 ms |", page.name(), p99(draw_ms));
    }
    println!("| take in one message [µs] | {:.2} | {:.2} | |", median(&update_us), p99(&update_us));
    println!(
        "| one 50 ms tick at 2000 msg/s: 100 messages + a frame [ms] | {:.2} | {:.2} | ≪ 50 ms ({:.0} % of the tick at p99) |",
        median(&tick_ms),
        p99(&tick_ms),
        100.0 * p99(&tick_ms) / 50.0
    );
    println!(
        "| replay: decode a 10-minute log ({} frames) [ms] | {:.0} | {:.0} | once, at start |",
        log.frames.len(),
        median(&decode_ms),
        p99(&decode_ms)
    );
    println!(
        "| replay: seek from its start to its end ({fed} frames into a fresh state) [ms] | {:.0} | {:.0} | |",
        median(&seek_ms),
        p99(&seek_ms)
    );
    match args.max_frame_ms {
        Some(max) if frame > max => {
            eprintln!("cyb-bench-tui: median frame {frame:.2} ms (the slowest page) > {max} ms");
            ExitCode::FAILURE
        }
        _ => ExitCode::SUCCESS,
    }
}
