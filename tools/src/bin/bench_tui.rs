//! `cyb-bench-tui`: the terminal ground station's two costs that decide whether it keeps up.
//!
//! - Drawing one frame of the whole screen (200×60 cells, ratatui's `TestBackend`) with 10 minutes
//!   of flight history in every panel (`App::with_synthetic_history`). Target ≤ 5 ms.
//! - Taking in telemetry at 2000 messages/s: each 50 ms tick of the TUI's loop updates the state
//!   with 100 messages (a realistic mix) and draws once. The tick must stay far below 50 ms for the
//!   screen to stay responsive; the table gives its median and p99, and what share of the tick
//!   budget that is.
//!
//! Medians over `--frames` draws (the machine is shared and noisy). Run it in release mode.

use clap::Parser;
use cyb_gcs::client::Incoming;
use cyb_gcs::tui::{App, Msg, render, update};
use cyb_protocol::MavHeader;
use cyb_protocol::MavMessage;
use cyb_protocol::dialect::{
    ATTITUDE_QUATERNION_DATA, CYB_CONTROLLER_STATUS_DATA, ESC_STATUS_DATA, HIGHRES_IMU_DATA,
    LOCAL_POSITION_NED_DATA, POSITION_TARGET_LOCAL_NED_DATA,
};
use cyb_tools::median;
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

fn main() -> ExitCode {
    let args = Args::parse();
    if cfg!(debug_assertions) {
        eprintln!("warning: a debug build measures the compiler; use --release");
    }
    let mut app = App::with_synthetic_history(10.0);
    let mut terminal = match Terminal::new(TestBackend::new(200, 60)) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("cyb-bench-tui: {e}");
            return ExitCode::FAILURE;
        }
    };
    let frames = args.frames.max(10);
    let mut draw_ms = Vec::with_capacity(frames);
    for _ in 0..frames {
        let t0 = Instant::now();
        if terminal.draw(|f| render(&app, f)).is_err() {
            return ExitCode::FAILURE;
        }
        draw_ms.push(t0.elapsed().as_secs_f64() * 1e3);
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
            update(&mut app, Msg::Telemetry(Incoming { header, message: message(n), at: now }));
        }
        let t1 = Instant::now();
        update(&mut app, Msg::Tick(now));
        if terminal.draw(|f| render(&app, f)).is_err() {
            return ExitCode::FAILURE;
        }
        update_us.push((t1 - t0).as_secs_f64() * 1e6 / 100.0);
        tick_ms.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    let frame = median(&draw_ms);
    println!("| measurement (200×60 cells, 10 min of history) | median | p99 | target |");
    println!("|---|---:|---:|---|");
    println!("| draw one frame [ms] | {frame:.2} | {:.2} | ≤ 5 ms |", p99(&draw_ms));
    println!("| take in one message [µs] | {:.2} | {:.2} | |", median(&update_us), p99(&update_us));
    println!(
        "| one 50 ms tick at 2000 msg/s: 100 messages + a frame [ms] | {:.2} | {:.2} | ≪ 50 ms ({:.0} % of the tick at p99) |",
        median(&tick_ms),
        p99(&tick_ms),
        100.0 * p99(&tick_ms) / 50.0
    );
    match args.max_frame_ms {
        Some(max) if frame > max => {
            eprintln!("cyb-bench-tui: median frame {frame:.2} ms > {max} ms");
            ExitCode::FAILURE
        }
        _ => ExitCode::SUCCESS,
    }
}
