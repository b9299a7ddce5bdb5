//! The sockets and threads of the proxy.
//!
//! Two UDP sockets: the vehicle side, which learns the vehicle's address from the datagrams it
//! receives (and follows it when it changes), and the GCS side, connected to the ground station so
//! that only its replies are accepted. Four threads move the datagrams:
//!
//! | thread | reads | feeds | sends through |
//! |---|---|---|---|
//! | `vehicle-rx` | vehicle side | vehicle→gcs link | |
//! | `gcs-tx` | | vehicle→gcs link | GCS side, to the ground station |
//! | `gcs-rx` | GCS side | gcs→vehicle link | |
//! | `vehicle-tx` | | gcs→vehicle link | vehicle side, to the learned vehicle address |
//!
//! Receive threads block in `recv` with a [`POLL_INTERVAL`] read timeout so they notice a stop;
//! delivery threads wait as [`Link::run_delivery`] describes.

use super::config::{ConfigError, ImpairmentConfig};
use super::counters::DirectionCounters;
use super::direction::Direction;
use super::impairment::Impairment;
use super::link::Link;
use std::fmt;
use std::io::{self, ErrorKind};
use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::thread::{self, JoinHandle};
use std::time::{Duration, Instant};

/// Read timeout of the receive threads: the longest they take to notice a stop request.
pub const POLL_INTERVAL: Duration = Duration::from_millis(50);

/// Receive buffer size: the largest UDP payload over IPv4 fits (65 507 bytes).
pub const MAX_DATAGRAM_BYTES: usize = 65_536;

/// Pause after an unexpected receive error, so a persistent one cannot spin the thread.
const ERROR_BACKOFF: Duration = Duration::from_millis(10);

/// Where the proxy binds and sends, and how it impairs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProxyConfig {
    /// Address of the vehicle-side socket (port 0: any free port).
    pub vehicle_side: SocketAddr,
    /// Address of the GCS-side socket (port 0: any free port).
    pub gcs_side_bind: SocketAddr,
    /// The ground station's listening address.
    pub gcs: SocketAddr,
    /// Impairment of each direction.
    pub impairment: ImpairmentConfig,
    /// Seed of both directions' RNG streams.
    pub seed: u64,
}

/// The addresses of a bound proxy.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ProxyAddrs {
    /// The bound vehicle-side socket (what the vehicle's `udpout:` link targets).
    pub vehicle_side: SocketAddr,
    /// The bound GCS-side socket (the source the ground station sees).
    pub gcs_side: SocketAddr,
    /// The ground station.
    pub gcs: SocketAddr,
}

/// Why the proxy could not start.
#[derive(Debug)]
pub enum ProxyError {
    /// An impairment setting is out of range.
    Config(ConfigError),
    /// A socket or thread operation failed; `action` says which.
    Io {
        /// What was being done, e.g. `binding the vehicle side to 127.0.0.1:0`.
        action: String,
        /// The error.
        source: io::Error,
    },
}

impl fmt::Display for ProxyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ProxyError::Config(e) => e.fmt(f),
            ProxyError::Io { action, source } => write!(f, "{action}: {source}"),
        }
    }
}

impl std::error::Error for ProxyError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ProxyError::Config(e) => Some(e),
            ProxyError::Io { source, .. } => Some(source),
        }
    }
}

impl From<ConfigError> for ProxyError {
    fn from(e: ConfigError) -> Self {
        ProxyError::Config(e)
    }
}

/// Attaches `action` to an I/O error.
fn io_context<T>(result: io::Result<T>, action: impl FnOnce() -> String) -> Result<T, ProxyError> {
    result.map_err(|source| ProxyError::Io { action: action(), source })
}

/// A bound proxy, not yet moving datagrams.
#[derive(Debug)]
pub struct Proxy {
    vehicle_side: Arc<UdpSocket>,
    gcs_side: Arc<UdpSocket>,
    addrs: ProxyAddrs,
    links: [Arc<Link>; 2],
}

impl Proxy {
    /// Checks the settings and binds both sockets.
    pub fn bind(config: &ProxyConfig) -> Result<Self, ProxyError> {
        let links = Direction::BOTH.map(|d| Impairment::new(&config.impairment, config.seed, d));
        let [to_gcs, to_vehicle] = links;
        let links = [Arc::new(Link::new(to_gcs?)), Arc::new(Link::new(to_vehicle?))];
        let vehicle_side = io_context(UdpSocket::bind(config.vehicle_side), || {
            format!("binding the vehicle side to {}", config.vehicle_side)
        })?;
        let gcs_side = io_context(UdpSocket::bind(config.gcs_side_bind), || {
            format!("binding the GCS side to {}", config.gcs_side_bind)
        })?;
        io_context(gcs_side.connect(config.gcs), || format!("connecting the GCS side to {}", config.gcs))?;
        for socket in [&vehicle_side, &gcs_side] {
            io_context(socket.set_read_timeout(Some(POLL_INTERVAL)), || "setting a read timeout".into())?;
        }
        let addrs = ProxyAddrs {
            vehicle_side: io_context(vehicle_side.local_addr(), || {
                "reading the vehicle-side address".into()
            })?,
            gcs_side: io_context(gcs_side.local_addr(), || "reading the GCS-side address".into())?,
            gcs: config.gcs,
        };
        Ok(Proxy { vehicle_side: Arc::new(vehicle_side), gcs_side: Arc::new(gcs_side), addrs, links })
    }

    /// The bound addresses.
    pub fn addrs(&self) -> ProxyAddrs {
        self.addrs
    }

    /// Starts the four threads; the proxy runs until [`RunningProxy::stop`] or drop.
    pub fn start(self) -> Result<RunningProxy, ProxyError> {
        let epoch = Instant::now();
        let vehicle: Arc<Mutex<Option<SocketAddr>>> = Arc::new(Mutex::new(None));
        let mut running = RunningProxy::new(self.links.clone());
        let [to_gcs, to_vehicle] = self.links;

        let (socket, link, vehicle_rx) =
            (Arc::clone(&self.vehicle_side), Arc::clone(&to_gcs), Arc::clone(&vehicle));
        running.spawn("vehicle-rx", move |stop| {
            receive(&socket, &link, epoch, stop, |from| learn_vehicle(&vehicle_rx, from));
        })?;

        let (socket, link) = (Arc::clone(&self.gcs_side), to_gcs);
        running.spawn("gcs-tx", move |stop| link.run_delivery(epoch, stop, |d| sent(|| socket.send(d))))?;

        let (socket, link) = (Arc::clone(&self.gcs_side), Arc::clone(&to_vehicle));
        running.spawn("gcs-rx", move |stop| receive(&socket, &link, epoch, stop, |_| {}))?;

        let (socket, link) = (self.vehicle_side, to_vehicle);
        running.spawn("vehicle-tx", move |stop| {
            link.run_delivery(epoch, stop, |d| {
                let to = *vehicle.lock().unwrap_or_else(PoisonError::into_inner);
                to.is_some_and(|to| sent(|| socket.send_to(d, to)))
            });
        })?;
        Ok(running)
    }
}

/// Records the vehicle's address, announcing it on stderr when it is new or changed.
fn learn_vehicle(vehicle: &Mutex<Option<SocketAddr>>, from: SocketAddr) {
    let mut known = vehicle.lock().unwrap_or_else(PoisonError::into_inner);
    if *known != Some(from) {
        *known = Some(from);
        eprintln!("cyb-lossy-proxy: vehicle at {from}");
    }
}

/// Whether `send` handed the datagram to the kernel, retrying it if a signal interrupted it.
pub(super) fn sent(mut send: impl FnMut() -> io::Result<usize>) -> bool {
    loop {
        match send() {
            Err(e) if e.kind() == ErrorKind::Interrupted => continue,
            result => return result.is_ok(),
        }
    }
}

/// Feeds every datagram `socket` receives into `link` until `stop`, telling `on_source` where it
/// came from first.
fn receive(
    socket: &UdpSocket,
    link: &Link,
    epoch: Instant,
    stop: &AtomicBool,
    mut on_source: impl FnMut(SocketAddr),
) {
    let mut buffer = vec![0_u8; MAX_DATAGRAM_BYTES];
    while !stop.load(Ordering::Acquire) {
        match socket.recv_from(&mut buffer) {
            Ok((len, from)) => {
                let received_at = epoch.elapsed();
                on_source(from);
                link.accept(&buffer[..len], received_at);
            }
            // Timeouts, interrupted calls, and ICMP "port unreachable" from an earlier send to a
            // peer that is not listening (yet): none of them stops the proxy.
            Err(e) if is_transient(e.kind()) => {}
            Err(_) => thread::sleep(ERROR_BACKOFF),
        }
    }
}

fn is_transient(kind: ErrorKind) -> bool {
    matches!(
        kind,
        ErrorKind::WouldBlock
            | ErrorKind::TimedOut
            | ErrorKind::Interrupted
            | ErrorKind::ConnectionRefused
            | ErrorKind::ConnectionReset
    )
}

/// A proxy moving datagrams. Dropping it stops it too.
#[derive(Debug)]
pub struct RunningProxy {
    stop: Arc<AtomicBool>,
    links: [Arc<Link>; 2],
    threads: Vec<JoinHandle<()>>,
}

impl RunningProxy {
    /// A proxy with no threads yet over `links`, in [`Direction::BOTH`] order.
    pub(super) fn new(links: [Arc<Link>; 2]) -> Self {
        RunningProxy { stop: Arc::new(AtomicBool::new(false)), links, threads: Vec::new() }
    }

    /// The counters of both directions so far, in [`Direction::BOTH`] order.
    pub fn counters(&self) -> [DirectionCounters; 2] {
        [self.links[0].snapshot(), self.links[1].snapshot()]
    }

    /// Stops all threads (copies not yet due stay undelivered) and returns the final counters.
    pub fn stop(mut self) -> [DirectionCounters; 2] {
        self.shut_down();
        self.counters()
    }

    /// Starts a thread named `name` running `body` with the stop flag.
    pub(super) fn spawn(
        &mut self,
        name: &str,
        body: impl FnOnce(&AtomicBool) + Send + 'static,
    ) -> Result<(), ProxyError> {
        let stop = Arc::clone(&self.stop);
        let handle = thread::Builder::new().name(name.to_string()).spawn(move || body(&stop));
        self.threads.push(io_context(handle, || format!("starting the {name} thread"))?);
        Ok(())
    }

    fn shut_down(&mut self) {
        self.stop.store(true, Ordering::Release);
        for link in &self.links {
            link.wake();
        }
        for thread in self.threads.drain(..) {
            // A panicked thread has nothing left to clean up; its counters stay readable.
            let _ = thread.join();
        }
    }
}

impl Drop for RunningProxy {
    fn drop(&mut self) {
        self.shut_down();
    }
}
