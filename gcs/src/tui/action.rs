//! What the TUI asks the outside to do. The key handler only decides; the loop around it sends
//! the commands (through the vehicle client), starts the recorder or quits, and reports each
//! command's answer back as a [`Reply`](super::update::Reply).

use cyb_core::trajectory::PolySegment;
use cyb_core::trajectory::feasibility::FeasibilityLimits;
use std::path::PathBuf;

/// One request to the outside (module docs).
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// Arm the motors (`cyb arm`).
    Arm,
    /// Disarm; the vehicle refuses in the air (`cyb disarm`).
    Disarm,
    /// Take off (`cyb takeoff [ALT]`).
    Takeoff {
        /// Height above the vehicle [m]; `None` for the parameter `MIS_TAKEOFF_ALT`.
        altitude_m: Option<f32>,
    },
    /// Land where the vehicle is (`cyb land`).
    Land,
    /// Fly the loaded trajectory (`cyb fly`).
    Fly,
    /// Hold where the vehicle is (`cyb hold`).
    Hold,
    /// Stop the motors in any state; the vehicle falls (`cyb kill`).
    Kill,
    /// Set a parameter, as `cyb params set NAME VALUE` (the value as typed: a number,
    /// `true`/`false` or a choice's label; the outside checks both against the parameter table).
    SetParam {
        /// The parameter's name.
        name: String,
        /// Its new value, as typed.
        value: String,
    },
    /// Switch controllers, as `cyb ctrl set` (`None` keeps the current one).
    SelectController {
        /// Outer controller's name (`geometric`, `mpctc`, …).
        outer: Option<String>,
        /// Inner controller's name (`pid`, `indi`).
        inner: Option<String>,
    },
    /// Download the whole parameter table (its values arrive as telemetry).
    DownloadParams,
    /// Write a parameter file.
    SaveParams {
        /// Where.
        path: PathBuf,
        /// The file's text, rendered from the values the vehicle reported.
        text: String,
        /// Parameters in it.
        count: usize,
    },
    /// Read, plan and check a trajectory file.
    LoadTrajectory {
        /// The file.
        path: PathBuf,
        /// The vehicle's limits to check it against.
        limits: FeasibilityLimits,
        /// The load's number, for its report.
        seq: u64,
    },
    /// Upload a trajectory (already placed where it is to be flown).
    UploadTrajectory {
        /// Its segments, world ENU.
        segments: Vec<PolySegment>,
        /// The vehicle's limits, checked once more before sending.
        limits: FeasibilityLimits,
        /// The upload's number, for its reports.
        seq: u64,
    },
    /// Start recording telemetry.
    StartRecording,
    /// Stop recording telemetry.
    StopRecording,
    /// Move a replay (`cyb replay FILE`): the loop owns it.
    Replay(ReplayControl),
    /// Leave the TUI.
    Quit,
}

/// What a key asks of a replay.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReplayControl {
    /// Pause, or go on (at the end: from the start).
    TogglePause,
    /// Move by this many seconds of log time (back when negative).
    SeekBy(f64),
    /// Back to the log's first frame.
    Restart,
    /// One step faster (true) or slower along the speeds.
    Speed(bool),
}

impl Action {
    /// Whether the vehicle must carry it out (a replay has none); the rest happen on the laptop.
    pub fn needs_vehicle(&self) -> bool {
        !matches!(
            self,
            Action::SaveParams { .. }
                | Action::LoadTrajectory { .. }
                | Action::StartRecording
                | Action::StopRecording
                | Action::Replay(_)
                | Action::Quit
        )
    }
}

impl Action {
    /// A short name for the log: `arm`, `takeoff`, `set INDI_RATE_K_X`, …
    pub fn label(&self) -> String {
        match self {
            Action::Arm => "arm".into(),
            Action::Disarm => "disarm".into(),
            Action::Takeoff { altitude_m: Some(a) } => format!("takeoff {a} m"),
            Action::Takeoff { altitude_m: None } => "takeoff".into(),
            Action::Land => "land".into(),
            Action::Fly => "fly".into(),
            Action::Hold => "hold".into(),
            Action::Kill => "kill".into(),
            Action::SetParam { name, value } => format!("set {name} {value}"),
            Action::SelectController { outer, inner } => {
                let mut s = String::from("ctrl");
                if let Some(o) = outer {
                    s.push_str(&format!(" outer {o}"));
                }
                if let Some(i) = inner {
                    s.push_str(&format!(" inner {i}"));
                }
                s
            }
            Action::DownloadParams => "download parameters".into(),
            Action::SaveParams { path, .. } => format!("save parameters to {}", path.display()),
            Action::LoadTrajectory { path, .. } => format!("load {}", path.display()),
            Action::UploadTrajectory { segments, .. } => format!("upload {} segments", segments.len()),
            Action::StartRecording => "record".into(),
            Action::StopRecording => "stop recording".into(),
            Action::Replay(ReplayControl::TogglePause) => "pause / play".into(),
            Action::Replay(ReplayControl::SeekBy(s)) => format!("seek {s:+} s"),
            Action::Replay(ReplayControl::Restart) => "replay from the start".into(),
            Action::Replay(ReplayControl::Speed(up)) => (if *up { "faster" } else { "slower" }).into(),
            Action::Quit => "quit".into(),
        }
    }
}
