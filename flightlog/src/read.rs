//! Reading a flight log back, also one that was cut short (no summary, a half-written chunk at
//! the end): every record up to the first that does not read is kept, and the reason the rest
//! did not read is reported.

use crate::error::LogError;
use crate::topics;
use foxglove::messages::PosesInFrame;
use mcap::read::{ChunkFlattener, Options};
use mcap::records::Record;
use std::collections::BTreeMap;
use std::path::Path;

/// One raw MAVLink frame of the log.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoggedFrame {
    /// When it arrived [ns since the Unix epoch].
    pub log_time_ns: u64,
    /// The frame, byte for byte.
    pub raw: Vec<u8>,
}

/// A planned path of the log (a message on [`topics::PLAN`]).
#[derive(Clone, Debug, PartialEq)]
pub struct LoggedPlan {
    /// When the upload was accepted [ns since the Unix epoch].
    pub log_time_ns: u64,
    /// Its points in `world` (ENU) [m], in order.
    pub points_enu_m: Vec<[f64; 3]>,
}

/// A channel of the log.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ChannelInfo {
    /// Its message encoding.
    pub message_encoding: String,
    /// Its schema's name (empty without one).
    pub schema: String,
    /// Messages read.
    pub messages: u64,
}

/// What a log holds.
#[derive(Clone, Debug, Default)]
pub struct LogContents {
    /// The raw frames, in file order (arrival order).
    pub frames: Vec<LoggedFrame>,
    /// The planned paths, in file order; a message that does not decode as
    /// `foxglove.PosesInFrame` is counted in its channel but left out here.
    pub plans: Vec<LoggedPlan>,
    /// Every channel by topic.
    pub channels: BTreeMap<String, ChannelInfo>,
    /// Metadata records: name → values.
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// Attachments: name, media type and size [bytes].
    pub attachments: Vec<(String, String, usize)>,
    /// Why reading stopped before the end, for a file cut short.
    pub truncated: Option<String>,
    /// Whether the file ends with its footer (it was closed properly).
    pub has_summary: bool,
}

/// Reads the log in `bytes` (module docs); `path` names it in errors.
pub fn read(bytes: &[u8], path: &Path) -> Result<LogContents, LogError> {
    let mut records =
        ChunkFlattener::new_with_options(bytes, Options::IgnoreEndMagic | Options::ValidateChunkCrcs)
            .map_err(|source| LogError::Mcap { path: path.to_path_buf(), source })?;
    let mut out = LogContents::default();
    let mut schemas: BTreeMap<u16, String> = BTreeMap::new();
    let mut topic_of: BTreeMap<u16, String> = BTreeMap::new();
    for r in records.by_ref() {
        let r = match r {
            Ok(r) => r,
            Err(e) => {
                out.truncated = Some(e.to_string());
                break;
            }
        };
        match r {
            Record::Schema { header, .. } => {
                schemas.insert(header.id, header.name);
            }
            Record::Channel(c) => {
                let schema = schemas.get(&c.schema_id).cloned().unwrap_or_default();
                topic_of.insert(c.id, c.topic.clone());
                out.channels.entry(c.topic).or_insert(ChannelInfo {
                    message_encoding: c.message_encoding,
                    schema,
                    messages: 0,
                });
            }
            Record::Message { header, data } => {
                let Some(topic) = topic_of.get(&header.channel_id) else { continue };
                if let Some(c) = out.channels.get_mut(topic) {
                    c.messages += 1;
                }
                if topic == topics::MAVLINK {
                    out.frames.push(LoggedFrame { log_time_ns: header.log_time, raw: data.into_owned() });
                } else if topic == topics::PLAN
                    && let Ok(p) = <PosesInFrame as foxglove::Decode>::decode(data.as_ref())
                {
                    let points_enu_m =
                        p.poses.iter().filter_map(|pose| pose.position).map(|v| [v.x, v.y, v.z]).collect();
                    out.plans.push(LoggedPlan { log_time_ns: header.log_time, points_enu_m });
                }
            }
            Record::Metadata(m) => {
                out.metadata.insert(m.name, m.metadata);
            }
            Record::Attachment { header, data, .. } => {
                out.attachments.push((header.name, header.media_type, data.len()))
            }
            Record::Footer(_) => out.has_summary = true,
            _ => {}
        }
    }
    Ok(out)
}

/// Reads the log at `path`.
pub fn read_file(path: &Path) -> Result<LogContents, LogError> {
    let bytes = std::fs::read(path).map_err(|source| LogError::Io { path: path.to_path_buf(), source })?;
    read(&bytes, path)
}
