//! A fixed state for the tests of the state and of the screen, and the helpers that draw and
//! read screens.
//!
//! [`hovering`]: vehicle 1, armed, holding 1.5 m up after a short run north-east; 2 % loss, a
//! heartbeat 0.4 s old; MPC-TC over INDI; four rotors, the third at full command.

use super::model::App;
use super::model::trajectory::{LoadedTrajectory, sample_enu_m};
use super::update::{Msg, update};
use crate::client::link_stats::Heartbeat;
use crate::client::{Incoming, LinkState, Target};
use cyb_core::supervisor::FlightMode;
use cyb_protocol::dialect::{
    ACTUATOR_OUTPUT_STATUS_DATA, CYB_CONTROLLER_STATUS_DATA, CYB_ESTIMATOR_STATUS_DATA,
    CYB_TRAJECTORY_PROGRESS_DATA, CybInnerController, CybOuterController, CybSourceHealth,
    CybTrajectoryState, ESC_STATUS_DATA, EXTENDED_SYS_STATE_DATA, HEARTBEAT_DATA, LOCAL_POSITION_NED_DATA,
    MavLandedState, MavModeFlag, MavSeverity, MavState, PARAM_VALUE_DATA, POSITION_TARGET_LOCAL_NED_DATA,
    STATUSTEXT_DATA,
};
use cyb_protocol::{MavHeader, MavMessage};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use std::time::{Duration, Instant};

/// The session's start: one instant for every test, so times are the same in each.
pub fn t0() -> Instant {
    use std::sync::OnceLock;
    static T0: OnceLock<Instant> = OnceLock::new();
    *T0.get_or_init(Instant::now)
}

/// `s` seconds after [`t0`].
pub fn at(s: f64) -> Instant {
    t0() + Duration::from_secs_f64(s)
}

/// A heartbeat of `mode`, armed unless disarmed.
pub fn heartbeat(mode: FlightMode) -> HEARTBEAT_DATA {
    let base_mode =
        if mode.is_armed() { MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED } else { MavModeFlag::empty() };
    HEARTBEAT_DATA {
        custom_mode: mode as u32,
        base_mode: base_mode | MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
        system_status: MavState::MAV_STATE_ACTIVE,
        ..Default::default()
    }
}

/// The link of vehicle 1, its heartbeat of `mode` received at `hb_at`.
pub fn link(mode: FlightMode, hb_at: Instant) -> LinkState {
    LinkState {
        target: Some(Target { system: 1, component: 1 }),
        heartbeat: Some(Heartbeat { at: hb_at, data: heartbeat(mode) }),
        received: 98,
        lost: 2,
        msgs_per_s: 83.0,
        counting_since: Some(t0()),
        ..Default::default()
    }
}

/// A message of vehicle 1 arriving at `at`.
pub fn incoming(message: MavMessage, at: Instant) -> Msg {
    Msg::Telemetry(Incoming::unframed(MavHeader { system_id: 1, component_id: 1, sequence: 0 }, message, at))
}

/// A single-chunk STATUSTEXT.
pub fn statustext(severity: MavSeverity, s: &str) -> MavMessage {
    let mut t = [0u8; 50];
    t[..s.len()].copy_from_slice(s.as_bytes());
    MavMessage::STATUSTEXT(STATUSTEXT_DATA { severity, text: t.into(), id: 0, chunk_seq: 0 })
}

/// A LOCAL_POSITION_NED.
pub fn position(time_boot_ms: u32, ned_m: [f32; 3], vel_mps: [f32; 3]) -> MavMessage {
    let ([x, y, z], [vx, vy, vz]) = (ned_m, vel_mps);
    MavMessage::LOCAL_POSITION_NED(LOCAL_POSITION_NED_DATA { time_boot_ms, x, y, z, vx, vy, vz })
}

/// The fixed state (module docs), at 100 s into the session.
pub fn hovering() -> App {
    let mut app = App::new(t0());
    let now = at(100.0);
    let send = |app: &mut App, m: MavMessage, s: f64| {
        update(app, incoming(m, at(s)));
    };
    update(&mut app, Msg::Link(link(FlightMode::Hold, now - Duration::from_millis(400))));
    send(
        &mut app,
        MavMessage::EXTENDED_SYS_STATE(EXTENDED_SYS_STATE_DATA {
            landed_state: MavLandedState::MAV_LANDED_STATE_IN_AIR,
            ..Default::default()
        }),
        90.0,
    );
    for i in 0..30u32 {
        let k = i as f32;
        let t_ms = 50_000 + i * 33;
        let v = 0.1 * k;
        send(&mut app, position(t_ms, [0.05 * k, 0.02 * k, -1.5], [v, 0.4 * v, 0.0]), 95.0);
        let target = POSITION_TARGET_LOCAL_NED_DATA {
            time_boot_ms: t_ms,
            x: 0.05 * k,
            y: 0.0,
            z: -1.5,
            ..Default::default()
        };
        send(&mut app, MavMessage::POSITION_TARGET_LOCAL_NED(target), 95.0);
    }
    for (i, (solve_us, err_m)) in
        [(700, 0.03), (800, 0.04), (900, 0.05), (1000, 0.04), (5000, 0.04)].into_iter().enumerate()
    {
        let c = CYB_CONTROLLER_STATUS_DATA {
            time_boot_ms: 51_000 + 50 * i as u32,
            outer: CybOuterController::CYB_OUTER_CONTROLLER_MPCTC,
            inner: CybInnerController::CYB_INNER_CONTROLLER_INDI,
            solve_time_us: solve_us,
            iterations: 7,
            kkt: 1.2e-4,
            cost: 0.5,
            tracking_error: err_m,
            thrust: 6.1,
            saturated_allocations: 12,
            ..Default::default()
        };
        send(&mut app, MavMessage::CYB_CONTROLLER_STATUS(c), 96.0);
    }
    let mut std_dev = [0.0; 15];
    std_dev[..9].copy_from_slice(&[0.012, 0.013, 0.020, 0.031, 0.030, 0.045, 0.0091, 0.0087, 0.0332]);
    let e = CYB_ESTIMATOR_STATUS_DATA {
        time_boot_ms: 51_000,
        healthy: 1,
        source_health: CybSourceHealth::CYB_SOURCE_HEALTH_IMU | CybSourceHealth::CYB_SOURCE_HEALTH_POSITION,
        gyro_bias: [0.0012, -0.0008, 0.0003],
        accel_bias: [0.021, 0.010, -0.040],
        std_dev,
        test_ratio: [0.12, f32::NAN, 1.5, f32::NAN],
        position_applied: 1234,
        position_rejected: 2,
        baro_rejected: 1,
        mag_rejected: 0,
        ..Default::default()
    };
    send(&mut app, MavMessage::CYB_ESTIMATOR_STATUS(e), 96.0);
    let mut actuator = [0.0; 32];
    actuator[..4].copy_from_slice(&[0.62, 0.58, 1.0, 0.60]);
    let a = ACTUATOR_OUTPUT_STATUS_DATA { time_usec: 51_000_000, active: 0b1111, actuator };
    send(&mut app, MavMessage::ACTUATOR_OUTPUT_STATUS(a), 96.0);
    let esc = ESC_STATUS_DATA {
        time_usec: 51_000_000,
        rpm: [13_000, 12_500, 21_000, 12_800],
        ..Default::default()
    };
    send(&mut app, MavMessage::ESC_STATUS(esc), 96.0);
    let p = CYB_TRAJECTORY_PROGRESS_DATA {
        time_boot_ms: 51_000,
        trajectory_id: 33,
        state: CybTrajectoryState::CYB_TRAJECTORY_STATE_LOADED,
        segment_count: 12,
        segment: 0,
        time: 10.0,
        duration: 40.0,
        crc32: 0xdead_beef,
    };
    send(&mut app, MavMessage::CYB_TRAJECTORY_PROGRESS(p), 96.0);
    send(&mut app, statustext(MavSeverity::MAV_SEVERITY_INFO, "mode: hold"), 12.5);
    send(&mut app, statustext(MavSeverity::MAV_SEVERITY_WARNING, "position fix rejected"), 40.0);
    send(&mut app, statustext(MavSeverity::MAV_SEVERITY_CRITICAL, "controller overrun"), 80.25);
    update(&mut app, Msg::Tick(now));
    app
}

/// A `PARAM_VALUE` of `name` (the vehicle's table has [`cyb_params::COUNT`] values).
pub fn param_value(name: &str, value: f32) -> MavMessage {
    let integral = cyb_params::ParamId::from_name(name).is_some_and(|id| id.meta().ty.is_integer());
    MavMessage::PARAM_VALUE(PARAM_VALUE_DATA {
        param_value: value,
        param_count: cyb_params::COUNT as u16,
        param_index: cyb_params::ParamId::from_name(name).map_or(u16::MAX, |id| id.index() as u16),
        param_id: cyb_protocol::conventions::param_field(name).into(),
        param_type: crate::client::params::wire_type(integral),
    })
}

/// `app` hears the vehicle hold `value` for `name`, now.
pub fn heard(app: &mut App, name: &str, value: f32) {
    let now = app.now;
    update(app, incoming(param_value(name, value), now));
}

/// `app` once it heard every parameter at its default and the download ended.
pub fn tuned(mut app: App) -> App {
    let at = app.now;
    for m in cyb_params::ParamMeta::all() {
        let v = app.tuning.default_value(m.id);
        update(&mut app, incoming(param_value(m.name, v), at));
    }
    update(&mut app, Msg::ParamsDownloaded(Ok(cyb_params::COUNT)));
    app
}

/// A vehicle on the ground, disarmed, at the origin, heard at 10 s, the clock at 10 s.
pub fn on_ground() -> App {
    let mut app = App::new(t0());
    update(&mut app, Msg::Link(link(FlightMode::Disarmed, at(10.0))));
    update(&mut app, incoming(position(10_000, [0.0; 3], [0.0; 3]), at(10.0)));
    update(&mut app, Msg::Tick(at(10.0)));
    app
}

/// A loaded, feasible trajectory from `path`: one 4 s segment, 2 m east at 1.5 m height.
pub fn loaded_line(path: std::path::PathBuf) -> LoadedTrajectory {
    use cyb_core::trajectory::{AXES, MAX_COEFFS, PolySegment};
    let mut coeffs = [[0.0; MAX_COEFFS]; AXES];
    coeffs[0][1] = 0.5;
    coeffs[2][0] = 1.5;
    let segments = vec![PolySegment { duration_s: 4.0, coeffs }];
    let traj = cyb_core::trajectory::PiecewisePolynomial::from_segments(&segments).expect("a valid segment");
    LoadedTrajectory {
        path,
        kind: "polynomial trajectory 'line'".into(),
        summary: cyb_missions::upload::summarize(&traj, &cyb_core::vehicle::VehicleParams::reference()),
        check: Ok(()),
        limits: cyb_params::ParamTable::new(&cyb_core::vehicle::VehicleParams::reference())
            .snapshot()
            .feasibility_limits(),
        preview_enu_m: sample_enu_m(&segments, 50),
        segments,
    }
}

/// `app` asks for a load and gets `loaded` back.
pub fn load(app: &mut App, loaded: LoadedTrajectory) {
    let seq = app.trajectory.next_seq();
    update(app, Msg::TrajectoryLoaded { seq, result: Ok(loaded) });
}

/// `app`'s newest upload reports `state` (and, once accepted, a short planned path).
pub fn upload(app: &mut App, state: super::model::trajectory::Upload) {
    let seq = app.trajectory.seq;
    let plan = matches!(state, super::model::trajectory::Upload::Accepted { .. })
        .then(|| vec![[0.0, 0.0, -1.0], [1.0, 0.0, -1.0]]);
    update(app, Msg::Upload { seq, state, plan });
}

/// A replay of a 60 s log at `position_s`, at speed 1.
pub fn replay_status(position_s: f64, paused: bool) -> super::model::replay::ReplayStatus {
    super::model::replay::ReplayStatus {
        file: "a.mcap".into(),
        position: Duration::from_secs_f64(position_s),
        duration: Duration::from_secs(60),
        speed: 1.0,
        paused,
    }
}

/// `app` gets a press of `code`; returns what it asks the outside to do.
pub fn press(app: &mut App, code: crossterm::event::KeyCode) -> Vec<super::action::Action> {
    use crossterm::event::{KeyEvent, KeyModifiers};
    update(app, Msg::Key(KeyEvent::new(code, KeyModifiers::NONE)))
}

/// `app` gets `s` typed, a key per character.
pub fn typed(app: &mut App, s: &str) -> Vec<super::action::Action> {
    s.chars().flat_map(|c| press(app, crossterm::event::KeyCode::Char(c))).collect()
}

/// Draws with `draw` on a `width` × `height` test terminal; returns its buffer.
pub fn draw(width: u16, height: u16, draw: impl Fn(Rect, &mut Buffer)) -> Buffer {
    let mut terminal = Terminal::new(TestBackend::new(width, height)).expect("the test backend cannot fail");
    terminal.draw(|f| draw(f.area(), f.buffer_mut())).expect("the test backend cannot fail");
    terminal.backend().buffer().clone()
}

/// The buffer's text, one string per row.
pub fn lines(buf: &Buffer) -> Vec<String> {
    let w = usize::from(buf.area.width);
    buf.content.chunks(w).map(|row| row.iter().map(|c| c.symbol()).collect()).collect()
}

/// Where `needle` starts in the buffer's text (column, row), the first time.
pub fn find(buf: &Buffer, needle: &str) -> Option<(u16, u16)> {
    lines(buf).iter().enumerate().find_map(|(y, l)| {
        let byte = l.find(needle)?;
        Some((l[..byte].chars().count() as u16, y as u16))
    })
}

/// Whether some row holds `needle`; the message shows the screen otherwise.
#[track_caller]
pub fn assert_shows(buf: &Buffer, needle: &str) {
    let l = lines(buf);
    assert!(l.iter().any(|row| row.contains(needle)), "no {needle:?} on the screen:\n{}", l.join("\n"));
}
