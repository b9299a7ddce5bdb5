//! `cyb log rerun FILE`: a flight log's raw frames (and its planned paths) through the
//! [`Converter`] into a Rerun recording, saved as an `.rrd` file or sent to a viewer.

use super::convert::Converter;
use super::layout;
use ::rerun::{RecordingStream, RecordingStreamBuilder};
use cyb_flightlog::read_file;
use cyb_protocol::framing::Receiver;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The longest the export waits for the file or the viewer to take what was logged (a viewer
/// that is not there must not hang `cyb`).
pub const FLUSH_LIMIT: Duration = Duration::from_secs(30);

/// Where the recording goes.
#[derive(Clone, Debug)]
pub enum Target {
    /// An `.rrd` file.
    Save(PathBuf),
    /// A viewer at this gRPC URL.
    Connect(String),
    /// A viewer started from PATH (`rerun`), or the one already on the default address.
    Spawn,
}

/// What went into the recording.
#[derive(Clone, Debug, Default)]
pub struct Exported {
    /// Raw frames read.
    pub frames: usize,
    /// MAVLink messages converted.
    pub messages: u64,
    /// Poses logged (rows of `world/vehicle`).
    pub poses: u64,
    /// Planned paths logged.
    pub plans: usize,
    /// Why reading the log stopped early, for a file cut short.
    pub truncated: Option<String>,
}

/// The recording stream for `target`; `rerun` names its problem in words.
fn open(target: &Target) -> Result<RecordingStream, String> {
    let builder = RecordingStreamBuilder::new(layout::APPLICATION_ID);
    match target {
        Target::Save(path) => builder.save(path).map_err(|e| format!("{}: {e}", path.display())),
        Target::Connect(url) => builder.connect_grpc_opts(url.clone()).map_err(|e| format!("--connect {url}: {e}")),
        Target::Spawn => builder.spawn().map_err(|e| {
            format!(
                "cannot start the Rerun viewer ({e}): install it (`pip install rerun-sdk=={}`), start `rerun` \
                 and give --connect URL, or write a file with --save OUT.rrd",
                layout::RERUN_VERSION
            )
        }),
    }
}

/// Converts the log at `file` to `target` (module docs). A file that does not read, or holds no
/// MAVLink frame, is an error naming it.
pub fn export(file: &Path, target: &Target) -> Result<Exported, String> {
    let log = read_file(file).map_err(|e| e.to_string())?;
    let Some(last) = log.frames.last().map(|f| f.log_time_ns) else {
        return Err(format!(
            "{}: no MAVLink frames in the log (channel /mavlink): nothing to show",
            file.display()
        ));
    };
    let rec = open(target)?;
    let logging = |e: ::rerun::RecordingStreamError| format!("logging to Rerun failed: {e}");
    let mut c = Converter::default();
    c.start(&rec).map_err(logging)?;
    let mut out =
        Exported { frames: log.frames.len(), truncated: log.truncated.clone(), ..Default::default() };
    let mut plans = log.plans.iter().peekable();
    let mut rx = Receiver::new();
    let mut messages = Vec::new();
    for f in &log.frames {
        while let Some(p) = plans.next_if(|p| p.log_time_ns <= f.log_time_ns) {
            c.plan(&rec, p.log_time_ns, &p.points_enu_m).map_err(logging)?;
            out.plans += 1;
        }
        rx.feed_frames(&f.raw, |fr| messages.push(fr.message));
        for m in messages.drain(..) {
            c.message(&rec, f.log_time_ns, &m).map_err(logging)?;
            out.messages += 1;
        }
    }
    for p in plans {
        c.plan(&rec, p.log_time_ns, &p.points_enu_m).map_err(logging)?;
        out.plans += 1;
    }
    c.finish(&rec, last).map_err(logging)?;
    out.poses = c.poses();
    rec.flush_with_timeout(FLUSH_LIMIT)
        .map_err(|e| format!("Rerun did not take the recording within {} s: {e}", FLUSH_LIMIT.as_secs()))?;
    Ok(out)
}
