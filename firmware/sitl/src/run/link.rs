//! The SITL's transports: UDP (out to a ground station, or in from any), TCP (a listening server
//! or an outgoing client) and a pseudo-terminal that stands in for a USB serial port. Each is
//! non-blocking and polled by the real-time loop; each peer has its own MAVLink receiver, so bytes
//! of two peers never mix in one frame.
//!
//! Link strings follow MAVProxy and rust-mavlink: `udpout:HOST:PORT`, `udpin:HOST:PORT`,
//! `tcpin:HOST:PORT`, `tcpout:HOST:PORT`.

use cyb_protocol::framing::Receiver;
use cyb_protocol::{MavHeader, MavMessage};
use std::io::{ErrorKind, Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream, ToSocketAddrs, UdpSocket};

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

/// Peers a UDP-in link answers: the most recent ones.
const MAX_UDP_PEERS: usize = 8;
/// TCP clients a TCP-in link serves.
const MAX_TCP_CLIENTS: usize = 8;

enum Transport {
    UdpOut { socket: UdpSocket, remote: SocketAddr, rx: Receiver },
    UdpIn { socket: UdpSocket, peers: Vec<Peer<SocketAddr>> },
    TcpIn { listener: TcpListener, clients: Vec<Peer<TcpStream>> },
    TcpOut { stream: Option<TcpStream>, remote: SocketAddr, rx: Receiver },
    Pty { master: std::fs::File, rx: Receiver },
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
                Transport::TcpOut { stream: None, remote: resolve(a).map_err(fail)?, rx: Receiver::new() }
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
        let master = std::fs::File::from(pty.master);
        Ok((
            Self {
                name: format!("serial {path}"),
                transport: Transport::Pty { master, rx: Receiver::new() },
                tx_dropped_bytes: 0,
            },
            path,
        ))
    }

    /// What the link is, for messages.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Reads everything waiting and hands each complete message to `on_message`.
    pub fn receive(&mut self, mut on_message: impl FnMut(MavHeader, MavMessage)) {
        let mut buf = [0u8; 2048];
        match &mut self.transport {
            Transport::UdpOut { socket, rx, .. } => {
                while let Ok((n, _)) = socket.recv_from(&mut buf) {
                    rx.feed(&buf[..n], &mut on_message);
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
                    peers[i].rx.feed(&buf[..n], &mut on_message);
                }
            }
            Transport::TcpIn { listener, clients } => {
                while let Ok((stream, _)) = listener.accept() {
                    if clients.len() < MAX_TCP_CLIENTS && stream.set_nonblocking(true).is_ok() {
                        let _ = stream.set_nodelay(true);
                        clients.push(Peer { io: stream, rx: Receiver::new() });
                    }
                }
                clients.retain_mut(|c| read_stream(&mut c.io, &mut buf, &mut c.rx, &mut on_message));
            }
            Transport::TcpOut { stream, remote, rx } => {
                if stream.is_none()
                    && let Ok(s) = TcpStream::connect_timeout(remote, std::time::Duration::from_millis(20))
                    && s.set_nonblocking(true).is_ok()
                {
                    let _ = s.set_nodelay(true);
                    *stream = Some(s);
                }
                if let Some(s) = stream
                    && !read_stream(s, &mut buf, rx, &mut on_message)
                {
                    *stream = None;
                }
            }
            Transport::Pty { master, rx } => {
                while let Ok(n) = master.read(&mut buf) {
                    if n == 0 {
                        break;
                    }
                    rx.feed(&buf[..n], &mut on_message);
                }
            }
        }
    }

    /// Sends one encoded frame to every peer of the link.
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
                clients.retain_mut(|c| match c.io.write_all(frame) {
                    Ok(()) => true,
                    Err(e) if e.kind() == ErrorKind::WouldBlock => {
                        dropped += frame.len() as u64;
                        true
                    }
                    Err(_) => false,
                });
            }
            Transport::TcpOut { stream, .. } => {
                if let Some(s) = stream
                    && let Err(e) = s.write_all(frame)
                {
                    dropped += frame.len() as u64;
                    if e.kind() != ErrorKind::WouldBlock {
                        *stream = None;
                    }
                }
            }
            Transport::Pty { master, .. } => {
                if master.write_all(frame).is_err() {
                    dropped += frame.len() as u64;
                }
            }
        }
        self.tx_dropped_bytes += dropped;
    }
}

/// Reads what a stream has; `false` when it closed.
fn read_stream(
    s: &mut TcpStream,
    buf: &mut [u8],
    rx: &mut Receiver,
    on_message: &mut impl FnMut(MavHeader, MavMessage),
) -> bool {
    loop {
        match s.read(buf) {
            Ok(0) => return false,
            Ok(n) => rx.feed(&buf[..n], &mut *on_message),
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

    #[test]
    fn link_strings_parse_and_bad_ones_say_what_is_allowed() {
        assert_eq!(LinkSpec::parse("udpout:127.0.0.1:14550"), Ok(LinkSpec::UdpOut("127.0.0.1:14550".into())));
        assert_eq!(LinkSpec::parse("tcpin:0.0.0.0:5760"), Ok(LinkSpec::TcpIn("0.0.0.0:5760".into())));
        let e = LinkSpec::parse("udp:1.2.3.4").unwrap_err();
        assert!(e.contains("udpout:HOST:PORT"), "{e}");
        assert!(LinkSpec::parse("udpout:localhost:99999").is_err());
    }
}
