//! # cyb-flightlog: flight logs as MCAP
//!
//! One file holds a flight. Every MAVLink frame the ground station (or the SITL) received goes,
//! byte for byte, onto one channel, so a replay is lossless; decoded channels beside it let
//! Foxglove and Rerun show the flight without knowing MAVLink:
//!
//! | topic | encoding | schema | from |
//! |---|---|---|---|
//! | `/mavlink` | `mavlink` (raw frames, v1 or v2) | none | every frame given to [`FlightLogWriter::frame`] |
//! | `/vehicle/pose` | protobuf | `foxglove.PoseInFrame` | LOCAL_POSITION_NED + the latest ATTITUDE_QUATERNION |
//! | `/tf` | protobuf | `foxglove.FrameTransform` (`world` → `base_link`) | the same |
//! | `/reference/pose` | protobuf | `foxglove.PoseInFrame` | POSITION_TARGET_LOCAL_NED |
//! | `/plan` | protobuf | `foxglove.PosesInFrame` | an accepted upload ([`FlightLogWriter::plan`]) |
//! | `/log` | protobuf | `foxglove.Log` | STATUSTEXT |
//! | `/controller`, `/estimator`, `/motors/commands`, `/motors/rpm`, `/trajectory/progress`, `/params`, `/heartbeat` | json | `jsonschema`, one per message ([`json_schema`]) | CYB_CONTROLLER_STATUS, CYB_ESTIMATOR_STATUS, ACTUATOR_OUTPUT_STATUS, ESC_STATUS, CYB_TRAJECTORY_PROGRESS, PARAM_VALUE, HEARTBEAT |
//! | `/truth/pose`, `/truth/tf`, `/truth/state` | protobuf, json | `foxglove.PoseInFrame`, `foxglove.FrameTransform` (`world` → `base_link_truth`), `cyb.TruthState` | a simulator's truth ([`truth`], SITL logs only) |
//!
//! Frames: `world` is ENU, `base_link` is FLU (Foxglove's and ROS's conventions); MAVLink's NED
//! and FRD are converted ([`decode`]). Times are nanoseconds since the Unix epoch, at arrival (a SITL log's
//! are simulated time since boot).
//!
//! The file's metadata holds the recorder and the vehicle (`cyb.vehicle`) and the parameter
//! snapshot (`cyb.parameters`); uploaded trajectories go in as attachments. Chunks are zstd
//! compressed and closed once [`FLUSH_INTERVAL`] of log time has passed (the caller's ticks
//! close them when traffic stops), so a writer killed with SIGKILL loses about that much of
//! what reached it; such a file has no summary, [`read`] still reads it, and [`recover`]
//! rewrites it whole. [`FlightSummary`] gives the paper's columns from the raw frames, and
//! [`FlightTrack`] the data of its flight figures (paths, speed, tracking error).

pub mod clock;
pub mod decode;
pub mod error;
pub mod json_schema;
pub mod read;
pub mod recover;
pub mod summary;
pub mod topics;
pub mod track;
pub mod truth;
pub mod writer;

pub use clock::LogClock;
pub use error::LogError;
pub use read::{LogContents, LoggedFrame, LoggedPlan, read, read_file};
pub use recover::{Recovered, recover};
pub use summary::{FlightSummary, Stats};
pub use track::{ErrorSample, FlightTrack, PathSample, PlanSource, TrackError};
pub use truth::TruthState;
pub use writer::{FLUSH_INTERVAL, FlightLogWriter};
