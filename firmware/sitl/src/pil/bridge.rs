//! [`Bridge`]: the firmware's MAVLink link (UART1, QEMU's second socket) to the host's links
//! (`crate::run::link`: UDP, TCP), in a thread of its own.
//!
//! Both ways go frame by frame: the bytes from UART1 go through a MAVLink receiver and each
//! complete frame goes to every link, as it came (so a UDP datagram holds whole frames, as the
//! SITL sends them); each frame a link received goes to UART1. The firmware takes UART1's bytes
//! only inside its steps, so they wait in the socket and in [`MAX_PENDING_BYTES`] here; a frame that
//! does not fit is dropped whole and counted. The thread always drains UART1, with or without
//! links: a firmware whose output nobody read would stall at its UART's full transmit buffer.

use crate::run::link::Link;
use cyb_protocol::framing::Receiver;
use std::io::{ErrorKind, Read, Write};
use std::os::unix::net::UnixStream;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::thread::JoinHandle;
use std::time::Duration;

/// Most bytes from the links waiting for the firmware; past it, whole frames are dropped.
pub const MAX_PENDING_BYTES: usize = 64 * 1024;

/// What the bridge moved so far.
#[derive(Debug, Default)]
pub struct BridgeCounts {
    /// Frames from the firmware to the links.
    pub frames_out: AtomicU64,
    /// Frames from the links to the firmware.
    pub frames_in: AtomicU64,
    /// Frames from the links dropped because the firmware had not taken the earlier ones.
    pub frames_dropped: AtomicU64,
}

/// The running bridge; dropping it stops the thread.
pub struct Bridge {
    stop: Arc<AtomicBool>,
    counts: Arc<BridgeCounts>,
    thread: Option<JoinHandle<()>>,
}

impl Bridge {
    /// Bridges `uart1` to `links` until dropped or until the emulator closes the socket.
    pub fn spawn(uart1: UnixStream, links: Vec<Link>) -> std::io::Result<Self> {
        uart1.set_nonblocking(true)?;
        let stop = Arc::new(AtomicBool::new(false));
        let counts = Arc::new(BridgeCounts::default());
        let (s, c) = (stop.clone(), counts.clone());
        let thread = std::thread::Builder::new()
            .name("pil-mavlink".into())
            .spawn(move || bridge(uart1, links, &s, &c))?;
        Ok(Self { stop, counts, thread: Some(thread) })
    }

    /// What it moved so far.
    pub fn counts(&self) -> &BridgeCounts {
        &self.counts
    }
}

impl Drop for Bridge {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn bridge(mut uart1: UnixStream, mut links: Vec<Link>, stop: &AtomicBool, counts: &BridgeCounts) {
    let mut rx = Receiver::new();
    let mut buf = [0u8; 4096];
    let mut pending: Vec<u8> = Vec::new();
    while !stop.load(Ordering::Relaxed) {
        let mut moved = false;
        match uart1.read(&mut buf) {
            // The emulator exited.
            Ok(0) => return,
            Ok(n) => {
                moved = true;
                rx.feed_frames(&buf[..n], |f| {
                    counts.frames_out.fetch_add(1, Ordering::Relaxed);
                    for l in links.iter_mut() {
                        l.send(f.raw_bytes());
                    }
                });
            }
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::Interrupted) => {}
            Err(_) => return,
        }
        for l in links.iter_mut() {
            l.receive(|f| {
                let bytes = f.raw_bytes();
                if pending.len() + bytes.len() > MAX_PENDING_BYTES {
                    counts.frames_dropped.fetch_add(1, Ordering::Relaxed);
                } else {
                    counts.frames_in.fetch_add(1, Ordering::Relaxed);
                    pending.extend_from_slice(bytes);
                }
            });
        }
        if !pending.is_empty() {
            match uart1.write(&pending) {
                Ok(n) => {
                    moved |= n > 0;
                    pending.drain(..n);
                }
                Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::Interrupted) => {}
                Err(_) => return,
            }
        }
        if !moved {
            std::thread::sleep(Duration::from_millis(1));
        }
    }
}
