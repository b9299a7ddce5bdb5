//! The channels' topics and the metadata records' names (the table is in the crate docs).

/// Raw MAVLink frames.
pub const MAVLINK: &str = "/mavlink";
/// The message encoding of [`MAVLINK`]: each message is one frame as received.
pub const MAVLINK_ENCODING: &str = "mavlink";
/// The vehicle's pose.
pub const POSE: &str = "/vehicle/pose";
/// The transform `world` → `base_link`.
pub const TF: &str = "/tf";
/// The reference the controllers track.
pub const REFERENCE: &str = "/reference/pose";
/// The planned path of an accepted upload.
pub const PLAN: &str = "/plan";
/// Status texts.
pub const LOG: &str = "/log";
/// The world frame's id (ENU).
pub const WORLD_FRAME: &str = "world";
/// The body frame's id (FLU).
pub const BODY_FRAME: &str = "base_link";
/// The simulator's true pose (SITL logs).
pub const TRUTH_POSE: &str = "/truth/pose";
/// The transform `world` → [`TRUTH_BODY_FRAME`] (SITL logs).
pub const TRUTH_TF: &str = "/truth/tf";
/// The simulator's true state as JSON (SITL logs).
pub const TRUTH_STATE: &str = "/truth/state";
/// The true body frame's id (FLU), beside the estimate's [`BODY_FRAME`].
pub const TRUTH_BODY_FRAME: &str = "base_link_truth";
/// Metadata: who recorded the log and which vehicle it is.
pub const VEHICLE_METADATA: &str = "cyb.vehicle";
/// Metadata: the parameter snapshot at the start (name → value).
pub const PARAMETERS_METADATA: &str = "cyb.parameters";
/// Metadata: how a SITL flight was set up and timed (seed, mission, plan times).
pub const SITL_METADATA: &str = "cyb.sitl";

/// The JSON channel of a message, by MAVLink message name; `None` for messages that have no
/// decoded channel of their own.
pub fn json_topic(message_name: &str) -> Option<&'static str> {
    Some(match message_name {
        "CYB_CONTROLLER_STATUS" => "/controller",
        "CYB_ESTIMATOR_STATUS" => "/estimator",
        "ACTUATOR_OUTPUT_STATUS" => "/motors/commands",
        "ESC_STATUS" => "/motors/rpm",
        "CYB_TRAJECTORY_PROGRESS" => "/trajectory/progress",
        "PARAM_VALUE" => "/params",
        "HEARTBEAT" => "/heartbeat",
        _ => return None,
    })
}
