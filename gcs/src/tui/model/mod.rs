//! The TUI's state, [`App`]: everything the screen shows and nothing of the terminal.
//!
//! [`App`] changes only through [`update`](super::update::update) and is read by the view, which
//! is a pure function of it. Time is what the messages say: [`App::now`] is the latest
//! [`Msg::Tick`](super::update::Msg::Tick), so the same messages give the same screen.
//!
//! - [`ring`]: the bounded history every plot reads.
//! - [`samples`], [`history`]: one sample per telemetry message, and the histories of them.
//! - [`telemetry`]: how each message lands in the state.
//! - [`vehicle`]: mode and phase (the rule of `cyb status`); [`names`]: the wire enums' words.
//! - [`stats`]: tracking-error RMS, solve-time mean, p99 and maximum.
//! - [`log`]: the STATUSTEXT log.
//! - [`tuning`]: the parameter table as the vehicle reported it; [`trajectory`]: trajectory
//!   files, the loaded one and its upload.
//! - [`ui`]: page, focus and overlays; [`replay`]: where a replay of a log is.

pub mod guide;
pub mod history;
pub mod log;
pub mod names;
pub mod replay;
pub mod ring;
pub mod samples;
pub mod stats;
mod synthetic;
pub mod telemetry;
pub mod trajectory;
pub mod tuning;
pub mod ui;
pub mod vehicle;

use crate::client::LinkState;
use cyb_core::supervisor::FlightMode;
use cyb_protocol::dialect::HEARTBEAT_DATA;
use history::History;
use log::MessageLog;
use replay::ReplayStatus;
use samples::MAX_ROTORS;
use stats::{RunningRms, SOLVE_WINDOW, SolveTimeStats};
use std::time::Instant;
use trajectory::TrajectoryPanel;
use tuning::Tuning;
use ui::Ui;
use vehicle::{Phase, Vehicle};

/// A rotor command within this of 0 or of 1 counts as at its limit.
pub const SATURATION_MARGIN: f32 = 0.005;

/// Figures of the current flight, from the last arming on.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FlightStats {
    /// Tracking error while a plan is flown.
    pub tracking: RunningRms,
    /// Rotor command samples at a limit (0 or 1, within [`SATURATION_MARGIN`]) while a plan is
    /// flown, per rotor.
    pub rotor_at_limit: [u64; MAX_ROTORS],
}

/// The TUI's state (module docs).
#[derive(Debug)]
pub struct App {
    /// When the session started; the log's times count from it.
    pub started: Instant,
    /// The latest tick.
    pub now: Instant,
    /// The client's link figures, with the vehicle's last heartbeat.
    pub link: LinkState,
    /// The latest of the slow state messages.
    pub vehicle: Vehicle,
    /// The plots' histories.
    pub history: History,
    /// Figures of this flight.
    pub flight: FlightStats,
    /// The message log.
    pub log: MessageLog,
    /// The planned path, local NED [m], sampled from the uploaded trajectory (empty when none).
    pub plan_ned_m: Vec<[f32; 3]>,
    /// Telemetry is being recorded to a file (as the outside reports it).
    pub recording: bool,
    /// The parameter table.
    pub tuning: Tuning,
    /// Trajectory files and the upload.
    pub trajectory: TrajectoryPanel,
    /// Telemetry messages the loop dropped because the screen fell behind (the subscription's
    /// misses, as the outside reports them).
    pub telemetry_missed: u64,
    /// Focus and overlays.
    pub ui: Ui,
    /// Set when the telemetry is a log's, replayed (`cyb replay FILE`): there is no vehicle to
    /// command.
    pub replay: Option<ReplayStatus>,
}

impl App {
    /// A session that starts at `now`, with nothing heard yet.
    pub fn new(now: Instant) -> Self {
        Self {
            started: now,
            now,
            link: LinkState::default(),
            vehicle: Vehicle::default(),
            history: History::default(),
            flight: FlightStats::default(),
            log: MessageLog::default(),
            plan_ned_m: Vec::new(),
            recording: false,
            tuning: Tuning::default(),
            trajectory: TrajectoryPanel::default(),
            telemetry_missed: 0,
            ui: Ui::default(),
            replay: None,
        }
    }

    /// The vehicle's last heartbeat.
    pub fn heartbeat(&self) -> Option<&HEARTBEAT_DATA> {
        self.link.heartbeat.as_ref().map(|h| &h.data)
    }

    /// Armed, by the heartbeat.
    pub fn armed(&self) -> bool {
        self.heartbeat().is_some_and(vehicle::armed)
    }

    /// The flight mode, by the heartbeat.
    pub fn mode(&self) -> Option<FlightMode> {
        self.heartbeat().and_then(vehicle::mode)
    }

    /// The mode's name, as `cyb status` prints it (`unknown` without one).
    pub fn mode_name(&self) -> &'static str {
        self.mode().map_or("unknown", FlightMode::name)
    }

    /// The phase ([`vehicle`]).
    pub fn phase(&self) -> Phase {
        vehicle::phase(self.heartbeat(), self.vehicle.landed)
    }

    /// Whether the controllers fly a plan (takeoff, hold, trajectory, land).
    pub fn flying(&self) -> bool {
        self.mode().is_some_and(FlightMode::is_flying)
    }

    /// The vehicle's latest position, local NED [m], when finite.
    pub fn position_ned_m(&self) -> Option<[f32; 3]> {
        self.history.position.last().map(|p| p.position_ned_m).filter(|p| p.iter().all(|x| x.is_finite()))
    }

    /// The latest tracking error [m].
    pub fn tracking_error_m(&self) -> Option<f32> {
        self.history.controller.last().map(|c| c.tracking_error_m)
    }

    /// The tracking error's RMS over this flight [m].
    pub fn tracking_rms_m(&self) -> Option<f64> {
        self.flight.tracking.value()
    }

    /// Solve-time figures over the newest [`SOLVE_WINDOW`] samples.
    pub fn solve_time(&self) -> Option<SolveTimeStats> {
        SolveTimeStats::of(self.history.controller.newest(SOLVE_WINDOW).map(|c| c.solve_time_us))
    }

    /// Takes a new copy of the link's state. Arming (disarmed before, armed now) starts a new
    /// flight: its figures start over.
    pub fn set_link(&mut self, link: LinkState) {
        let was_armed = self.armed();
        self.link = link;
        if self.armed() && !was_armed {
            self.flight = FlightStats::default();
        }
    }
}
