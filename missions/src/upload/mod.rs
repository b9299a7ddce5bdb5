//! Preparing a trajectory upload on the ground: what to send, where, and whether the vehicle will
//! take it.
//!
//! ```text
//! file ──load_trajectory──> segments ──Placement──> segments ──check_for_upload──> upload
//!   .yaml/.yml, .toml mission: mission_segments (the mission alone; the vehicle takes off and lands)
//!   .toml polynomial file:     as written (poly_file)            summarize: the numbers, for display
//! ```
//!
//! - [`poly_file`]: the polynomial trajectory file, [`parse_poly_toml`] and [`to_poly_toml`].
//! - [`mission_segments`]: a mission as rest-to-rest minimum-snap segments.
//! - [`load_trajectory`]: a file of either kind, chosen by extension and content.
//! - [`Placement`]: fly the coordinates as written, or move the start onto the vehicle.
//! - [`check_for_upload`]: the vehicle's INVALID and INFEASIBLE rules, with the reason in words.
//! - [`summarize`]: duration, extent, peak speed, thrust, tilt and rates.
//!
//! Frames are the core's: world ENU [m], yaw [rad] from east, counter-clockwise.

mod local_check;
mod mission_segments;
mod placement;
pub mod poly_file;
mod source;
mod summary;

pub use local_check::{
    AppliedLimits, JointJumps, MAX_UPLOAD_DURATION_S, UploadCheckError, VehicleVerdict, check_for_upload,
};
pub use mission_segments::mission_segments;
pub use placement::Placement;
pub use poly_file::{PolyFile, PolyFileError, parse_poly_file, parse_poly_toml, to_poly_toml};
pub use source::{TrajectoryFile, TrajectoryFileError, TrajectoryKind, load_trajectory};
pub use summary::{MAX_SAMPLE_DT_S, MIN_SAMPLES_PER_SEGMENT, TrajectorySummary, summarize};
