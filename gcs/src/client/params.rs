//! The parameter protocol, ground side.
//!
//! **Download.** `PARAM_REQUEST_LIST`, then every `PARAM_VALUE` is kept by its index; a list that
//! brings nothing within [`FIRST_VALUE_WAIT`] is asked for again, [`LIST_REQUESTS`] times in all. When the stream pauses
//! for [`LIST_GAP`] the indices still missing are asked for one by one with `PARAM_REQUEST_READ`,
//! [`READS_IN_FLIGHT`] at a time, round after round, until all are in; a round that brings nothing
//! new counts against [`DOWNLOAD_IDLE_ROUNDS`]. On a lossy link the
//! result is therefore the same table as on a clean one, only later.
//!
//! **Set.** `PARAM_SET`, answered by the `PARAM_VALUE` of that name. The vehicle echoes the value
//! it now holds: the new one when it accepted the set, the old one (plus a STATUSTEXT saying why)
//! when it refused. No echo within [`SET_TIMEOUT`], or an echo of another value without a refusal
//! (a late answer to something else), sends the set again, up to [`SET_ATTEMPTS`] times (a set is
//! idempotent). A read by name works the same way, up to [`READ_ATTEMPTS`] times.
//!
//! **Why so many attempts.** With a loss `p` in each direction, one attempt (request out, echo
//! back) gets through with probability `(1 − p)²`, and all `N` attempts fail with probability
//! `q = (1 − (1 − p)²)^N`. At `p = 0.3` one attempt fails with probability `0.51`, so `N = 24`
//! gives `q = 0.51^24 ≈ 9.6·10⁻⁸`; at `p = 0.2`, `0.36^24 ≈ 2·10⁻¹¹` (the old `N = 5` failed one
//! read in 166 there, and one in 29 at 30 %). A list request is lost with probability `p` (the
//! vehicle then streams the whole table, of which at least one value comes back almost surely), so
//! [`LIST_REQUESTS`]` = 16` requests all fail with probability `0.3^16 ≈ 4·10⁻⁹`. On a clean link
//! the first attempt answers, so the extra attempts cost nothing there; on a dead link a read or
//! set ends with a timeout after `N ×` [`SET_TIMEOUT`] `= 7.2 s`.

use super::status_text::{Assembler, StatusText, collect_texts};
use super::subscription::Filter;
use super::{ClientError, VehicleClient};
use cyb_protocol::conventions::{param_field, param_name};
use cyb_protocol::dialect::{
    MavParamType, PARAM_REQUEST_LIST_DATA, PARAM_REQUEST_READ_DATA, PARAM_SET_DATA, PARAM_VALUE_DATA,
    STATUSTEXT_DATA,
};
use cyb_protocol::{MavMessage, MessageData};
use std::collections::BTreeMap;
use std::time::Duration;

/// A pause in the list stream after which missing values are read one by one.
pub const LIST_GAP: Duration = Duration::from_millis(60);
/// Wait for the first value after a list request before asking again.
pub const FIRST_VALUE_WAIT: Duration = Duration::from_millis(250);
/// Reads outstanding at once while filling gaps.
pub const READS_IN_FLIGHT: usize = 16;
/// Rounds in a row that bring no new value before the download gives up.
pub const DOWNLOAD_IDLE_ROUNDS: u32 = 20;
/// Wait for a set's echo before sending it again.
pub const SET_TIMEOUT: Duration = Duration::from_millis(300);
/// Sends of one set before giving up (module docs: at 30 % loss each way all fail with
/// probability `0.51^24 ≈ 10⁻⁷`).
pub const SET_ATTEMPTS: u32 = 24;
/// Sends of one read by name before giving up (as [`SET_ATTEMPTS`]).
pub const READ_ATTEMPTS: u32 = 24;
/// List requests sent before a download that got no value at all gives up.
pub const LIST_REQUESTS: u32 = 16;

/// One parameter as the vehicle reports it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ParamValue {
    /// Name.
    pub name: String,
    /// Value (the number itself: the vehicle encodes C_CAST style).
    pub value: f32,
    /// Index in the vehicle's table.
    pub index: u16,
    /// Wire type, e.g. `REAL32`, `INT32`.
    #[serde(rename = "type")]
    pub kind: &'static str,
}

impl ParamValue {
    fn from_message(m: &PARAM_VALUE_DATA) -> Self {
        Self {
            name: param_name(&m.param_id).to_string(),
            value: m.param_value,
            index: m.param_index,
            kind: type_name(m.param_type),
        }
    }
}

/// Progress of a download.
#[derive(Clone, Copy, Debug)]
pub struct DownloadProgress {
    /// Values in.
    pub received: usize,
    /// Values the vehicle has (0 until the first arrives).
    pub count: usize,
}

/// How a download went.
#[derive(Clone, Debug)]
pub struct Download {
    /// Every value, in index order.
    pub values: Vec<ParamValue>,
    /// Values that came from the list stream.
    pub from_list: usize,
    /// Reads sent to fill gaps.
    pub reads_sent: usize,
}

/// The vehicle's answer to a set.
#[derive(Clone, Debug)]
pub struct SetReply {
    /// The echo: the value the vehicle now holds.
    pub echo: ParamValue,
    /// Whether it holds the value asked for.
    pub accepted: bool,
    /// Texts it sent meanwhile (a refusal's reason, a reboot notice).
    pub texts: Vec<StatusText>,
    /// Sends it took.
    pub attempts: u32,
}

fn type_name(t: MavParamType) -> &'static str {
    match t {
        MavParamType::MAV_PARAM_TYPE_REAL32 => "REAL32",
        MavParamType::MAV_PARAM_TYPE_INT32 => "INT32",
        MavParamType::MAV_PARAM_TYPE_UINT8 => "UINT8",
        MavParamType::MAV_PARAM_TYPE_INT8 => "INT8",
        MavParamType::MAV_PARAM_TYPE_UINT16 => "UINT16",
        MavParamType::MAV_PARAM_TYPE_INT16 => "INT16",
        MavParamType::MAV_PARAM_TYPE_UINT32 => "UINT32",
        MavParamType::MAV_PARAM_TYPE_UINT64 => "UINT64",
        MavParamType::MAV_PARAM_TYPE_INT64 => "INT64",
        MavParamType::MAV_PARAM_TYPE_REAL64 => "REAL64",
    }
}

/// The wire type for a value of a parameter the metadata calls integral or not.
pub fn wire_type(integral: bool) -> MavParamType {
    if integral { MavParamType::MAV_PARAM_TYPE_INT32 } else { MavParamType::MAV_PARAM_TYPE_REAL32 }
}

impl VehicleClient {
    /// Downloads the whole table (module docs); `progress` is called as values arrive.
    pub async fn param_download(
        &self,
        mut progress: impl FnMut(DownloadProgress),
    ) -> Result<Download, ClientError> {
        let target = self.target()?;
        let mut sub = self.subscribe(Filter::Ids(vec![PARAM_VALUE_DATA::ID]), 4096).await?;
        let mut got: BTreeMap<u16, ParamValue> = BTreeMap::new();
        let mut count: Option<usize> = None;
        let mut from_list = 0;
        let mut reads_sent = 0;
        let mut idle_rounds = 0;
        let mut list_requests = 1;
        let started = tokio::time::Instant::now();
        let list = MavMessage::PARAM_REQUEST_LIST(PARAM_REQUEST_LIST_DATA {
            target_system: target.system,
            target_component: target.component,
        });
        self.send(list.clone()).await?;
        // Phase 1: the list stream, until it pauses.
        while let Ok(Some(i)) =
            tokio::time::timeout(if count.is_some() { LIST_GAP } else { FIRST_VALUE_WAIT }, sub.recv()).await
        {
            if let MavMessage::PARAM_VALUE(v) = i.message {
                count.get_or_insert(usize::from(v.param_count));
                if got.insert(v.param_index, ParamValue::from_message(&v)).is_none() {
                    from_list += 1;
                }
                progress(DownloadProgress { received: got.len(), count: count.unwrap_or(0) });
                if count == Some(got.len()) {
                    break;
                }
            }
        }
        // Phase 2: read what is missing.
        loop {
            let Some(n) = count else {
                // Not a single value yet: ask for the list again.
                list_requests += 1;
                if list_requests >= LIST_REQUESTS {
                    return Err(ClientError::Timeout {
                        what: "parameter list".into(),
                        attempts: list_requests,
                        waited: started.elapsed(),
                    });
                }
                self.send(list.clone()).await?;
                if let Ok(Some(i)) = tokio::time::timeout(FIRST_VALUE_WAIT, sub.recv()).await
                    && let MavMessage::PARAM_VALUE(v) = i.message
                {
                    count = Some(usize::from(v.param_count));
                    got.insert(v.param_index, ParamValue::from_message(&v));
                    from_list += 1;
                }
                continue;
            };
            if got.len() >= n {
                break;
            }
            let missing: Vec<u16> =
                (0..n as u16).filter(|i| !got.contains_key(i)).take(READS_IN_FLIGHT).collect();
            for &index in &missing {
                let read = MavMessage::PARAM_REQUEST_READ(PARAM_REQUEST_READ_DATA {
                    param_index: index as i16,
                    target_system: target.system,
                    target_component: target.component,
                    param_id: [0u8; 16].into(),
                });
                self.send(read).await?;
                reads_sent += 1;
            }
            let before = got.len();
            let round_end = tokio::time::Instant::now() + LIST_GAP;
            while let Ok(Some(i)) = tokio::time::timeout_at(round_end, sub.recv()).await {
                if let MavMessage::PARAM_VALUE(v) = i.message {
                    got.insert(v.param_index, ParamValue::from_message(&v));
                    progress(DownloadProgress { received: got.len(), count: n });
                    if missing.iter().all(|k| got.contains_key(k)) {
                        break;
                    }
                }
            }
            if got.len() == before {
                idle_rounds += 1;
                if idle_rounds >= DOWNLOAD_IDLE_ROUNDS {
                    return Err(ClientError::Timeout {
                        what: format!("parameter download ({} of {n} values)", got.len()),
                        attempts: idle_rounds,
                        waited: started.elapsed(),
                    });
                }
            } else {
                idle_rounds = 0;
            }
        }
        Ok(Download { values: got.into_values().collect(), from_list, reads_sent })
    }

    /// Reads one parameter by name.
    pub async fn param_read(&self, name: &str) -> Result<ParamValue, ClientError> {
        let target = self.target()?;
        let mut sub = self.subscribe(Filter::Ids(vec![PARAM_VALUE_DATA::ID]), 256).await?;
        let started = tokio::time::Instant::now();
        for _ in 0..READ_ATTEMPTS {
            let read = MavMessage::PARAM_REQUEST_READ(PARAM_REQUEST_READ_DATA {
                param_index: -1,
                target_system: target.system,
                target_component: target.component,
                param_id: param_field(name).into(),
            });
            self.send(read).await?;
            let deadline = tokio::time::Instant::now() + SET_TIMEOUT;
            while let Ok(Some(i)) = tokio::time::timeout_at(deadline, sub.recv()).await {
                if let MavMessage::PARAM_VALUE(v) = i.message
                    && param_name(&v.param_id) == name
                {
                    return Ok(ParamValue::from_message(&v));
                }
            }
        }
        Err(ClientError::Timeout {
            what: format!("read of {name}"),
            attempts: READ_ATTEMPTS,
            waited: started.elapsed(),
        })
    }

    /// Sets one parameter and waits for its echo (module docs).
    pub async fn param_set(
        &self,
        name: &str,
        value: f32,
        kind: MavParamType,
    ) -> Result<SetReply, ClientError> {
        let target = self.target()?;
        let ids = vec![PARAM_VALUE_DATA::ID, STATUSTEXT_DATA::ID];
        let mut sub = self.subscribe(Filter::Ids(ids), 256).await?;
        let mut texts = Assembler::default();
        let mut collected = Vec::new();
        let started = tokio::time::Instant::now();
        for attempt in 0..SET_ATTEMPTS {
            let set = MavMessage::PARAM_SET(PARAM_SET_DATA {
                param_value: value,
                target_system: target.system,
                target_component: target.component,
                param_id: param_field(name).into(),
                param_type: kind,
            });
            self.send(set).await?;
            let deadline = tokio::time::Instant::now() + SET_TIMEOUT;
            while let Ok(Some(i)) = tokio::time::timeout_at(deadline, sub.recv()).await {
                match i.message {
                    MavMessage::STATUSTEXT(t) => collected.extend(texts.push(&t)),
                    MavMessage::PARAM_VALUE(v) if param_name(&v.param_id) == name => {
                        let echo = ParamValue::from_message(&v);
                        let accepted = echo.value.to_bits() == value.to_bits() || echo.value == value;
                        if !accepted {
                            // The refusal's STATUSTEXT follows the echo.
                            collect_texts(&mut sub, &mut texts, &mut collected).await;
                            // An old value with no refusal: a late echo of something else (or our
                            // set was lost and this answers another request); ask again.
                            if collected.is_empty() && attempt + 1 < SET_ATTEMPTS {
                                break;
                            }
                        }
                        return Ok(SetReply { echo, accepted, texts: collected, attempts: attempt + 1 });
                    }
                    _ => {}
                }
            }
        }
        Err(ClientError::Timeout {
            what: format!("set of {name}"),
            attempts: SET_ATTEMPTS,
            waited: started.elapsed(),
        })
    }
}
