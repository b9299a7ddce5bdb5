//! The vehicle of `cyb sim`: a `cyb-sitl run` child on a free local UDP port.
//!
//! The child is found next to the `cyb` executable (both are built into the same target folder),
//! else on `PATH`. Its stdout and stderr are kept (the last lines tell why it failed), not shown:
//! the screen belongs to the TUI. Dropping the [`SitlChild`] stops it (SIGTERM, then SIGKILL after
//! [`STOP_GRACE`]) and reaps it, so an error or a panic in the ground station leaves no orphan.

use super::error::{CliError, CliResult};
use crate::link::LinkSpec;
use std::io::{BufRead, BufReader};
use std::net::UdpSocket;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How long the child may take to stop after SIGTERM.
pub const STOP_GRACE: Duration = Duration::from_secs(2);
/// Output lines of the child kept for error messages.
const KEPT_LINES: usize = 20;

/// A running SITL (module docs).
pub struct SitlChild {
    child: Child,
    /// The link the ground station listens on.
    pub link: LinkSpec,
    lines: Arc<Mutex<Vec<String>>>,
}

fn sitl_binary() -> PathBuf {
    let beside = std::env::current_exe().ok().and_then(|e| e.parent().map(|d| d.join("cyb-sitl")));
    beside.filter(|p| p.exists()).unwrap_or_else(|| PathBuf::from("cyb-sitl"))
}

impl SitlChild {
    /// Starts `cyb-sitl run --link udpout:127.0.0.1:PORT ARGS…` on a free port.
    pub fn start(args: &[String]) -> CliResult<Self> {
        let port = UdpSocket::bind("127.0.0.1:0")
            .and_then(|s| s.local_addr())
            .map_err(|e| CliError::link(format!("no free local UDP port: {e}")))?
            .port();
        let bin = sitl_binary();
        let mut child = Command::new(&bin)
            .arg("run")
            .args(["--link", &format!("udpout:127.0.0.1:{port}")])
            .args(args)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| {
                CliError::input(format!(
                    "cannot start {}: {e} (build it with: cargo build --release -p cyb-sitl)",
                    bin.display()
                ))
            })?;
        let lines = Arc::new(Mutex::new(Vec::new()));
        for pipe in [
            child.stdout.take().map(|p| Box::new(p) as Box<dyn std::io::Read + Send>),
            child.stderr.take().map(|p| Box::new(p) as Box<dyn std::io::Read + Send>),
        ]
        .into_iter()
        .flatten()
        {
            let kept = lines.clone();
            std::thread::spawn(move || {
                for line in BufReader::new(pipe).lines().map_while(Result::ok) {
                    if let Ok(mut k) = kept.lock() {
                        if k.len() == KEPT_LINES {
                            k.remove(0);
                        }
                        k.push(line);
                    }
                }
            });
        }
        Ok(Self { child, link: LinkSpec::UdpIn(format!("127.0.0.1:{port}")), lines })
    }

    /// The child's last output lines.
    pub fn last_lines(&self) -> Vec<String> {
        self.lines.lock().map(|l| l.clone()).unwrap_or_default()
    }

    /// Why the child is no longer running, if it is not.
    pub fn exited(&mut self) -> Option<String> {
        match self.child.try_wait() {
            Ok(Some(status)) => {
                Some(format!("cyb-sitl exited ({status}): {}", self.last_lines().join(" | ")))
            }
            Ok(None) => None,
            Err(e) => Some(format!("cyb-sitl: {e}")),
        }
    }

    /// Stops the child (module docs); true when it stopped on SIGTERM.
    pub fn stop(&mut self) -> bool {
        if self.child.try_wait().ok().flatten().is_some() {
            return true;
        }
        let pid = nix::unistd::Pid::from_raw(self.child.id() as i32);
        let _ = nix::sys::signal::kill(pid, nix::sys::signal::Signal::SIGTERM);
        let deadline = Instant::now() + STOP_GRACE;
        while Instant::now() < deadline {
            if self.child.try_wait().ok().flatten().is_some() {
                return true;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
        false
    }
}

impl Drop for SitlChild {
    fn drop(&mut self) {
        self.stop();
    }
}
