//! Ground truth: what a simulator knew about the vehicle and the vehicle did not, on channels of
//! their own beside the vehicle's stream, so a SITL log shows the estimate against the truth.
//!
//! | topic | encoding | schema |
//! |---|---|---|
//! | [`topics::TRUTH_POSE`] | protobuf | `foxglove.PoseInFrame` in `world` |
//! | [`topics::TRUTH_TF`] | protobuf | `foxglove.FrameTransform`, `world` → [`topics::TRUTH_BODY_FRAME`] |
//! | [`topics::TRUTH_STATE`] | json | `jsonschema` titled [`TRUTH_STATE_SCHEMA`]: the fields of [`TruthState`] |
//!
//! Frames as on the decoded channels: world ENU, body FLU. The truth's body frame has its own id,
//! so Foxglove draws it beside the estimate's `base_link`.

use crate::decode::timestamp;
use crate::topics;
use foxglove::messages::{FrameTransform, Pose, PoseInFrame, Quaternion, Vector3};
use serde::Serialize;

/// The schema title of [`topics::TRUTH_STATE`].
pub const TRUTH_STATE_SCHEMA: &str = "cyb.TruthState";

/// What [`TRUTH_STATE_SCHEMA`]'s schema says the channel is.
pub const TRUTH_STATE_DESCRIPTION: &str = "The simulator's true state of the vehicle (not the estimate): \
world ENU, body FLU; time_us is simulated time since boot [µs].";

/// One sample of the simulator's true state (module docs), the body at its centre of mass.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TruthState {
    /// Simulated time since boot [µs].
    pub time_us: u64,
    /// Position, world ENU [m].
    pub position_enu_m: [f64; 3],
    /// Velocity, world ENU [m/s].
    pub velocity_enu_mps: [f64; 3],
    /// Attitude, world ENU ← body FLU, as `[w, x, y, z]`.
    pub attitude_wxyz: [f64; 4],
    /// Angular rate, body FLU [rad/s].
    pub body_rate_flu_radps: [f64; 3],
    /// Kinematic acceleration, world ENU [m/s²].
    pub acceleration_enu_mps2: [f64; 3],
    /// Rotor speeds, rotor order (motor 1 first) [rad/s].
    pub rotor_speed_radps: Vec<f64>,
    /// Collective rotor thrust along body +z [N].
    pub thrust_n: f64,
    /// Wind at the vehicle, world ENU [m/s] (zeros in calm air).
    pub wind_enu_mps: [f64; 3],
}

fn position(p: [f64; 3]) -> Vector3 {
    Vector3 { x: p[0], y: p[1], z: p[2] }
}

fn rotation([w, x, y, z]: [f64; 4]) -> Quaternion {
    Quaternion { x, y, z, w }
}

impl TruthState {
    /// The pose on [`topics::TRUTH_POSE`] at `log_time_ns`.
    pub fn pose(&self, log_time_ns: u64) -> PoseInFrame {
        PoseInFrame {
            timestamp: Some(timestamp(log_time_ns)),
            frame_id: topics::WORLD_FRAME.into(),
            pose: Some(Pose {
                position: Some(position(self.position_enu_m)),
                orientation: Some(rotation(self.attitude_wxyz)),
            }),
        }
    }

    /// The transform on [`topics::TRUTH_TF`] at `log_time_ns`.
    pub fn transform(&self, log_time_ns: u64) -> FrameTransform {
        FrameTransform {
            timestamp: Some(timestamp(log_time_ns)),
            parent_frame_id: topics::WORLD_FRAME.into(),
            child_frame_id: topics::TRUTH_BODY_FRAME.into(),
            translation: Some(position(self.position_enu_m)),
            rotation: Some(rotation(self.attitude_wxyz)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> TruthState {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        TruthState {
            time_us: 1_500_000,
            position_enu_m: [1.0, 2.0, 3.0],
            velocity_enu_mps: [0.5, 0.0, -0.25],
            // A quarter turn about up: the body faces north.
            attitude_wxyz: [h, 0.0, 0.0, h],
            body_rate_flu_radps: [0.0, 0.0, 0.1],
            acceleration_enu_mps2: [0.0; 3],
            rotor_speed_radps: vec![1000.0; 4],
            thrust_n: 5.9,
            wind_enu_mps: [0.0; 3],
        }
    }

    #[test]
    fn the_pose_and_transform_carry_the_truth_in_world_to_the_true_body_frame() {
        let s = sample();
        let p = s.pose(1_500_000_000);
        assert_eq!(p.frame_id, "world");
        assert_eq!(p.timestamp, Some(foxglove::messages::Timestamp::new(1, 500_000_000)));
        let pose = p.pose.unwrap();
        let v = pose.position.unwrap();
        assert_eq!((v.x, v.y, v.z), (1.0, 2.0, 3.0));
        let q = pose.orientation.unwrap();
        assert_eq!((q.w, q.x, q.y, q.z), (s.attitude_wxyz[0], 0.0, 0.0, s.attitude_wxyz[3]));
        let tf = s.transform(1_500_000_000);
        assert_eq!((tf.parent_frame_id.as_str(), tf.child_frame_id.as_str()), ("world", "base_link_truth"));
        assert_eq!(tf.translation, pose.position);
        assert_eq!(tf.rotation, pose.orientation);
    }

    #[test]
    fn the_state_schema_lists_every_field_and_says_what_it_is() {
        let value = serde_json::to_value(sample()).unwrap();
        let schema = crate::json_schema::described(TRUTH_STATE_SCHEMA, TRUTH_STATE_DESCRIPTION, &value);
        assert_eq!(schema["title"], "cyb.TruthState");
        assert!(schema["description"].as_str().unwrap().contains("not the estimate"));
        for (field, ty) in [("time_us", "integer"), ("position_enu_m", "array"), ("thrust_n", "number")] {
            assert_eq!(schema["properties"][field]["type"], ty, "{field}");
        }
        assert_eq!(value["rotor_speed_radps"].as_array().unwrap().len(), 4);
    }
}
