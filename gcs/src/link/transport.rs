//! The byte transports of the link strings, on tokio.
//!
//! - UDP in: bound to the given address; frames go to every peer heard (up to [`MAX_UDP_PEERS`],
//!   the oldest forgotten first), so several vehicles on one port all hear a broadcast; nothing is
//!   sent before a peer has spoken.
//! - UDP out: bound to an ephemeral port, sending to the given address.
//! - TCP out and in: one stream (`tcpin` accepts one client, waiting for it).
//! - Serial: the `serialport` crate's blocking port, moved onto two threads that talk to the task
//!   through bounded channels (a serial device has no async driver that works without libudev).

use super::LinkSpec;
use std::io::{self, Read, Write};
use std::net::SocketAddr;
use std::time::Duration;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::{TcpListener, TcpStream, UdpSocket};
use tokio::sync::mpsc;

/// Peers a `udpin` link sends to.
pub const MAX_UDP_PEERS: usize = 8;
/// Frames a serial writer thread may have queued; a full queue refuses the frame.
const SERIAL_TX_QUEUE: usize = 256;
/// Read chunks the serial reader thread may have queued before it blocks.
const SERIAL_RX_QUEUE: usize = 256;

/// One open link (module docs).
pub enum Transport {
    /// A UDP socket and where frames go (none until a `udpin` peer spoke).
    Udp {
        /// The socket.
        socket: UdpSocket,
        /// Where frames go, oldest first.
        peers: Vec<SocketAddr>,
        /// Whether `peers` grows with whoever sends (`udpin`) or is fixed (`udpout`).
        learn_peers: bool,
    },
    /// A TCP stream.
    Tcp(TcpStream),
    /// A serial port's threads.
    Serial {
        /// Bytes read.
        rx: mpsc::Receiver<io::Result<Vec<u8>>>,
        /// Frames to write.
        tx: mpsc::Sender<Vec<u8>>,
    },
}

impl Transport {
    /// Opens `spec`; the error names the link and says what failed.
    pub async fn open(spec: &LinkSpec) -> Result<Self, String> {
        let fail = |e: io::Error| format!("link '{spec}': {e}");
        match spec {
            LinkSpec::UdpIn(addr) => {
                let socket = UdpSocket::bind(addr).await.map_err(fail)?;
                Ok(Transport::Udp { socket, peers: Vec::new(), learn_peers: true })
            }
            LinkSpec::UdpOut(addr) => {
                let to = tokio::net::lookup_host(addr.as_str())
                    .await
                    .map_err(fail)?
                    .next()
                    .ok_or_else(|| format!("link '{spec}': {addr} does not resolve"))?;
                let any: SocketAddr =
                    if to.is_ipv4() { "0.0.0.0:0".parse().unwrap() } else { "[::]:0".parse().unwrap() }; // literals
                let socket = UdpSocket::bind(any).await.map_err(fail)?;
                Ok(Transport::Udp { socket, peers: vec![to], learn_peers: false })
            }
            LinkSpec::TcpOut(addr) => {
                let stream = TcpStream::connect(addr.as_str()).await.map_err(fail)?;
                stream.set_nodelay(true).map_err(fail)?;
                Ok(Transport::Tcp(stream))
            }
            LinkSpec::TcpIn(addr) => {
                let listener = TcpListener::bind(addr.as_str()).await.map_err(fail)?;
                let (stream, _) = listener.accept().await.map_err(fail)?;
                stream.set_nodelay(true).map_err(fail)?;
                Ok(Transport::Tcp(stream))
            }
            LinkSpec::Serial { path, baud } => {
                open_serial(path, *baud).map_err(|e| format!("link '{spec}': {e}"))
            }
        }
    }

    /// Waits for bytes; `Ok(0)` on a stream means the peer closed it (on UDP, an empty datagram).
    pub async fn recv(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        match self {
            Transport::Udp { socket, peers, learn_peers } => {
                let (n, from) = socket.recv_from(buf).await?;
                if *learn_peers && !peers.contains(&from) {
                    if peers.len() == MAX_UDP_PEERS {
                        peers.remove(0);
                    }
                    peers.push(from);
                }
                Ok(n)
            }
            Transport::Tcp(stream) => stream.read(buf).await,
            Transport::Serial { rx, .. } => match rx.recv().await {
                Some(Ok(bytes)) => {
                    let n = bytes.len().min(buf.len());
                    buf[..n].copy_from_slice(&bytes[..n]);
                    Ok(n)
                }
                Some(Err(e)) => Err(e),
                None => Ok(0),
            },
        }
    }

    /// Sends one frame. `Ok(false)`: nowhere to send yet (a `udpin` link nobody spoke on) or a
    /// full serial queue; the frame was not sent.
    pub async fn send(&mut self, frame: &[u8]) -> io::Result<bool> {
        match self {
            Transport::Udp { socket, peers, .. } => {
                for to in peers.iter() {
                    socket.send_to(frame, *to).await?;
                }
                Ok(!peers.is_empty())
            }
            Transport::Tcp(stream) => stream.write_all(frame).await.map(|_| true),
            Transport::Serial { tx, .. } => match tx.try_send(frame.to_vec()) {
                Ok(()) => Ok(true),
                Err(mpsc::error::TrySendError::Full(_)) => Ok(false),
                Err(mpsc::error::TrySendError::Closed(_)) => {
                    Err(io::Error::new(io::ErrorKind::BrokenPipe, "serial writer stopped"))
                }
            },
        }
    }

    /// Whether a read of zero bytes means the peer is gone (streams) rather than an empty
    /// datagram.
    pub fn is_stream(&self) -> bool {
        !matches!(self, Transport::Udp { .. })
    }
}

fn open_serial(path: &str, baud: u32) -> io::Result<Transport> {
    let port =
        serialport::new(path, baud).timeout(Duration::from_millis(50)).open().map_err(io::Error::from)?;
    // What the device sent before we opened it is old news (a state that has since changed).
    port.clear(serialport::ClearBuffer::Input).map_err(io::Error::from)?;
    let mut reader = port.try_clone().map_err(io::Error::from)?;
    let mut writer = port;
    let (rx_tx, rx) = mpsc::channel(SERIAL_RX_QUEUE);
    let (tx, mut tx_rx) = mpsc::channel::<Vec<u8>>(SERIAL_TX_QUEUE);
    std::thread::spawn(move || {
        let mut buf = [0u8; 1024];
        loop {
            match reader.read(&mut buf) {
                Ok(0) => {}
                Ok(n) => {
                    if rx_tx.blocking_send(Ok(buf[..n].to_vec())).is_err() {
                        return;
                    }
                }
                Err(e) if e.kind() == io::ErrorKind::TimedOut || e.kind() == io::ErrorKind::Interrupted => {
                    if rx_tx.is_closed() {
                        return;
                    }
                }
                Err(e) => {
                    let _ = rx_tx.blocking_send(Err(e));
                    return;
                }
            }
        }
    });
    std::thread::spawn(move || {
        while let Some(frame) = tx_rx.blocking_recv() {
            if writer.write_all(&frame).and_then(|()| writer.flush()).is_err() {
                return;
            }
        }
    });
    Ok(Transport::Serial { rx, tx })
}
