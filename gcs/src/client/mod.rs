//! The vehicle client: one task that owns the link ([`task`]), and the async API everything
//! else uses — telemetry subscriptions, commands, parameters and the trajectory upload.
//!
//! ```text
//!  CLI / TUI ──requests (bounded)──> client task ──frames──> transport ──> vehicle
//!            <──subscriptions (bounded, counted misses)──┘
//!            <──LinkState (watch: latest value)──────────┘
//! ```
//!
//! The protocols ([`commands`], [`params`], [`upload`]) are async functions on [`VehicleClient`]:
//! each subscribes to the replies it needs before it sends, so no reply can slip past it.

pub mod commands;
mod error;
pub mod link_stats;
pub mod params;
pub mod phase;
pub mod status_text;
pub mod subscription;
mod task;
pub mod upload;

pub use error::ClientError;
pub use link_stats::{LinkState, Target};
pub use subscription::{Filter, Incoming, Subscription};

use crate::link::{LinkSpec, Transport};
use cyb_protocol::MavMessage;
use cyb_protocol::framing::Encoder;
use cyb_protocol::signing::{SecretKey, Signer};
use std::sync::Arc;
use std::sync::atomic::AtomicU64;
use std::time::Duration;
use subscription::Subscriber;
use task::{Request, TaskConfig};
use tokio::sync::{mpsc, oneshot, watch};

/// Our signing link id.
pub const GCS_LINK_ID: u8 = 0;

/// Requests the API may have queued for the task.
const REQUEST_QUEUE: usize = 64;

/// How the client identifies itself and which vehicle it wants.
#[derive(Clone, Debug)]
pub struct ClientConfig {
    /// The link.
    pub link: LinkSpec,
    /// Talk to this system only; `None` takes the first vehicle heard.
    pub system_id: Option<u8>,
    /// Our system id (255 is the ground station's by convention).
    pub gcs_system_id: u8,
    /// Our component id (`MAV_COMP_ID_MISSIONPLANNER`).
    pub gcs_component_id: u8,
    /// Send a GCS heartbeat at 1 Hz.
    pub send_heartbeat: bool,
    /// Sign everything sent with this key (`cyb --key`).
    pub key: Option<SecretKey>,
    /// Take only the vehicle's frames signed with this key, fresh (docs/signing.md); others are
    /// dropped and counted in [`LinkState::unauthenticated`].
    pub verify: Option<SecretKey>,
}

impl ClientConfig {
    /// The defaults for `link`.
    pub fn new(link: LinkSpec) -> Self {
        Self {
            link,
            system_id: None,
            gcs_system_id: 255,
            gcs_component_id: 190,
            send_heartbeat: true,
            key: None,
            verify: None,
        }
    }
}

/// A handle on the client task (module docs). Dropping every handle stops the task.
#[derive(Clone)]
pub struct VehicleClient {
    requests: mpsc::Sender<Request>,
    state: watch::Receiver<LinkState>,
    config: Arc<ClientConfig>,
}

impl VehicleClient {
    /// Opens the link and starts the task (on the current tokio runtime).
    pub async fn connect(config: ClientConfig) -> Result<Self, ClientError> {
        let transport = Transport::open(&config.link).await.map_err(ClientError::Link)?;
        let (requests, requests_rx) = mpsc::channel(REQUEST_QUEUE);
        let (state_tx, state) = watch::channel(LinkState::default());
        let task_config = TaskConfig {
            want_system: config.system_id,
            encoder: Encoder::new(config.gcs_system_id, config.gcs_component_id),
            send_heartbeat: config.send_heartbeat,
            signer: Signer::new(config.key, GCS_LINK_ID),
            verify: config.verify,
        };
        tokio::spawn(task::run(transport, task_config, requests_rx, state_tx));
        Ok(Self { requests, state, config: Arc::new(config) })
    }

    /// The client's configuration.
    pub fn config(&self) -> &ClientConfig {
        &self.config
    }

    /// For a refusal: when the vehicle signs its frames and we send unsigned, the likely reason.
    pub fn signing_hint(&self) -> Option<&'static str> {
        (self.config.key.is_none() && self.state.borrow().signed_received > 0)
            .then_some("the vehicle has signing on and takes changes only signed: pass --key FILE")
    }

    /// The latest link state.
    pub fn link_state(&self) -> LinkState {
        self.state.borrow().clone()
    }

    /// A receiver of every new link state.
    pub fn watch_link(&self) -> watch::Receiver<LinkState> {
        self.state.clone()
    }

    /// Waits until a vehicle has sent a heartbeat, at most `timeout`.
    pub async fn wait_vehicle(&self, timeout: Duration) -> Result<Target, ClientError> {
        let mut state = self.state.clone();
        let found = tokio::time::timeout(timeout, async {
            loop {
                if let Some(t) = state.borrow_and_update().target {
                    return Ok(t);
                }
                if state.changed().await.is_err() {
                    return Err(ClientError::Closed(self.link_state().closed.unwrap_or_default()));
                }
            }
        })
        .await;
        match found {
            Ok(r) => r,
            Err(_) => Err(ClientError::NoVehicle { link: self.config.link.to_string(), waited: timeout }),
        }
    }

    /// The vehicle, once known.
    pub fn target(&self) -> Result<Target, ClientError> {
        self.state
            .borrow()
            .target
            .ok_or(ClientError::NoVehicle { link: self.config.link.to_string(), waited: Duration::ZERO })
    }

    /// Sends `message` as it is (the caller sets the target fields). False when it could not go
    /// out (see [`LinkState::unsent`]).
    pub async fn send(&self, message: MavMessage) -> Result<bool, ClientError> {
        let (done, sent) = oneshot::channel();
        self.requests.send(Request::Send(Box::new(message), done)).await.map_err(|_| self.closed())?;
        sent.await.map_err(|_| self.closed())
    }

    /// Subscribes to the vehicle's messages that pass `filter`, with a queue of `capacity`.
    pub async fn subscribe(&self, filter: Filter, capacity: usize) -> Result<Subscription, ClientError> {
        let (tx, rx) = mpsc::channel(capacity.max(1));
        let missed = Arc::new(AtomicU64::new(0));
        let s = Subscriber { filter, tx, missed: missed.clone() };
        self.requests.send(Request::Subscribe(s)).await.map_err(|_| self.closed())?;
        Ok(Subscription { rx, missed })
    }

    fn closed(&self) -> ClientError {
        ClientError::Closed(self.link_state().closed.unwrap_or_else(|| "the client task stopped".into()))
    }
}
