//! The SITL's transports: UDP (out to a ground station, or in from any), TCP (a listening server
//! or an outgoing client) and a pseudo-terminal that stands in for a USB serial port. Each is
//! non-blocking and polled by the real-time loop; each peer has its own MAVLink receiver, so bytes
//! of two peers never mix in one frame.
//!
//! Link strings follow MAVProxy and rust-mavlink: `udpout:HOST:PORT`, `udpin:HOST:PORT`,
//! `tcpin:HOST:PORT`, `tcpout:HOST:PORT`.

use cyb_protocol::framing::{Frame, Receiver};
use std::io::{ErrorKind, Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream, ToSocketAddrs, UdpSocket};
use std::sync::mpsc;

/// A parsed link string.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LinkSpec {
    /// Send to a ground station at this address (and hear its replies).
    UdpOut(String),
    /// Listen on this address; answer whoever speaks.
    UdpIn(String),
    /// Accept TCP clients on this address.
    TcpIn(String),
    /// Connect to a TCP server at this address.
    TcpOut(String),
}

impl LinkSpec {
    /// Parses `udpout:HOST:PORT` and friends; the error says what is allowed.
    pub fn parse(s: &str) -> Result<Self, String> {
        let (kind, addr) = s.split_once(':').ok_or_else(|| bad(s))?;
        if addr.rsplit_once(':').and_then(|(_, p)| p.parse::<u16>().ok()).is_none() {
            return Err(bad(s));
        }
        let addr = addr.to_string();
        match kind {
            "udpout" => Ok(LinkSpec::UdpOut(addr)),
            "udpin" => Ok(LinkSpec::UdpIn(addr)),
            "tcpin" => Ok(LinkSpec::TcpIn(addr)),
            "tcpout" => Ok(LinkSpec::TcpOut(addr)),
            _ => Err(bad(s)),
        }
    }
}

fn bad(s: &str) -> String {
    format!("link '{s}': expected udpout:HOST:PORT, udpin:HOST:PORT, tcpin:HOST:PORT or tcpout:HOST:PORT")
}

fn resolve(addr: &str) -> std::io::Result<SocketAddr> {
    addr.to_socket_addrs()?
        .next()
        .ok_or_else(|| std::io::Error::new(ErrorKind::NotFound, format!("{addr} does not resolve")))
}

/// A peer of a link: where to send, and its receiver.
struct Peer<T> {
    io: T,
    rx: Receiver,
}

/// Bytes a stream peer may have waiting to be written; past it, whole frames are dropped.
const TX_BUFFER_BYTES: usize = 256 * 1024;

/// The bytes a stream (TCP, pseudo-terminal) has not taken yet. A non-blocking write may take only
/// part of a frame; the rest waits here, so the peer never sees half a frame followed by the next.
#[derive(Default)]
struct TxBuffer {
    pending: Vec<u8>,
}

impl TxBuffer {
    /// Queues a whole frame, or refuses it whole when the buffer is full.
    fn queue(&mut self, frame: &[u8]) -> bool {
        if self.pending.len() + frame.len() > TX_BUFFER_BYTES {
            return false;
        }
        self.pending.extend_from_slice(frame);
        true
    }

    /// Writes what the stream takes now; `Err` when the stream is gone.
    fn flush(&mut self, w: &mut impl Write) -> std::io::Result<()> {
        while !self.pending.is_empty() {
            match w.write(&self.pending) {
                Ok(0) => return Err(ErrorKind::WriteZero.into()),
                Ok(n) => {
                    self.pending.drain(..n);
                }
                Err(e) if e.kind() == ErrorKind::WouldBlock => return Ok(()),
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => return Err(e),
            }
        }
        Ok(())
    }
}

/// A stream peer: its IO, its receiver and what it has not taken yet.
struct StreamPeer<T> {
    io: T,
    rx: Receiver,
    tx: TxBuffer,
}

impl<T: Write> StreamPeer<T> {
    fn new(io: T) -> Self {
        Self { io, rx: Receiver::new(), tx: TxBuffer::default() }
    }
    /// Queues and writes a frame; returns the bytes dropped, or `Err` when the stream is gone.
    fn send(&mut self, frame: &[u8]) -> std::io::Result<u64> {
        let dropped = if self.tx.queue(frame) { 0 } else { frame.len() as u64 };
        self.tx.flush(&mut self.io)?;
        Ok(dropped)
    }
}

/// Peers a UDP-in link answers: the most recent ones.
const MAX_UDP_PEERS: usize = 8;
/// TCP clients a TCP-in link serves.
const MAX_TCP_CLIENTS: usize = 8;

enum Transport {
    UdpOut {
        socket: UdpSocket,
        remote: SocketAddr,
        rx: Receiver,
    },
    UdpIn {
        socket: UdpSocket,
        peers: Vec<Peer<SocketAddr>>,
    },
    TcpIn {
        listener: TcpListener,
        clients: Vec<StreamPeer<TcpStream>>,
    },
    /// Connected, or waiting for the background connector (it never blocks the loop).
    TcpOut {
        peer: Option<StreamPeer<TcpStream>>,
        remote: SocketAddr,
        connecting: Option<mpsc::Receiver<TcpStream>>,
    },
    Pty {
        master: StreamPeer<std::fs::File>,
    },
}

/// Connects to `remote` on a thread of its own, retrying every second, and hands the stream over.
fn connect_in_background(remote: SocketAddr) -> mpsc::Receiver<TcpStream> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        loop {
            if let Ok(s) = TcpStream::connect_timeout(&remote, std::time::Duration::from_secs(1))
                && s.set_nonblocking(true).is_ok()
            {
                let _ = s.set_nodelay(true);
                let _ = tx.send(s);
                return;
            }
            std::thread::sleep(std::time::Duration::from_secs(1));
        }
    });
    rx
}

/// One open link.
pub struct Link {
    name: String,
    transport: Transport,
    /// Bytes that could not be written (a full socket or pseudo-terminal buffer).
    pub tx_dropped_bytes: u64,
}

impl Link {
    /// Opens `spec`.
    pub fn open(spec: &LinkSpec) -> Result<Self, String> {
        let fail = |e: std::io::Error| format!("{spec:?}: {e}");
        let transport = match spec {
            LinkSpec::UdpOut(a) => {
                let remote = resolve(a).map_err(fail)?;
                let any = if remote.is_ipv4() { "0.0.0.0:0" } else { "[::]:0" };
                let socket = UdpSocket::bind(any).map_err(fail)?;
                socket.set_nonblocking(true).map_err(fail)?;
                Transport::UdpOut { socket, remote, rx: Receiver::new() }
            }
            LinkSpec::UdpIn(a) => {
                let socket = UdpSocket::bind(resolve(a).map_err(fail)?).map_err(fail)?;
                socket.set_nonblocking(true).map_err(fail)?;
                Transport::UdpIn { socket, peers: Vec::new() }
            }
            LinkSpec::TcpIn(a) => {
                let listener = TcpListener::bind(resolve(a).map_err(fail)?).map_err(fail)?;
                listener.set_nonblocking(true).map_err(fail)?;
                Transport::TcpIn { listener, clients: Vec::new() }
            }
            LinkSpec::TcpOut(a) => {
                let remote = resolve(a).map_err(fail)?;
                Transport::TcpOut { peer: None, remote, connecting: Some(connect_in_background(remote)) }
            }
        };
        Ok(Self { name: describe(spec), transport, tx_dropped_bytes: 0 })
    }

    /// A pseudo-terminal pair; returns the link on the master side and the path of the slave, the
    /// "serial port" a ground station opens.
    pub fn open_pty() -> Result<(Self, String), String> {
        use nix::fcntl::{FcntlArg, OFlag, fcntl};
        let pty = nix::pty::openpty(None, None).map_err(|e| format!("openpty: {e}"))?;
        let path = nix::unistd::ttyname(&pty.slave).map_err(|e| format!("ttyname: {e}"))?;
        // Raw mode on the slave: no echo, no line discipline, 8-bit clean.
        let mut t = nix::sys::termios::tcgetattr(&pty.slave).map_err(|e| format!("tcgetattr: {e}"))?;
        nix::sys::termios::cfmakeraw(&mut t);
        nix::sys::termios::tcsetattr(&pty.slave, nix::sys::termios::SetArg::TCSANOW, &t)
            .map_err(|e| format!("tcsetattr: {e}"))?;
        fcntl(&pty.master, FcntlArg::F_SETFL(OFlag::O_NONBLOCK)).map_err(|e| format!("fcntl: {e}"))?;
        // The slave stays open in this process too, so the master never reads EOF (EIO) while no
        // ground station has the port open.
        std::mem::forget(pty.slave);
        let path = path.to_string_lossy().into_owned();
        let master = StreamPeer::new(std::fs::File::from(pty.master));
        Ok((
            Self {
                name: format!("serial {path}"),
                transport: Transport::Pty { master },
                tx_dropped_bytes: 0,
            },
            path,
        ))
    }

    /// What the link is, for messages.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// True for the pseudo-terminal, the SITL's stand-in for the board's USB serial port: the one
    /// link on which a SETUP_SIGNING may provision a key without being signed (docs/signing.md).
    pub fn is_trusted(&self) -> bool {
        matches!(self.transport, Transport::Pty { .. })
    }

    /// Reads everything waiting and hands each complete frame (message and bytes) to `on_message`.
    pub fn receive(&mut self, mut on_message: impl FnMut(Frame)) {
        let mut buf = [0u8; 2048];
        match &mut self.transport {
            Transport::UdpOut { socket, rx, .. } => {
                while let Ok((n, _)) = socket.recv_from(&mut buf) {
                    rx.feed_frames(&buf[..n], &mut on_message);
                }
            }
            Transport::UdpIn { socket, peers } => {
                while let Ok((n, from)) = socket.recv_from(&mut buf) {
                    let i = match peers.iter().position(|p| p.io == from) {
                        Some(i) => i,
                        None => {
                            if peers.len() == MAX_UDP_PEERS {
                                peers.remove(0);
                            }
                            peers.push(Peer { io: from, rx: Receiver::new() });
                            peers.len() - 1
                        }
                    };
                    peers[i].rx.feed_frames(&buf[..n], &mut on_message);
                }
            }
            Transport::TcpIn { listener, clients } => {
                while let Ok((stream, _)) = listener.accept() {
                    if clients.len() < MAX_TCP_CLIENTS && stream.set_nonblocking(true).is_ok() {
                        let _ = stream.set_nodelay(true);
                        clients.push(StreamPeer::new(stream));
                    }
                }
                clients.retain_mut(|c| read_stream(&mut c.io, &mut buf, &mut c.rx, &mut on_message));
            }
            Transport::TcpOut { peer, remote, connecting } => {
                if let Some(rx) = connecting
                    && let Ok(stream) = rx.try_recv()
                {
                    *peer = Some(StreamPeer::new(stream));
                    *connecting = None;
                }
                if let Some(p) = peer
                    && !read_stream(&mut p.io, &mut buf, &mut p.rx, &mut on_message)
                {
                    // The server went away: connect again, in the background.
                    *peer = None;
                    *connecting = Some(connect_in_background(*remote));
                }
            }
            Transport::Pty { master } => loop {
                match master.io.read(&mut buf) {
                    Ok(n) if n > 0 => master.rx.feed_frames(&buf[..n], &mut on_message),
                    _ => break,
                }
            },
        }
    }

    /// Sends one encoded frame to every peer of the link. A stream peer gets whole frames only:
    /// what it cannot take now waits in its buffer, and a frame that does not fit is dropped whole
    /// and counted in `tx_dropped_bytes`.
    pub fn send(&mut self, frame: &[u8]) {
        let mut dropped = 0u64;
        match &mut self.transport {
            Transport::UdpOut { socket, remote, .. } => {
                if socket.send_to(frame, *remote).is_err() {
                    dropped += frame.len() as u64;
                }
            }
            Transport::UdpIn { socket, peers } => {
                for p in peers.iter() {
                    if socket.send_to(frame, p.io).is_err() {
                        dropped += frame.len() as u64;
                    }
                }
            }
            Transport::TcpIn { clients, .. } => {
                clients.retain_mut(|c| match c.send(frame) {
                    Ok(d) => {
                        dropped += d;
                        true
                    }
                    Err(_) => false,
                });
            }
            Transport::TcpOut { peer, remote, connecting } => {
                if let Some(p) = peer {
                    match p.send(frame) {
                        Ok(d) => dropped += d,
                        Err(_) => {
                            *peer = None;
                            *connecting = Some(connect_in_background(*remote));
                        }
                    }
                }
            }
            // A pseudo-terminal nobody reads fills up; its frames are dropped whole, not half.
            Transport::Pty { master } => dropped += master.send(frame).unwrap_or(frame.len() as u64),
        }
        self.tx_dropped_bytes += dropped;
    }
}

/// Reads what a stream has; `false` when it closed.
fn read_stream(
    s: &mut TcpStream,
    buf: &mut [u8],
    rx: &mut Receiver,
    on_message: &mut impl FnMut(Frame),
) -> bool {
    loop {
        match s.read(buf) {
            Ok(0) => return false,
            Ok(n) => rx.feed_frames(&buf[..n], &mut *on_message),
            Err(e) if e.kind() == ErrorKind::WouldBlock => return true,
            Err(e) if e.kind() == ErrorKind::Interrupted => continue,
            Err(_) => return false,
        }
    }
}

fn describe(spec: &LinkSpec) -> String {
    match spec {
        LinkSpec::UdpOut(a) => format!("udpout:{a}"),
        LinkSpec::UdpIn(a) => format!("udpin:{a}"),
        LinkSpec::TcpIn(a) => format!("tcpin:{a}"),
        LinkSpec::TcpOut(a) => format!("tcpout:{a}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A writer that takes at most `room` bytes per call, then blocks.
    struct Trickle {
        got: Vec<u8>,
        room: usize,
    }

    impl Write for Trickle {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            if self.room == 0 {
                return Err(ErrorKind::WouldBlock.into());
            }
            let n = buf.len().min(self.room);
            self.got.extend_from_slice(&buf[..n]);
            self.room -= n;
            Ok(n)
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn a_stream_that_takes_part_of_a_frame_gets_the_rest_later_in_order() {
        let mut peer = StreamPeer::new(Trickle { got: Vec::new(), room: 5 });
        assert_eq!(peer.send(b"frame-one;").unwrap(), 0);
        assert_eq!(peer.send(b"frame-two;").unwrap(), 0);
        assert_eq!(peer.io.got, b"frame");
        peer.io.room = 100;
        peer.send(b"three;").unwrap();
        assert_eq!(peer.io.got, b"frame-one;frame-two;three;");
        // A frame that does not fit the buffer is dropped whole.
        peer.io.room = 0;
        let big = vec![b'x'; TX_BUFFER_BYTES];
        assert_eq!(peer.send(b"a;").unwrap(), 0);
        assert_eq!(peer.send(&big).unwrap(), TX_BUFFER_BYTES as u64);
        peer.io.room = usize::MAX;
        peer.send(b"b;").unwrap();
        assert!(peer.io.got.ends_with(b"three;a;b;"));
    }

    #[test]
    fn link_strings_parse_and_bad_ones_say_what_is_allowed() {
        assert_eq!(LinkSpec::parse("udpout:127.0.0.1:14550"), Ok(LinkSpec::UdpOut("127.0.0.1:14550".into())));
        assert_eq!(LinkSpec::parse("tcpin:0.0.0.0:5760"), Ok(LinkSpec::TcpIn("0.0.0.0:5760".into())));
        let e = LinkSpec::parse("udp:1.2.3.4").unwrap_err();
        assert!(e.contains("udpout:HOST:PORT"), "{e}");
        assert!(LinkSpec::parse("udpout:localhost:99999").is_err());
    }
}
