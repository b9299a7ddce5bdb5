//! MAVLink messages into the decoded channels (crate docs' table).
//!
//! Positions: local NED `[n, e, d]` → world ENU `[e, n, −d]`. Attitudes: MAVLink's quaternion
//! (body FRD → local NED) → body FLU → world ENU, through the protocol crate's one conversion
//! ([`attitude_from_ned_frd`]). A pose waits for the first attitude; a non-finite value gives no
//! decoded message (the raw frame is logged all the same).

use crate::topics;
use cyb_protocol::MavMessage;
use cyb_protocol::dialect::{MavSeverity, STATUSTEXT_DATA};
use cyb_protocol::ned::{attitude_from_ned_frd, yaw_enu};
use foxglove::messages::{
    FrameTransform, Log, Pose, PoseInFrame, PosesInFrame, Quaternion, Timestamp, Vector3, log,
};

/// One decoded message for a channel.
#[derive(Clone, Debug, PartialEq)]
pub enum Decoded {
    /// `foxglove.PoseInFrame` on `topic`.
    Pose {
        /// The channel.
        topic: &'static str,
        /// The message.
        pose: PoseInFrame,
    },
    /// `foxglove.FrameTransform` on [`topics::TF`].
    Transform(FrameTransform),
    /// `foxglove.Log` on [`topics::LOG`].
    Log(Log),
    /// The message's fields as JSON on `topic`, its schema titled `name`.
    Json {
        /// The channel.
        topic: &'static str,
        /// The MAVLink message's name.
        name: &'static str,
        /// Its fields.
        value: serde_json::Value,
    },
}

/// The decoder's memory: the latest attitude, world ENU ← body FLU, `[w, x, y, z]`.
#[derive(Clone, Debug, Default)]
pub struct Decoder {
    attitude_enu_flu: Option<[f64; 4]>,
}

/// A log time [ns since the Unix epoch] as a Foxglove timestamp.
pub fn timestamp(log_time_ns: u64) -> Timestamp {
    let sec = u32::try_from(log_time_ns / 1_000_000_000).unwrap_or(u32::MAX);
    Timestamp::new(sec, (log_time_ns % 1_000_000_000) as u32)
}

/// Local NED [m] → world ENU [m], `None` when not finite.
pub fn enu_of_ned(ned_m: [f32; 3]) -> Option<Vector3> {
    let [n, e, d] = ned_m.map(f64::from);
    [n, e, d].iter().all(|x| x.is_finite()).then_some(Vector3 { x: e, y: n, z: -d })
}

fn quaternion([w, x, y, z]: [f64; 4]) -> Quaternion {
    Quaternion { x, y, z, w }
}

const IDENTITY: [f64; 4] = [1.0, 0.0, 0.0, 0.0];

fn level(severity: MavSeverity) -> log::Level {
    use MavSeverity as S;
    match severity {
        S::MAV_SEVERITY_EMERGENCY | S::MAV_SEVERITY_ALERT | S::MAV_SEVERITY_CRITICAL => log::Level::Fatal,
        S::MAV_SEVERITY_ERROR => log::Level::Error,
        S::MAV_SEVERITY_WARNING => log::Level::Warning,
        S::MAV_SEVERITY_NOTICE | S::MAV_SEVERITY_INFO => log::Level::Info,
        S::MAV_SEVERITY_DEBUG => log::Level::Debug,
    }
}

/// A STATUSTEXT's text (up to its first NUL).
pub fn status_text(m: &STATUSTEXT_DATA) -> String {
    let bytes: &[u8] = m.text.as_ref();
    let end = bytes.iter().position(|&b| b == 0).unwrap_or(bytes.len());
    String::from_utf8_lossy(&bytes[..end]).into_owned()
}

impl Decoder {
    /// The decoded messages of `message`, received at `log_time_ns`.
    pub fn decode(&mut self, log_time_ns: u64, message: &MavMessage) -> Vec<Decoded> {
        let stamp = Some(timestamp(log_time_ns));
        let mut out = Vec::new();
        match message {
            MavMessage::ATTITUDE_QUATERNION(m) => {
                if let Some(a) = attitude_from_ned_frd([m.q1, m.q2, m.q3, m.q4]) {
                    let q = a.0;
                    self.attitude_enu_flu = Some([q.w, q.i, q.j, q.k].map(f64::from));
                }
            }
            MavMessage::LOCAL_POSITION_NED(m) => {
                if let (Some(p), Some(q)) = (enu_of_ned([m.x, m.y, m.z]), self.attitude_enu_flu) {
                    let pose = Pose { position: Some(p), orientation: Some(quaternion(q)) };
                    out.push(Decoded::Pose {
                        topic: topics::POSE,
                        pose: PoseInFrame {
                            timestamp: stamp,
                            frame_id: topics::WORLD_FRAME.into(),
                            pose: Some(pose),
                        },
                    });
                    out.push(Decoded::Transform(FrameTransform {
                        timestamp: stamp,
                        parent_frame_id: topics::WORLD_FRAME.into(),
                        child_frame_id: topics::BODY_FRAME.into(),
                        translation: Some(p),
                        rotation: Some(quaternion(q)),
                    }));
                }
            }
            MavMessage::POSITION_TARGET_LOCAL_NED(m) => {
                if let Some(p) = enu_of_ned([m.x, m.y, m.z]) {
                    // The reference's heading, a yaw about up in ENU; level otherwise.
                    let q = if m.yaw.is_finite() {
                        let half = f64::from(yaw_enu(m.yaw)) / 2.0;
                        [half.cos(), 0.0, 0.0, half.sin()]
                    } else {
                        IDENTITY
                    };
                    let pose = Pose { position: Some(p), orientation: Some(quaternion(q)) };
                    out.push(Decoded::Pose {
                        topic: topics::REFERENCE,
                        pose: PoseInFrame {
                            timestamp: stamp,
                            frame_id: topics::WORLD_FRAME.into(),
                            pose: Some(pose),
                        },
                    });
                }
            }
            MavMessage::STATUSTEXT(m) => out.push(Decoded::Log(Log {
                timestamp: stamp,
                level: level(m.severity) as i32,
                message: status_text(m),
                name: "vehicle".into(),
                file: String::new(),
                line: 0,
            })),
            _ => {}
        }
        let name = message_name(message);
        if let Some(topic) = topics::json_topic(name)
            && let Some(value) = fields(message)
        {
            out.push(Decoded::Json { topic, name, value });
        }
        out
    }
}

/// The message's name (`CYB_CONTROLLER_STATUS`).
pub fn message_name(message: &MavMessage) -> &'static str {
    use cyb_protocol::Message;
    message.message_name()
}

/// The message's fields as a JSON object (its serde form without the enum's tag).
pub fn fields(message: &MavMessage) -> Option<serde_json::Value> {
    match serde_json::to_value(message).ok()? {
        serde_json::Value::Object(mut o) => {
            o.remove("type");
            Some(serde_json::Value::Object(o))
        }
        _ => None,
    }
}

/// The planned path `points_ned_m` (local NED [m]) as a `foxglove.PosesInFrame` in `world`.
pub fn plan(log_time_ns: u64, points_ned_m: &[[f32; 3]]) -> PosesInFrame {
    let poses = points_ned_m
        .iter()
        .filter_map(|&p| enu_of_ned(p))
        .map(|p| Pose { position: Some(p), orientation: Some(quaternion(IDENTITY)) })
        .collect();
    PosesInFrame { timestamp: Some(timestamp(log_time_ns)), frame_id: topics::WORLD_FRAME.into(), poses }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cyb_protocol::dialect::{
        ATTITUDE_QUATERNION_DATA, CYB_CONTROLLER_STATUS_DATA, LOCAL_POSITION_NED_DATA,
    };

    #[test]
    fn a_pose_is_enu_and_flu_and_waits_for_an_attitude() {
        let mut d = Decoder::default();
        let pos = MavMessage::LOCAL_POSITION_NED(LOCAL_POSITION_NED_DATA {
            x: 1.0,
            y: 2.0,
            z: -3.0,
            ..Default::default()
        });
        assert!(d.decode(0, &pos).is_empty(), "no attitude yet");
        // Heading east in NED: yaw +90° about down = a quarter turn, w = x-less, z = sin(45°).
        let s = std::f32::consts::FRAC_1_SQRT_2;
        let att =
            MavMessage::ATTITUDE_QUATERNION(ATTITUDE_QUATERNION_DATA { q1: s, q4: s, ..Default::default() });
        d.decode(0, &att);
        let out = d.decode(1_500_000_000, &pos);
        let Some(Decoded::Pose { topic, pose }) = out.first() else { panic!("{out:?}") };
        assert_eq!(*topic, topics::POSE);
        let p = pose.pose.as_ref().unwrap();
        let v = p.position.unwrap();
        assert_eq!((v.x, v.y, v.z), (2.0, 1.0, 3.0), "ENU of NED (1, 2, −3)");
        let q = p.orientation.unwrap();
        // Facing east is ENU yaw 0: the identity.
        assert!((q.w.abs() - 1.0).abs() < 1e-6 && q.z.abs() < 1e-6, "{q:?}");
        assert_eq!(pose.timestamp, Some(Timestamp::new(1, 500_000_000)));
        assert!(matches!(out.get(1), Some(Decoded::Transform(_))));
    }

    #[test]
    fn json_channels_carry_the_fields_without_the_tag() {
        let m = MavMessage::CYB_CONTROLLER_STATUS(CYB_CONTROLLER_STATUS_DATA {
            tracking_error: 0.25,
            ..Default::default()
        });
        let out = Decoder::default().decode(0, &m);
        let [Decoded::Json { topic, name, value }] = out.as_slice() else { panic!("{out:?}") };
        assert_eq!((*topic, *name), ("/controller", "CYB_CONTROLLER_STATUS"));
        assert_eq!(value["tracking_error"], 0.25);
        assert!(value.get("type").is_none());
    }
}
