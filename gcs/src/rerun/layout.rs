//! Where things go in a Rerun recording of a flight: the entity paths, the timelines and the
//! frames, shared by the file export and the live stream.
//!
//! ```text
//! world                     ViewCoordinates RIGHT_HAND_Z_UP: ENU (x east, y north, z up) [m]
//! ├── vehicle               Transform3D world ← base_link (FLU), one row per pose
//! │   ├── body              Boxes3D, the airframe (static)
//! │   └── axes              Arrows3D, forward red, left green, up blue (static)
//! ├── reference             Points3D, the reference the controllers track
//! └── path
//!     ├── executed          LineStrips3D, the estimate's path, coloured by speed
//!     ├── reference         LineStrips3D, the reference's path
//!     └── plan              LineStrips3D, the planned path of an accepted upload
//! plots/…                   Scalars: tracking error [m], solve time [µs], iterations, speed
//!                           [m/s], motor commands [0, 1]
//! log                       TextLog, the vehicle's status texts
//! ```
//!
//! Every row is on two timelines: [`LOG_TIME`] (the arrival time, as in the flight log) and
//! [`FLIGHT_TIME`] (seconds since the first message).

/// The application id of the recordings.
pub const APPLICATION_ID: &str = "cybflight";
/// Timeline: arrival time [ns since the Unix epoch], the flight log's log time.
pub const LOG_TIME: &str = "log_time";
/// Timeline: time since the first message of the recording [s].
pub const FLIGHT_TIME: &str = "flight_time";

/// The world frame, ENU.
pub const WORLD: &str = "world";
/// The vehicle: a transform from its body frame (FLU) to [`WORLD`].
pub const VEHICLE: &str = "world/vehicle";
/// The airframe drawn as a box, in the body frame.
pub const VEHICLE_BODY: &str = "world/vehicle/body";
/// The body axes drawn as arrows.
pub const VEHICLE_AXES: &str = "world/vehicle/axes";
/// The reference position.
pub const REFERENCE: &str = "world/reference";
/// The executed path (the estimate).
pub const EXECUTED_PATH: &str = "world/path/executed";
/// The reference's path.
pub const REFERENCE_PATH: &str = "world/path/reference";
/// The planned path of the latest accepted upload.
pub const PLAN_PATH: &str = "world/path/plan";
/// `CYB_CONTROLLER_STATUS.tracking_error` [m].
pub const TRACKING_ERROR: &str = "plots/tracking_error_m";
/// `CYB_CONTROLLER_STATUS.solve_time_us` [µs] (0, not measured, is left out).
pub const SOLVE_TIME: &str = "plots/solve_time_us";
/// `CYB_CONTROLLER_STATUS.iterations`.
pub const ITERATIONS: &str = "plots/iterations";
/// The estimate's speed, |LOCAL_POSITION_NED.v| [m/s].
pub const SPEED: &str = "plots/speed_mps";
/// The vehicle's status texts.
pub const LOG: &str = "log";

/// Motor `i`'s command, `ACTUATOR_OUTPUT_STATUS.actuator[i]` [0, 1].
pub fn motor_command(i: usize) -> String {
    format!("plots/motor_command/{i}")
}

/// The Rerun version the recordings are written with (gcs/Cargo.toml pins the crate to it); a
/// viewer or reader should be the same.
pub const RERUN_VERSION: &str = "0.36.3";

/// The viewer's own default address (`rerun` listens there for SDKs).
pub const DEFAULT_VIEWER_URL: &str = "rerun+http://127.0.0.1:9876/proxy";

/// The airframe box's half sizes, FLU [m]: about a 250 mm quad.
pub const BODY_HALF_SIZE_M: [f32; 3] = [0.12, 0.12, 0.03];
/// The body axes' length [m].
pub const AXIS_LENGTH_M: f32 = 0.25;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_vehicle_parts_are_under_the_vehicle_so_they_move_with_it() {
        for p in [VEHICLE_BODY, VEHICLE_AXES] {
            assert!(p.starts_with(&format!("{VEHICLE}/")), "{p}");
        }
        for p in [VEHICLE, REFERENCE, EXECUTED_PATH, REFERENCE_PATH, PLAN_PATH] {
            assert!(p.starts_with(&format!("{WORLD}/")), "{p}");
        }
        assert_eq!(motor_command(3), "plots/motor_command/3");
    }
}
