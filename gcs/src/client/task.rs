//! The client task: the one owner of the link.
//!
//! While no vehicle has been found, any traffic on the link makes it ask (REQUEST_MESSAGE,
//! broadcast) for a heartbeat, so connecting takes a round trip rather than up to a second.
//!
//! Each turn of its loop it does whichever comes first: bytes from the transport (decoded, counted
//! and handed to the subscribers), a request from the API (send a frame, add a subscriber, stop),
//! our heartbeat (1 Hz, so the vehicle can tell that a ground station is there), or the
//! one-second tick that closes the rate window. The [`LinkState`] is published at most every 20 ms
//! while frames arrive, at once when the target or its heartbeat changes, and on every tick.

use super::link_stats::{LinkCounter, LinkState, observe};
use super::subscription::{Incoming, Subscriber};
use crate::link::Transport;
use cyb_protocol::MavMessage;
use cyb_protocol::MessageData;
use cyb_protocol::dialect::{
    COMMAND_LONG_DATA, HEARTBEAT_DATA, MavAutopilot, MavCmd, MavModeFlag, MavState, MavType,
};
use cyb_protocol::framing::{Encoder, Receiver};
use cyb_protocol::signing::{
    SecretKey, Signer, SigningClock, Verifier, signature_block, timestamp_of_unix_us,
};
use std::sync::Arc;
use std::time::{Duration, Instant};
use tokio::sync::{mpsc, oneshot, watch};

/// The counts are published at most this often while frames arrive (and on every tick).
const PUBLISH_INTERVAL: Duration = Duration::from_millis(20);

/// How often a heartbeat is asked for while no vehicle has been found.
const ASK_INTERVAL: Duration = Duration::from_millis(200);

/// What the API asks of the task.
pub(crate) enum Request {
    /// Send this message, addressed by the caller.
    Send(Box<MavMessage>, oneshot::Sender<bool>),
    /// Add a subscriber.
    Subscribe(Subscriber),
}

/// The task's fixed settings.
pub(crate) struct TaskConfig {
    pub want_system: Option<u8>,
    pub encoder: Encoder,
    pub send_heartbeat: bool,
    pub signer: Signer,
    pub verify: Option<SecretKey>,
}

/// Signed streams of the vehicle side the client tracks.
const SIGNED_STREAMS: usize = 8;

/// The wall clock as a signing timestamp [10 µs since 2015-01-01].
fn signing_now_10us() -> u64 {
    let unix_us = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_micros() as u64)
        .unwrap_or(0);
    timestamp_of_unix_us(unix_us)
}

pub(crate) async fn run(
    mut transport: Transport,
    mut config: TaskConfig,
    mut requests: mpsc::Receiver<Request>,
    state_tx: watch::Sender<LinkState>,
) {
    let mut rx = Receiver::new();
    let mut verifier = Verifier::<SIGNED_STREAMS>::default();
    let mut state = LinkState::default();
    let mut counter = LinkCounter::default();
    let mut subscribers: Vec<Subscriber> = Vec::new();
    let mut buf = vec![0u8; 4096];
    let mut heartbeat = tokio::time::interval(Duration::from_secs(1));
    let start = Instant::now();
    let mut second =
        tokio::time::interval_at((start + Duration::from_secs(1)).into(), Duration::from_secs(1));
    let mut last_publish = start;
    let mut second_start = start;
    let stream = transport.is_stream();
    let mut last_ask: Option<Instant> = None;
    loop {
        tokio::select! {
            got = transport.recv(&mut buf) => {
                let n = match got {
                    Ok(0) if stream => { state.closed = Some("the peer closed the link".into()); break; }
                    Ok(n) => n,
                    Err(e) => { state.closed = Some(e.to_string()); break; }
                };
                counter.bytes(n);
                let mut changed = false;
                let had_target = state.target.is_some();
                let now = Instant::now();
                let mut clock = SigningClock::starting_at(signing_now_10us());
                rx.feed_frames(&buf[..n], |frame| {
                    let header = frame.header;
                    if signature_block(frame.raw_bytes()).is_some() {
                        state.signed_received += 1;
                    }
                    if let Some(key) = &config.verify
                        && verifier.check(key, frame.raw_bytes(), header.system_id, header.component_id, &mut clock).is_err()
                    {
                        state.unauthenticated += 1;
                        return;
                    }
                    changed |= observe(&mut state, &mut counter, config.want_system, header, &frame.message, now);
                    if state.target.is_some_and(|t| u32::from(t.system) == header.system_id) {
                        let raw = Arc::from(frame.raw_bytes());
                        let m = Incoming { header, message: frame.message, at: now, raw };
                        subscribers.retain(|s| s.offer(&m));
                    }
                });
                state.parse_errors = rx.counters().parse_errors;
                // The vehicle just found: our heartbeat goes at once, not at the next tick, which
                // a link that learns its peer from the first datagram (udpin) could not send yet,
                // and which a short command (`cyb status`) ends before: the vehicle's link
                // failsafe hears every ground station that connects (docs/failsafes.md).
                if !had_target && state.target.is_some() && config.send_heartbeat {
                    heartbeat.reset_immediately();
                }
                if state.target.is_none() && last_ask.is_none_or(|t: Instant| now.duration_since(t) >= ASK_INTERVAL) {
                    // Someone speaks but no heartbeat yet: ask for one instead of waiting up to 1 s.
                    last_ask = Some(now);
                    let ask = MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
                        command: MavCmd::MAV_CMD_REQUEST_MESSAGE,
                        param1: HEARTBEAT_DATA::ID as f32,
                        target_system: config.want_system.unwrap_or(0),
                        target_component: 0,
                        ..Default::default()
                    });
                    send(&mut transport, &mut config.encoder, &mut config.signer, &ask, &mut state).await;
                }
                if changed || now.duration_since(last_publish) >= PUBLISH_INTERVAL {
                    last_publish = now;
                    state_tx.send_replace(state.clone());
                }
            }
            request = requests.recv() => match request {
                Some(Request::Send(message, done)) => {
                    let ok = send(&mut transport, &mut config.encoder, &mut config.signer, &message, &mut state).await;
                    let _ = done.send(ok);
                }
                Some(Request::Subscribe(s)) => subscribers.push(s),
                None => break,
            },
            _ = heartbeat.tick(), if config.send_heartbeat => {
                let hb = MavMessage::HEARTBEAT(HEARTBEAT_DATA {
                    custom_mode: 0,
                    mavtype: MavType::MAV_TYPE_GCS,
                    autopilot: MavAutopilot::MAV_AUTOPILOT_INVALID,
                    base_mode: MavModeFlag::empty(),
                    system_status: MavState::MAV_STATE_ACTIVE,
                    mavlink_version: 3,
                });
                send(&mut transport, &mut config.encoder, &mut config.signer, &hb, &mut state).await;
            }
            _ = second.tick() => {
                let now = Instant::now();
                counter.tick_second(&mut state, now - second_start);
                second_start = now;
                state_tx.send_replace(state.clone());
            }
        }
    }
    state_tx.send_replace(state);
}

async fn send(
    transport: &mut Transport,
    encoder: &mut Encoder,
    signer: &mut Signer,
    message: &MavMessage,
    state: &mut LinkState,
) -> bool {
    let frame = signer.encode(encoder, message, signing_now_10us());
    match transport.send(frame.raw_bytes()).await {
        Ok(true) => true,
        Ok(false) | Err(_) => {
            state.unsent += 1;
            false
        }
    }
}
