//! [`FlightLogWriter`]: frames in, an MCAP file out (crate docs).
//!
//! The writer closes the current chunk (zstd) and hands it to the operating system whenever
//! [`FLUSH_INTERVAL`] of log time has passed since the last time, so a process killed without
//! warning leaves a file whose every closed chunk reads back: at most about that interval is
//! lost. [`FlightLogWriter::finish`] writes the summary (indexes, statistics).

use crate::clock::LogClock;
use crate::decode::{self, Decoded, Decoder};
use crate::error::LogError;
use crate::json_schema;
use crate::topics;
use crate::truth::{TRUTH_STATE_DESCRIPTION, TRUTH_STATE_SCHEMA, TruthState};
use cyb_protocol::MavMessage;
use foxglove::Encode;
use mcap::records::{MessageHeader, Metadata};
use mcap::{Attachment, Compression, WriteOptions, Writer};
use std::borrow::Cow;
use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The longest a message waits in an open chunk: the loss bound of a killed recorder.
pub const FLUSH_INTERVAL: Duration = Duration::from_secs(1);
/// MCAP profile: none of the registered ones (no ROS).
const PROFILE: &str = "";

/// A flight log being written (module docs).
pub struct FlightLogWriter {
    path: PathBuf,
    w: Writer<BufWriter<File>>,
    clock: LogClock,
    decoder: Decoder,
    channels: HashMap<&'static str, u16>,
    raw_channel: u16,
    sequence: u32,
    last_flush_ns: u64,
    frames: u64,
}

impl FlightLogWriter {
    /// Creates `path` (replacing a file there), with log times from `clock` and `recorder` (e.g.
    /// `cyb 0.1.0`) as the MCAP library string.
    pub fn create(path: &Path, recorder: &str, clock: LogClock) -> Result<Self, LogError> {
        let io = |source| LogError::Io { path: path.to_path_buf(), source };
        let file = File::create(path).map_err(io)?;
        let options = WriteOptions::new()
            .profile(PROFILE)
            .library(recorder)
            .compression(Some(Compression::Zstd))
            // One thread: the recorder must not compete with the ground station's screen.
            .compression_threads(0)
            // Chunks close by time (FLUSH_INTERVAL), or at this size when the stream is fast.
            .chunk_size(Some(1 << 20));
        let mut w = options
            .create(BufWriter::new(file))
            .map_err(|source| LogError::Mcap { path: path.to_path_buf(), source })?;
        let mut meta = BTreeMap::new();
        meta.insert("dialect".to_string(), "common + cybflight (protocol/mavlink/cybflight.xml)".to_string());
        let raw_channel = w
            .add_channel(0, topics::MAVLINK, topics::MAVLINK_ENCODING, &meta)
            .map_err(|source| LogError::Mcap { path: path.to_path_buf(), source })?;
        let started = clock.started_unix_ns();
        Ok(Self {
            path: path.to_path_buf(),
            w,
            clock,
            decoder: Decoder::default(),
            channels: HashMap::new(),
            raw_channel,
            sequence: 0,
            last_flush_ns: started,
            frames: 0,
        })
    }

    fn mcap<T>(&self, r: mcap::McapResult<T>) -> Result<T, LogError> {
        r.map_err(|source| LogError::Mcap { path: self.path.clone(), source })
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Frames written so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// The log's clock.
    pub fn clock(&self) -> LogClock {
        self.clock
    }

    /// The channel of `topic`, made on first use with the schema of `T`.
    fn protobuf_channel<T: Encode>(&mut self, topic: &'static str) -> Result<u16, LogError> {
        if let Some(&id) = self.channels.get(topic) {
            return Ok(id);
        }
        let schema_id = match T::get_schema() {
            Some(s) => {
                let r = self.w.add_schema(&s.name, &s.encoding, &s.data);
                self.mcap(r)?
            }
            None => 0,
        };
        let r = self.w.add_channel(schema_id, topic, &T::get_message_encoding(), &BTreeMap::new());
        let id = self.mcap(r)?;
        self.channels.insert(topic, id);
        Ok(id)
    }

    /// The JSON channel of `topic` for the message `name`, made on first use; its schema says
    /// `description` (the MAVLink message's when `None`).
    fn json_channel(
        &mut self,
        topic: &'static str,
        name: &str,
        description: Option<&str>,
        fields: &serde_json::Value,
    ) -> Result<u16, LogError> {
        if let Some(&id) = self.channels.get(topic) {
            return Ok(id);
        }
        let schema = match description {
            Some(d) => json_schema::described(name, d, fields),
            None => json_schema::schema(name, fields),
        }
        .to_string();
        let r = self.w.add_schema(name, "jsonschema", schema.as_bytes());
        let schema_id = self.mcap(r)?;
        let r = self.w.add_channel(schema_id, topic, "json", &BTreeMap::new());
        let id = self.mcap(r)?;
        self.channels.insert(topic, id);
        Ok(id)
    }

    fn write(&mut self, channel_id: u16, log_time_ns: u64, data: &[u8]) -> Result<(), LogError> {
        self.sequence = self.sequence.wrapping_add(1);
        let header = MessageHeader {
            channel_id,
            sequence: self.sequence,
            log_time: log_time_ns,
            publish_time: log_time_ns,
        };
        let r = self.w.write_to_known_channel(&header, data);
        self.mcap(r)
    }

    fn write_encoded<T: Encode>(
        &mut self,
        topic: &'static str,
        log_time_ns: u64,
        message: &T,
    ) -> Result<(), LogError> {
        let id = self.protobuf_channel::<T>(topic)?;
        let mut buf = Vec::with_capacity(message.encoded_len().unwrap_or(64));
        message.encode(&mut buf).map_err(|e| LogError::Encode {
            path: self.path.clone(),
            topic: topic.to_string(),
            why: e.to_string(),
        })?;
        self.write(id, log_time_ns, &buf)
    }

    /// Logs one received frame: `raw` as it came, and `message` (its decoding) on the decoded
    /// channels. Closes the chunk when it is due (module docs).
    pub fn frame(&mut self, at: Instant, raw: &[u8], message: &MavMessage) -> Result<(), LogError> {
        self.frame_at(self.clock.log_time_ns(at), raw, message)
    }

    /// [`FlightLogWriter::frame`] at the log time `t` [ns] the caller keeps (the SITL's simulated
    /// time), not the clock's. Times must not go back.
    pub fn frame_at(&mut self, t: u64, raw: &[u8], message: &MavMessage) -> Result<(), LogError> {
        self.write(self.raw_channel, t, raw)?;
        self.frames += 1;
        for d in self.decoder.decode(t, message) {
            match d {
                Decoded::Pose { topic, pose } => self.write_encoded(topic, t, &pose)?,
                Decoded::Transform(tf) => self.write_encoded(topics::TF, t, &tf)?,
                Decoded::Log(l) => self.write_encoded(topics::LOG, t, &l)?,
                Decoded::Json { topic, name, value } => {
                    let id = self.json_channel(topic, name, None, &value)?;
                    self.write(id, t, value.to_string().as_bytes())?;
                }
            }
        }
        self.flush_if_due(t)
    }

    /// Logs the planned path of an accepted upload (local NED [m]).
    pub fn plan(&mut self, at: Instant, points_ned_m: &[[f32; 3]]) -> Result<(), LogError> {
        self.plan_at(self.clock.log_time_ns(at), points_ned_m)
    }

    /// [`FlightLogWriter::plan`] at the log time `t` [ns].
    pub fn plan_at(&mut self, t: u64, points_ned_m: &[[f32; 3]]) -> Result<(), LogError> {
        self.write_encoded(topics::PLAN, t, &decode::plan(t, points_ned_m))
    }

    /// Logs a simulator's true state at the log time `t` [ns] on the truth channels
    /// ([`crate::truth`]): the pose, the transform to the true body frame, and the JSON state.
    /// Closes the chunk when it is due.
    pub fn truth(&mut self, t: u64, state: &TruthState) -> Result<(), LogError> {
        self.write_encoded(topics::TRUTH_POSE, t, &state.pose(t))?;
        self.write_encoded(topics::TRUTH_TF, t, &state.transform(t))?;
        let value = serde_json::to_value(state).map_err(|e| LogError::Encode {
            path: self.path.clone(),
            topic: topics::TRUTH_STATE.to_string(),
            why: e.to_string(),
        })?;
        let id = self.json_channel(
            topics::TRUTH_STATE,
            TRUTH_STATE_SCHEMA,
            Some(TRUTH_STATE_DESCRIPTION),
            &value,
        )?;
        self.write(id, t, value.to_string().as_bytes())?;
        self.flush_if_due(t)
    }

    /// Writes a metadata record.
    pub fn metadata(&mut self, name: &str, values: BTreeMap<String, String>) -> Result<(), LogError> {
        let r = self.w.write_metadata(&Metadata { name: name.to_string(), metadata: values });
        self.mcap(r)
    }

    /// Attaches a file (an uploaded trajectory) at `at`.
    pub fn attach(&mut self, at: Instant, name: &str, media_type: &str, data: &[u8]) -> Result<(), LogError> {
        self.attach_at(self.clock.log_time_ns(at), name, media_type, data)
    }

    /// [`FlightLogWriter::attach`] at the log time `t` [ns].
    pub fn attach_at(&mut self, t: u64, name: &str, media_type: &str, data: &[u8]) -> Result<(), LogError> {
        let a = Attachment {
            log_time: t,
            create_time: t,
            name: name.into(),
            media_type: media_type.into(),
            data: Cow::Borrowed(data),
        };
        let r = self.w.attach(&a);
        self.mcap(r)
    }

    /// Closes the chunk when [`FLUSH_INTERVAL`] of log time has passed since the last close.
    pub fn flush_if_due(&mut self, log_time_ns: u64) -> Result<(), LogError> {
        if log_time_ns.saturating_sub(self.last_flush_ns) >= FLUSH_INTERVAL.as_nanos() as u64 {
            self.flush(log_time_ns)?;
        }
        Ok(())
    }

    /// Closes the chunk and hands everything written to the operating system.
    pub fn flush(&mut self, log_time_ns: u64) -> Result<(), LogError> {
        self.last_flush_ns = log_time_ns;
        let r = self.w.flush();
        self.mcap(r)
    }

    /// Writes the summary, hands the file to the disk (`fsync`) and closes it; returns the
    /// frames logged. Every error on the way is returned: a file that reports success is whole.
    pub fn finish(mut self) -> Result<u64, LogError> {
        let r = self.w.finish();
        self.mcap(r)?;
        let io = |source| LogError::Io { path: self.path.clone(), source };
        let mut file = self.w.into_inner();
        file.flush().map_err(io)?;
        file.get_ref().sync_all().map_err(io)?;
        Ok(self.frames)
    }
}
