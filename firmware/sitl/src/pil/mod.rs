//! Processor-in-the-loop: the flight stack compiled for the Cortex-M7 (`cyb-pil-fw`), run in
//! `qemu-system-arm -M mps2-an500` ([`qemu`]) and stepped over its UART0 ([`link`]) in lockstep by
//! the same flight loop as the SITL ([`crate::flight`], through [`FlightCore`]), or by the
//! real-time loop of `cyb-sitl run --pil` ([`run`]). The firmware's MAVLink endpoint is on its
//! UART1, which the [`bridge`] connects to the host's links. docs/pil.md has the protocol and how
//! to run it.

pub mod bridge;
pub mod link;
pub mod qemu;
pub mod run;

use crate::flight_core::FlightCore;
use bridge::Bridge;
use cyb_core::trajectory::PiecewisePolynomial;
use cyb_core::vehicle::VehicleParams;
use cyb_endpoint::Vehicle;
use cyb_params::ParamTable;
use cyb_pil_protocol::{
    PARAMS_PER_MESSAGE, ParamValue, Reply, Request, Segment, Step, StepReply, Summary, VERSION,
};
use link::{Link, LinkError};
use qemu::Qemu;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// How long the firmware may take to answer one request.
pub const REPLY_TIMEOUT: Duration = Duration::from_secs(10);

/// The ELF `cyb-sitl fly --pil` flies without `--pil-elf`: the release build of `cyb-pil-fw` in the
/// workspace's target folder (`CARGO_TARGET_DIR` when set at run time).
pub fn default_elf() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target"));
    target.join("thumbv7em-none-eabihf/release/cyb-pil-fw")
}

/// The stack on the emulated Cortex-M7 (module docs).
pub struct PilCore {
    link: Link,
    bridge: Bridge,
    qemu: Qemu,
    steps: u64,
}

impl PilCore {
    /// Starts the firmware at `elf` with its MAVLink bridged to `mavlink_links` (none: its output
    /// is read and dropped), checks its protocol version, configures its stack from `table` (the
    /// values that differ from the reference vehicle's defaults) over the base with
    /// `emulate_solve_delay`, and loads `trajectory` (an empty one loads nothing).
    pub fn start(
        elf: &Path,
        table: &ParamTable,
        emulate_solve_delay: bool,
        trajectory: &PiecewisePolynomial,
        mavlink_links: Vec<crate::run::link::Link>,
    ) -> Result<Self, String> {
        let (qemu, stream, mavlink) = Qemu::start(elf)?;
        let link = Link::new(stream, REPLY_TIMEOUT).map_err(|e| format!("--pil: {e}"))?;
        let bridge =
            Bridge::spawn(mavlink, mavlink_links).map_err(|e| format!("--pil: the MAVLink bridge: {e}"))?;
        let mut core = Self { link, bridge, qemu, steps: 0 };
        match core.request("hello", &Request::Hello)? {
            Reply::Hello { version: VERSION, .. } => {}
            Reply::Hello { version, .. } => {
                return Err(format!(
                    "--pil-elf {}: the firmware speaks PIL protocol version {version}, this cyb-sitl version \
                     {VERSION}; rebuild the firmware from this checkout",
                    elf.display()
                ));
            }
            other => return Err(format!("--pil: the firmware answered hello with {other:?}")),
        }
        let defaults = ParamTable::new(&VehicleParams::reference());
        let changed: Vec<ParamValue> = table
            .values()
            .iter()
            .zip(defaults.values())
            .enumerate()
            .filter(|(_, (v, d))| v.to_bits() != d.to_bits())
            .map(|(i, (v, _))| ParamValue { index: i as u16, value: *v })
            .collect();
        for chunk in changed.chunks(PARAMS_PER_MESSAGE) {
            let values = chunk.iter().copied().collect();
            core.ack("staging parameters", &Request::StageParams(values))?;
        }
        core.ack("configuring the stack", &Request::Configure { emulate_solve_delay })?;
        if trajectory.segments().is_empty() {
            return Ok(core);
        }
        core.ack("clearing the trajectory", &Request::ClearTrajectory)?;
        for (i, s) in trajectory.segments().iter().enumerate() {
            let segment = Segment { duration_s: s.duration_s, coeffs: s.coeffs };
            core.ack(&format!("loading trajectory segment {i}"), &Request::PushSegment(segment))?;
        }
        core.ack("loading the trajectory", &Request::LoadTrajectory)?;
        Ok(core)
    }

    /// Waits at most `timeout` for each reply from now on (default [`REPLY_TIMEOUT`]).
    pub fn set_timeout(&mut self, timeout: Duration) -> Result<(), String> {
        self.link.set_timeout(timeout).map_err(|e| format!("--pil: {e}"))
    }

    /// The emulator's process id.
    pub fn qemu_pid(&self) -> u32 {
        self.qemu.pid()
    }

    /// Bytes sent to and received from the firmware so far (the lockstep link).
    pub fn bytes(&self) -> (u64, u64) {
        self.link.bytes
    }

    /// What the MAVLink bridge moved so far.
    pub fn mavlink_counts(&self) -> &bridge::BridgeCounts {
        self.bridge.counts()
    }

    fn request(&mut self, what: &str, request: &Request) -> Result<Reply, String> {
        self.link.exchange(request).map_err(|e| self.failed(what, e))
    }

    fn ack(&mut self, what: &str, request: &Request) -> Result<(), String> {
        match self.request(what, request)? {
            Reply::Ack => Ok(()),
            Reply::Refused(r) => Err(format!("--pil: the firmware refused {what}: {r}")),
            other => Err(format!("--pil: the firmware answered {what} with {other:?}")),
        }
    }

    /// The error of a failed exchange, with QEMU's own output when it exited.
    fn failed(&mut self, what: &str, e: LinkError) -> String {
        let mut msg = format!("--pil: {what}: {e}");
        if matches!(e, LinkError::Closed) {
            let stderr = self.qemu.stderr();
            if !stderr.is_empty() {
                msg += &format!(" ({}: {stderr})", qemu::QEMU);
            }
        }
        msg
    }
}

impl FlightCore for PilCore {
    fn step(&mut self, step: &Step) -> Result<StepReply, String> {
        let what = format!("step {} (sim time {:.3} s)", self.steps, step.time_us as f64 * 1e-6);
        self.steps += 1;
        match self.request(&what, &Request::Step(step.clone()))? {
            Reply::Stepped(r) => Ok(r),
            Reply::Refused(r) => Err(format!("--pil: the firmware refused {what}: {r}")),
            other => Err(format!("--pil: the firmware answered {what} with {other:?}")),
        }
    }

    fn summary(&mut self) -> Result<Summary, String> {
        match self.request("the summary", &Request::Summary)? {
            Reply::Summary(s) => Ok(s),
            other => Err(format!("--pil: the firmware answered the summary request with {other:?}")),
        }
    }

    fn vehicle(&mut self) -> Option<&mut Vehicle> {
        None
    }
}
