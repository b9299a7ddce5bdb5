//! [`Link`]: one request out, its reply back, over the firmware's UART0 (the PIL protocol's COBS
//! frames, `cyb_pil_protocol`).

use cyb_pil_protocol::{MAX_FRAME_BYTES, Reply, Request, encode};
use std::io::{BufReader, Read, Write};
use std::os::unix::net::UnixStream;
use std::time::Duration;

/// Why an exchange failed.
#[derive(Debug)]
pub enum LinkError {
    /// No complete reply within the timeout.
    Timeout(Duration),
    /// The firmware closed the link (QEMU exited).
    Closed,
    /// The firmware panicked; its message.
    Panicked(String),
    /// A frame that is not a reply of this protocol version, shown as text.
    Malformed(String),
    /// Any other socket error.
    Io(std::io::Error),
}

impl std::fmt::Display for LinkError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LinkError::Timeout(d) => write!(f, "no answer within {} s", d.as_secs_f64()),
            LinkError::Closed => write!(f, "the emulator closed the link"),
            LinkError::Panicked(m) => write!(f, "{m}"),
            LinkError::Malformed(t) => {
                write!(
                    f,
                    "a frame that is not a reply of protocol version {}: {t:?}",
                    cyb_pil_protocol::VERSION
                )
            }
            LinkError::Io(e) => write!(f, "{e}"),
        }
    }
}

/// The host's end of the link.
pub struct Link {
    writer: UnixStream,
    reader: BufReader<UnixStream>,
    out: Vec<u8>,
    frame: Vec<u8>,
    /// Bytes sent and received.
    pub bytes: (u64, u64),
}

impl Link {
    /// A link on `stream`, each reply waited for at most `timeout`.
    pub fn new(stream: UnixStream, timeout: Duration) -> std::io::Result<Self> {
        stream.set_read_timeout(Some(timeout))?;
        let reader = BufReader::with_capacity(1 << 16, stream.try_clone()?);
        Ok(Self { writer: stream, reader, out: vec![0; MAX_FRAME_BYTES], frame: Vec::new(), bytes: (0, 0) })
    }

    /// Waits at most `timeout` for each reply from now on.
    pub fn set_timeout(&mut self, timeout: Duration) -> std::io::Result<()> {
        self.writer.set_read_timeout(Some(timeout))
    }

    /// Sends `request` and returns its reply.
    pub fn exchange(&mut self, request: &Request) -> Result<Reply, LinkError> {
        let frame = encode(request, &mut self.out).map_err(|_| {
            LinkError::Io(std::io::Error::other(format!("request larger than {MAX_FRAME_BYTES} bytes")))
        })?;
        self.writer.write_all(frame).map_err(LinkError::Io)?;
        self.bytes.0 += frame.len() as u64;
        self.receive()
    }

    fn receive(&mut self) -> Result<Reply, LinkError> {
        self.frame.clear();
        let mut byte = [0u8; 1];
        loop {
            match self.reader.read(&mut byte) {
                Ok(0) => return Err(LinkError::Closed),
                Ok(_) => {}
                Err(e)
                    if matches!(e.kind(), std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut) =>
                {
                    let timeout = self.writer.read_timeout().ok().flatten().unwrap_or_default();
                    return Err(LinkError::Timeout(timeout));
                }
                Err(e) => return Err(LinkError::Io(e)),
            }
            self.bytes.1 += 1;
            if byte[0] != 0 {
                self.frame.push(byte[0]);
                continue;
            }
            if self.frame.is_empty() {
                continue;
            }
            let text = String::from_utf8_lossy(&self.frame).into_owned();
            if text.starts_with("cyb-pil-fw panicked") {
                return Err(LinkError::Panicked(text));
            }
            return postcard::from_bytes_cobs::<Reply>(&mut self.frame)
                .map_err(|_| LinkError::Malformed(text));
        }
    }
}
