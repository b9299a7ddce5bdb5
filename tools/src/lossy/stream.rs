//! The byte-stream (serial-like) proxy: TCP from the ground station to the vehicle's `tcpin:`.
//!
//! ```text
//! GCS (tcpout:) ──► listen ══[gcs→vehicle: chunks dropped, duplicated, reordered, delayed, bits flipped]══► vehicle (tcpin:)
//!               ◄── listen ◄═[vehicle→gcs: the same, own RNG streams]═════════════════════════════════════
//! ```
//!
//! The proxy listens for the ground station; for each client it accepts it opens one connection
//! to the vehicle and moves bytes both ways until either side closes, then accepts the next client
//! (one at a time; later clients wait in the backlog). The two [`Link`]s, their RNG streams and
//! counters live as long as the proxy, across connections; copies still queued when a connection
//! closes count as undeliverable.
//!
//! Unlike datagrams, a stream has no boundaries of its own: each `read` returns whatever bytes
//! arrived, cut into chunks of at most `max_chunk_bytes` (`--max-chunk-bytes`; 0 keeps each
//! read whole), and every chunk is one unit of the model in [`super`]: dropped, duplicated, held
//! back or delayed whole, so frames that span chunks are cut, doubled or interleaved, as a
//! serial line with a lossy radio does. With `--max-chunk-bytes 1` every byte is its own unit.
//! Bit flips are per byte and reproducible by byte offset ([`super::bit_flip`]); which bytes
//! share a chunk depends on timing, so chunk decisions are reproducible for a given sequence of
//! chunks, not of bytes.

use super::config::ImpairmentConfig;
use super::direction::Direction;
use super::impairment::Impairment;
use super::link::Link;
use super::pump::{POLL_INTERVAL, ProxyError, RunningProxy, sent};
use std::io::{ErrorKind, Read, Write};
use std::net::{Shutdown, SocketAddr, TcpListener, TcpStream};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread;
use std::time::{Duration, Instant};

/// How long connecting to the vehicle may take before the client is turned away.
pub const CONNECT_TIMEOUT: Duration = Duration::from_secs(2);

/// Longest a write to a peer may block (a stalled peer must not hold the link forever).
pub const WRITE_TIMEOUT: Duration = Duration::from_secs(1);

/// Bytes read at once.
const READ_BYTES: usize = 4096;

/// Where the stream proxy listens and connects, and how it impairs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StreamProxyConfig {
    /// Where the ground station connects (port 0: any free port).
    pub listen: SocketAddr,
    /// The vehicle's TCP server (`cyb-sitl run --link tcpin:ADDR`).
    pub vehicle: SocketAddr,
    /// Largest chunk (the unit of drop, duplicate and reorder) [bytes]; 0: each read whole.
    pub max_chunk_bytes: usize,
    /// Impairment of each direction.
    pub impairment: ImpairmentConfig,
    /// Seed of both directions' RNG streams.
    pub seed: u64,
}

/// A bound stream proxy, not yet accepting.
#[derive(Debug)]
pub struct StreamProxy {
    listener: TcpListener,
    config: StreamProxyConfig,
    links: [Arc<Link>; 2],
}

impl StreamProxy {
    /// Checks the settings and binds the listening socket.
    pub fn bind(config: &StreamProxyConfig) -> Result<Self, ProxyError> {
        let [to_gcs, to_vehicle] =
            Direction::BOTH.map(|d| Impairment::new(&config.impairment, config.seed, d));
        let links = [Arc::new(Link::new(to_gcs?)), Arc::new(Link::new(to_vehicle?))];
        let listener = TcpListener::bind(config.listen)
            .map_err(|source| ProxyError::Io { action: format!("listening on {}", config.listen), source })?;
        listener
            .set_nonblocking(true)
            .map_err(|source| ProxyError::Io { action: "making the listener non-blocking".into(), source })?;
        Ok(StreamProxy { listener, config: *config, links })
    }

    /// The address the ground station connects to.
    pub fn listen_addr(&self) -> Result<SocketAddr, ProxyError> {
        self.listener
            .local_addr()
            .map_err(|source| ProxyError::Io { action: "reading the listening address".into(), source })
    }

    /// Starts accepting; the proxy runs until [`RunningProxy::stop`] or drop.
    pub fn start(self) -> Result<RunningProxy, ProxyError> {
        let epoch = Instant::now();
        let mut running = RunningProxy::new(self.links.clone());
        running.spawn("stream-accept", move |stop| self.accept_loop(epoch, stop))?;
        Ok(running)
    }

    fn accept_loop(&self, epoch: Instant, stop: &AtomicBool) {
        while !stop.load(Ordering::Acquire) {
            match self.listener.accept() {
                Ok((gcs, from)) => match TcpStream::connect_timeout(&self.config.vehicle, CONNECT_TIMEOUT) {
                    Ok(vehicle) => {
                        eprintln!(
                            "cyb-lossy-proxy: ground station {from} <-> vehicle {}",
                            self.config.vehicle
                        );
                        self.serve(gcs, vehicle, epoch, stop);
                    }
                    Err(e) => eprintln!(
                        "cyb-lossy-proxy: ground station {from} turned away: cannot reach the vehicle at {}: {e}",
                        self.config.vehicle
                    ),
                },
                Err(e) if e.kind() == ErrorKind::WouldBlock || e.kind() == ErrorKind::Interrupted => {
                    thread::sleep(POLL_INTERVAL.min(Duration::from_millis(10)));
                }
                Err(_) => thread::sleep(POLL_INTERVAL),
            }
        }
    }

    /// Moves bytes between `gcs` and `vehicle` until either closes or `stop`.
    fn serve(&self, gcs: TcpStream, vehicle: TcpStream, epoch: Instant, stop: &AtomicBool) {
        let closed = AtomicBool::new(false);
        let [to_gcs, to_vehicle] = &self.links;
        let max_chunk = self.config.max_chunk_bytes;
        let streams = [&gcs, &vehicle];
        for s in streams {
            // Failing to set these only makes a stop or a stalled peer slower to notice.
            let _ = s.set_nonblocking(false);
            let _ = s.set_nodelay(true);
            let _ = s.set_read_timeout(Some(POLL_INTERVAL));
            let _ = s.set_write_timeout(Some(WRITE_TIMEOUT));
        }
        thread::scope(|scope| {
            let (closed, gcs, vehicle) = (&closed, &gcs, &vehicle);
            scope.spawn(move || read_into(vehicle, to_gcs, max_chunk, epoch, stop, closed));
            scope.spawn(move || read_into(gcs, to_vehicle, max_chunk, epoch, stop, closed));
            scope.spawn(move || to_gcs.run_delivery(epoch, closed, |d| deliver(gcs, d, closed)));
            scope.spawn(move || to_vehicle.run_delivery(epoch, closed, |d| deliver(vehicle, d, closed)));
            while !closed.load(Ordering::Acquire) {
                thread::sleep(POLL_INTERVAL.min(Duration::from_millis(10)));
            }
            for link in &self.links {
                link.wake();
            }
        });
        for s in streams {
            let _ = s.shutdown(Shutdown::Both);
        }
        for link in &self.links {
            link.discard_pending();
        }
    }
}

/// Writes one chunk to `peer`; a failed write closes the connection.
fn deliver(mut peer: &TcpStream, chunk: &[u8], closed: &AtomicBool) -> bool {
    let ok = sent(|| peer.write_all(chunk).map(|()| chunk.len()));
    if !ok {
        closed.store(true, Ordering::Release);
    }
    ok
}

/// Feeds what `from` sends into `link`, in chunks of at most `max_chunk` bytes (0: whole reads),
/// until it closes, `stop`, or `closed`; then marks the connection closed.
fn read_into(
    mut from: &TcpStream,
    link: &Link,
    max_chunk: usize,
    epoch: Instant,
    stop: &AtomicBool,
    closed: &AtomicBool,
) {
    let mut buffer = vec![0_u8; READ_BYTES];
    while !stop.load(Ordering::Acquire) && !closed.load(Ordering::Acquire) {
        match from.read(&mut buffer) {
            Ok(0) => break,
            Ok(n) => {
                let received_at = epoch.elapsed();
                let chunk = if max_chunk == 0 { n } else { max_chunk };
                for piece in buffer[..n].chunks(chunk) {
                    link.accept(piece, received_at);
                }
            }
            Err(e)
                if matches!(
                    e.kind(),
                    ErrorKind::WouldBlock | ErrorKind::TimedOut | ErrorKind::Interrupted
                ) => {}
            Err(_) => break,
        }
    }
    closed.store(true, Ordering::Release);
}
