//! [`Qemu`]: `qemu-system-arm -M mps2-an500` running the PIL firmware, its UART0 (the lockstep
//! link) and UART1 (MAVLink) each on a Unix socket.
//!
//! The host listens on two sockets in a fresh temporary folder; QEMU connects to each as a chardev
//! (`-chardev socket,path=…`, client side) and puts UART0 and UART1 on them, in the order of its
//! `-serial` options (`-serial chardev:pil -serial chardev:mav`). Dropping the [`Qemu`] kills the
//! process and removes the folder; a cyb-sitl that dies without dropping it (SIGTERM, SIGKILL,
//! Ctrl-C on `run --pil`) takes QEMU with it too, by the kernel's parent-death signal
//! (`PR_SET_PDEATHSIG`, set in the child before QEMU starts), so no emulator is left behind.

use std::io::Read;
use std::os::unix::net::{UnixListener, UnixStream};
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::{Duration, Instant};

/// The emulator binary.
pub const QEMU: &str = "qemu-system-arm";

/// How long QEMU may take to start and connect.
const CONNECT_TIMEOUT: Duration = Duration::from_secs(20);

/// A running emulator (module docs).
pub struct Qemu {
    child: Child,
    folder: PathBuf,
}

/// Distinguishes the folders of several emulators of one process.
static NEXT: AtomicU32 = AtomicU32::new(0);

impl Qemu {
    /// Starts QEMU on `elf` and waits for it to connect; returns the emulator, its UART0 and its
    /// UART1.
    pub fn start(elf: &Path) -> Result<(Self, UnixStream, UnixStream), String> {
        if !elf.is_file() {
            return Err(format!(
                "--pil-elf {}: no such file; build the firmware with `cargo build --release -p cyb-pil-fw \
                 --target thumbv7em-none-eabihf` (rustup target add thumbv7em-none-eabihf first)",
                elf.display()
            ));
        }
        let folder = std::env::temp_dir().join(format!(
            "cyb-pil-{}-{}",
            std::process::id(),
            NEXT.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&folder).map_err(|e| format!("{}: {e}", folder.display()))?;
        let bind = |name: &str| {
            let socket = folder.join(name);
            UnixListener::bind(&socket)
                .map(|l| (l, socket.clone()))
                .map_err(|e| format!("{}: {e}", socket.display()))
        };
        let (listener, socket) = bind("uart0.sock")?;
        let (mav_listener, mav_socket) = bind("uart1.sock")?;
        let mut command = Command::new(QEMU);
        command
            .args(["-M", "mps2-an500", "-nographic", "-monitor", "none", "-kernel"])
            .arg(elf)
            .arg("-chardev")
            .arg(format!("socket,id=pil,path={}", socket.display()))
            .args(["-serial", "chardev:pil"])
            .arg("-chardev")
            .arg(format!("socket,id=mav,path={}", mav_socket.display()))
            .args(["-serial", "chardev:mav"])
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped());
        // SAFETY: the closure runs in the forked child before exec and makes one prctl system
        // call, which is async-signal-safe; it touches no memory of the parent.
        unsafe {
            command.pre_exec(|| {
                nix::sys::prctl::set_pdeathsig(nix::sys::signal::Signal::SIGKILL)
                    .map_err(std::io::Error::from)
            });
        }
        let spawned = command.spawn();
        let child = match spawned {
            Ok(c) => c,
            Err(e) => {
                let _ = std::fs::remove_dir_all(&folder);
                return Err(if e.kind() == std::io::ErrorKind::NotFound {
                    format!(
                        "--pil: {QEMU} is not installed (Debian/Ubuntu: `sudo apt-get install qemu-system-arm`)"
                    )
                } else {
                    format!("--pil: cannot start {QEMU}: {e}")
                });
            }
        };
        let mut qemu = Qemu { child, folder };
        let stream = qemu.accept(&listener)?;
        let mavlink = qemu.accept(&mav_listener)?;
        Ok((qemu, stream, mavlink))
    }

    /// Waits for QEMU's connection, or for its exit (its error output then says why).
    fn accept(&mut self, listener: &UnixListener) -> Result<UnixStream, String> {
        listener.set_nonblocking(true).map_err(|e| e.to_string())?;
        let start = Instant::now();
        loop {
            match listener.accept() {
                Ok((stream, _)) => {
                    stream.set_nonblocking(false).map_err(|e| e.to_string())?;
                    return Ok(stream);
                }
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {}
                Err(e) => return Err(format!("--pil: waiting for {QEMU}: {e}")),
            }
            if let Ok(Some(status)) = self.child.try_wait() {
                return Err(format!("--pil: {QEMU} exited ({status}) before connecting: {}", self.stderr()));
            }
            if start.elapsed() > CONNECT_TIMEOUT {
                return Err(format!("--pil: {QEMU} did not connect within {} s", CONNECT_TIMEOUT.as_secs()));
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    /// The emulator's process id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// What QEMU wrote to its error output, once it has exited (empty while it runs).
    pub fn stderr(&mut self) -> String {
        let mut text = String::new();
        if matches!(self.child.try_wait(), Ok(Some(_)))
            && let Some(e) = self.child.stderr.as_mut()
        {
            let _ = e.read_to_string(&mut text);
        }
        text.trim().to_string()
    }
}

impl Drop for Qemu {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = std::fs::remove_dir_all(&self.folder);
    }
}
