//! `cyb tui --rerun [URL]`: the live telemetry to a Rerun viewer over gRPC, through the same
//! [`Converter`](super::convert::Converter) as `cyb log rerun`.
//!
//! The TUI hands each message to [`Viewer::telemetry`], which only tries to queue it: a thread of
//! its own owns the recording stream and converts, so a slow or gone viewer never holds up the
//! screen. When the queue is full the message is dropped and counted. [`Viewer::finish`] waits at
//! most [`FINISH_LIMIT`] for what is queued to reach the viewer and says how it went, so a viewer
//! that went away shows as an outcome line, never a panic or a hang.
//!
//! Log times are the arrival times on the laptop's clock [ns since the Unix epoch], as a
//! recording's are.

use crate::client::Incoming;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

/// Messages that may wait for the converter thread.
pub const QUEUE: usize = 4096;
/// The longest [`Viewer::finish`] waits for the viewer to take what is queued.
pub const FINISH_LIMIT: Duration = Duration::from_secs(3);

/// `at` on the laptop's clock [ns since the Unix epoch].
pub fn epoch_ns(at: Instant) -> u64 {
    let now = SystemTime::now().duration_since(UNIX_EPOCH).unwrap_or_default();
    let ns = now.saturating_sub(at.elapsed()).as_nanos();
    u64::try_from(ns).unwrap_or(u64::MAX)
}

/// The live stream, or nothing when `--rerun` was not given (module docs).
#[derive(Default)]
pub struct Viewer {
    #[cfg(feature = "rerun")]
    live: Option<imp::Live>,
}

#[cfg(not(feature = "rerun"))]
impl Viewer {
    /// With a URL: an error, this binary has no Rerun.
    pub fn start(url: Option<&str>) -> Result<Self, String> {
        match url {
            Some(_) => Err(super::missing_feature("--rerun")),
            None => Ok(Self::default()),
        }
    }
    /// Nothing to do.
    pub fn telemetry(&mut self, _m: &Incoming) {}
    /// Nothing to do.
    pub fn plan(&mut self, _plan_ned_m: &[[f32; 3]]) {}
    /// Nothing to say.
    pub fn finish(self) -> Option<String> {
        None
    }
}

#[cfg(feature = "rerun")]
impl Viewer {
    /// Streams to the viewer at `url`; `None` streams nothing. A URL Rerun does not take is an
    /// error; a viewer that is not there yet is not (the SDK keeps trying).
    pub fn start(url: Option<&str>) -> Result<Self, String> {
        Ok(Self { live: url.map(imp::Live::start).transpose()? })
    }

    /// Queues `m` for the viewer, without waiting; dropped (and counted) when the queue is full.
    pub fn telemetry(&mut self, m: &Incoming) {
        if let Some(l) = &mut self.live {
            l.send(imp::Item::Message(epoch_ns(m.at), Box::new(m.message.clone())));
        }
    }

    /// Queues the planned path of an accepted upload, local NED [m].
    pub fn plan(&mut self, plan_ned_m: &[[f32; 3]]) {
        if let Some(l) = &mut self.live {
            let enu = plan_ned_m
                .iter()
                .filter_map(|&p| cyb_flightlog::decode::enu_of_ned(p))
                .map(|v| [v.x, v.y, v.z])
                .collect();
            l.send(imp::Item::Plan(epoch_ns(Instant::now()), enu));
        }
    }

    /// Ends the stream (module docs); the outcome in words, `None` when nothing was streamed.
    pub fn finish(self) -> Option<String> {
        self.live.map(imp::Live::finish)
    }
}

#[cfg(feature = "rerun")]
mod imp {
    use super::super::convert::Converter;
    use super::super::layout;
    use super::{FINISH_LIMIT, QUEUE};
    use ::rerun::{RecordingStream, RecordingStreamBuilder};
    use cyb_protocol::MavMessage;
    use std::sync::mpsc;

    /// What the TUI hands over.
    pub enum Item {
        /// A message and its log time [ns since the Unix epoch].
        Message(u64, Box<MavMessage>),
        /// A planned path in `world` (ENU) [m], and when it was accepted.
        Plan(u64, Vec<[f64; 3]>),
    }

    /// How the converter thread ended.
    struct Done {
        converted: u64,
        /// The first logging error, if any.
        failed: Option<String>,
        /// The last flush's error, if any.
        flush: Option<String>,
    }

    /// The queue to the converter thread, and its outcome.
    pub struct Live {
        url: String,
        tx: mpsc::SyncSender<Item>,
        done: mpsc::Receiver<Done>,
        dropped: u64,
    }

    impl Live {
        /// The stream is made, used and dropped on the converter thread: the SDK's gRPC client
        /// blocks on sending, which must not happen on the TUI's async runtime.
        pub fn start(url: &str) -> Result<Self, String> {
            let (tx, rx) = mpsc::sync_channel(QUEUE);
            let (done_tx, done) = mpsc::channel();
            let (opened_tx, opened) = mpsc::channel();
            let target = url.to_string();
            std::thread::Builder::new()
                .name("cyb-rerun".into())
                .spawn(move || {
                    match RecordingStreamBuilder::new(layout::APPLICATION_ID).connect_grpc_opts(target) {
                        Ok(rec) => {
                            let _ = opened_tx.send(Ok(()));
                            let _ = done_tx.send(convert(&rec, &rx));
                        }
                        Err(e) => {
                            let _ = opened_tx.send(Err(e.to_string()));
                        }
                    }
                })
                .map_err(|e| format!("--rerun: cannot start its thread: {e}"))?;
            match opened.recv() {
                Ok(Ok(())) => Ok(Self { url: url.to_string(), tx, done, dropped: 0 }),
                Ok(Err(e)) => Err(format!(
                    "--rerun {url}: {e} (a viewer's address looks like {})",
                    layout::DEFAULT_VIEWER_URL
                )),
                Err(_) => Err(format!("--rerun {url}: the Rerun thread stopped before it connected")),
            }
        }

        pub fn send(&mut self, item: Item) {
            if self.tx.try_send(item).is_err() {
                self.dropped += 1;
            }
        }

        pub fn finish(self) -> String {
            let Self { url, tx, done, dropped } = self;
            drop(tx);
            let lost =
                if dropped > 0 { format!(", {dropped} dropped while it was slow") } else { String::new() };
            match done.recv_timeout(FINISH_LIMIT + std::time::Duration::from_secs(1)) {
                Ok(Done { converted, failed: None, flush: None }) => {
                    format!("rerun: {converted} messages streamed to {url}{lost}")
                }
                Ok(Done { converted, failed, flush }) => format!(
                    "rerun: {converted} messages given to {url}{lost}, but the viewer did not take everything: {}",
                    [failed, flush].into_iter().flatten().collect::<Vec<_>>().join("; ")
                ),
                Err(_) => format!(
                    "rerun: the viewer at {url} did not take what was queued within {} s{lost}; the rest is lost",
                    FINISH_LIMIT.as_secs()
                ),
            }
        }
    }

    /// The converter thread: everything queued into `rec`, then a flush of at most FINISH_LIMIT.
    fn convert(rec: &RecordingStream, rx: &mpsc::Receiver<Item>) -> Done {
        let mut c = Converter::default();
        let mut failed = c.start(rec).err().map(|e| e.to_string());
        let (mut converted, mut last_ns) = (0u64, 0u64);
        for item in rx {
            let r = match item {
                Item::Message(t, m) => {
                    converted += 1;
                    last_ns = last_ns.max(t);
                    c.message(rec, t, &m)
                }
                Item::Plan(t, points) => c.plan(rec, t, &points),
            };
            if let (Err(e), None) = (r, &failed) {
                failed = Some(e.to_string());
            }
        }
        if let (Err(e), None) = (c.finish(rec, last_ns), &failed) {
            failed = Some(e.to_string());
        }
        let flush = rec.flush_with_timeout(FINISH_LIMIT).err().map(|e| e.to_string());
        Done { converted, failed, flush }
    }
}
