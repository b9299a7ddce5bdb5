//! `cyb-bench-link`: the ground station's two long exchanges, timed side by side in one run against
//! one real `cyb-sitl run` on loopback.
//!
//! - A full parameter download by the `cyb` vehicle client, and by pymavlink's `param_fetch_all`
//!   (with `--python`, the interpreter of a venv that has pymavlink and our dialect's bindings),
//!   on the clean link and through the lossy proxy (pymavlink does not ask again for what the list
//!   lost, so there the table counts its complete runs and the values it got).
//! - A 60-segment trajectory upload by the client, on the clean link and through
//!   `cyb-lossy-proxy` (20 % drop, 5 % duplication, 10 % reordered by 15 ms, 1–3 ms delay, both
//!   ways, seeded).
//!
//! Every run is checked: all values in, or the upload accepted with our CRC; a failed run fails the
//! tool. The table gives medians (the machine is shared and noisy) and the spread. Build the
//! binaries first: `cargo build --release -p cyb-sitl -p cyb-tools`.

use clap::Parser;
use cyb_gcs::client::{ClientConfig, VehicleClient};
use cyb_gcs::link::LinkSpec;
use cyb_missions::upload::mission_segments;
use cyb_protocol::trajectory_wire::WireSegment;
use cyb_tools::{median, workspace_root};
use std::io::{BufRead, BufReader};
use std::net::UdpSocket;
use std::path::PathBuf;
use std::process::{Child, Command, ExitCode, Stdio};
use std::time::{Duration, Instant};

#[derive(Parser)]
#[command(name = "cyb-bench-link", about = "Parameter download and trajectory upload, timed on loopback")]
struct Args {
    /// Repetitions of each measurement.
    #[arg(long, default_value_t = 10)]
    runs: usize,
    /// A Python with pymavlink (and the cybflight dialect) for the side-by-side download.
    #[arg(long)]
    python: Option<PathBuf>,
}

/// A child process killed when dropped.
struct Proc(Child);
impl Drop for Proc {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn free_port() -> std::io::Result<u16> {
    Ok(UdpSocket::bind("127.0.0.1:0")?.local_addr()?.port())
}

/// Starts `cmd` and returns it with the first stdout line that starts with `prefix`.
fn start(mut cmd: Command, prefix: &str) -> Result<(Proc, String), String> {
    let name = format!("{:?}", cmd.get_program());
    let mut child = cmd.stdout(Stdio::piped()).spawn().map_err(|e| format!("{name}: {e}"))?;
    let stdout = child.stdout.take().ok_or("no stdout")?;
    let proc = Proc(child);
    for line in BufReader::new(stdout).lines() {
        let line = line.map_err(|e| e.to_string())?;
        if line.starts_with(prefix) {
            return Ok((proc, line));
        }
    }
    Err(format!("{name} ended without printing '{prefix}'"))
}

/// The 60-waypoint spiral of the lossy-link test (one segment per waypoint).
fn sixty_segments() -> Result<Vec<WireSegment>, String> {
    let mut t = String::from(
        "format_version = 1\nname = \"sixty\"\nenv = \"indoor\"\nshape = \"spiral\"\nspeed = \"slow\"\nstart_m = [0.0, 0.0, 1.0]\n",
    );
    for i in 0..60 {
        let r = 0.2 + 0.01 * i as f64;
        let (x, y) = [(r, 0.0), (0.0, r), (-r, 0.0), (0.0, -r)][i % 4];
        let (x, y) = if i == 59 { (0.0, 0.0) } else { (x, y) };
        t += &format!(
            "\n[[waypoint]]\nt_s = {:.1}\nposition_m = [{x:.3}, {y:.3}, 1.0]\n",
            1.5 * (i + 1) as f64
        );
    }
    let mission = cyb_missions::parse_toml_str(&t, "sixty").map_err(|e| e.to_string())?;
    let segs = mission_segments(&mission).map_err(|e| e.to_string())?;
    Ok(segs.iter().map(WireSegment::from_segment).collect())
}

struct Row {
    what: &'static str,
    ms: Vec<f64>,
    target: &'static str,
    extra: String,
}

async fn client_on(port: u16) -> Result<VehicleClient, String> {
    let link = LinkSpec::UdpIn(format!("127.0.0.1:{port}"));
    let c = VehicleClient::connect(ClientConfig::new(link)).await.map_err(|e| e.to_string())?;
    c.wait_vehicle(Duration::from_secs(10)).await.map_err(|e| e.to_string())?;
    Ok(c)
}

async fn downloads(c: &VehicleClient, runs: usize) -> Result<(Vec<f64>, usize), String> {
    let mut ms = Vec::new();
    let mut reads = 0;
    for _ in 0..runs {
        let t0 = Instant::now();
        let d = c.param_download(|_| {}).await.map_err(|e| e.to_string())?;
        ms.push(t0.elapsed().as_secs_f64() * 1e3);
        reads += d.reads_sent;
        if d.values.len() < 100 {
            return Err(format!("only {} parameters", d.values.len()));
        }
    }
    Ok((ms, reads))
}

async fn uploads(
    c: &VehicleClient,
    segs: &[WireSegment],
    runs: usize,
    first_id: u32,
) -> Result<(Vec<f64>, u32), String> {
    let mut ms = Vec::new();
    let mut resends = 0;
    for i in 0..runs {
        let r =
            c.upload_trajectory(segs, first_id + i as u32, false, |_| {}).await.map_err(|e| e.to_string())?;
        if !r.accepted() {
            return Err(format!(
                "upload {}: {:?}, crc {:08x} vs {:08x}",
                r.id, r.result, r.vehicle_crc32, r.crc32
            ));
        }
        ms.push(r.elapsed.as_secs_f64() * 1e3);
        resends += r.resends;
    }
    Ok((ms, resends))
}

/// pymavlink's runs: times of the complete ones, and values received per run, of how many.
struct PyRuns {
    ms: Vec<f64>,
    got: Vec<f64>,
    count: f64,
}

fn pymavlink(python: &PathBuf, port: u16, runs: usize) -> Result<PyRuns, String> {
    let script = workspace_root().join("tools/interop/bench_param_fetch.py");
    let out = Command::new(python)
        .arg(script)
        .args(["--link", &format!("udpin:127.0.0.1:{port}"), "--runs", &runs.to_string()])
        .output()
        .map_err(|e| format!("{}: {e}", python.display()))?;
    if !out.status.success() {
        return Err(format!("pymavlink: {}", String::from_utf8_lossy(&out.stderr)));
    }
    let v: serde_json::Value =
        serde_json::from_slice(&out.stdout).map_err(|e| format!("pymavlink output: {e}"))?;
    let list = |k: &str| -> Vec<f64> {
        v[k].as_array().map(|a| a.iter().filter_map(|x| x.as_f64()).collect()).unwrap_or_default()
    };
    Ok(PyRuns { ms: list("ms"), got: list("got"), count: v["count"].as_f64().unwrap_or(f64::NAN) })
}

impl PyRuns {
    fn row(self, what: &'static str) -> Row {
        let extra = format!(
            "{}/{} runs complete, median {:.0} of {:.0} values",
            self.ms.len(),
            self.got.len(),
            median(&self.got),
            self.count
        );
        Row { what, ms: self.ms, target: "", extra }
    }
}

/// A lossy proxy in front of the ground station's `gcs_port`; returns it and the address the
/// vehicle should send to.
fn lossy_proxy(bin: &std::path::Path, gcs_port: u16, seed: u32) -> Result<(Proc, String), String> {
    let mut proxy = Command::new(bin.join("cyb-lossy-proxy"));
    proxy.args(["--gcs", &format!("127.0.0.1:{gcs_port}")]);
    proxy.args(["--drop", "0.2", "--duplicate", "0.05", "--reorder", "0.1", "--reorder-ms", "15"]);
    proxy.args(["--delay-ms", "1", "--jitter-ms", "2", "--seed", &seed.to_string()]);
    let (p, line) = start(proxy, "cyb-lossy-proxy:")?;
    let side = line.split("vehicle-side ").nth(1).and_then(|s| s.split_whitespace().next());
    Ok((p, side.ok_or("no vehicle-side address in the proxy's line")?.to_string()))
}

fn run(args: &Args) -> Result<Vec<Row>, String> {
    let bin = workspace_root().join("target/release");
    let port = || free_port().map_err(|e| e.to_string());
    let (clean, pym, lossy_gcs, lossy_pym) = (port()?, port()?, port()?, port()?);
    let (_proxy, lossy_side) = lossy_proxy(&bin, lossy_gcs, 7)?;
    let (_proxy_pym, lossy_pym_side) = lossy_proxy(&bin, lossy_pym, 8)?;
    let mut sitl = Command::new(bin.join("cyb-sitl"));
    sitl.arg("run");
    for to in [format!("127.0.0.1:{clean}"), format!("127.0.0.1:{pym}"), lossy_side, lossy_pym_side] {
        sitl.args(["--link", &format!("udpout:{to}")]);
    }
    let (_sitl, _) = start(sitl, "cyb-sitl: vehicle")?;
    let segs = sixty_segments()?;
    let rt = tokio::runtime::Builder::new_current_thread().enable_all().build().map_err(|e| e.to_string())?;
    let runs = args.runs.max(1);
    let mut rows = rt.block_on(async {
        let c = client_on(clean).await?;
        downloads(&c, 1).await?; // warm-up
        let (dl, _) = downloads(&c, runs).await?;
        let (up, _) = uploads(&c, &segs, runs, 1000).await?;
        let l = client_on(lossy_gcs).await?;
        let (ldl, reads) = downloads(&l, runs).await?;
        let (lup, resends) = uploads(&l, &segs, runs, 2000).await?;
        let loss = l.link_state().loss_total_pct();
        Ok::<_, String>(vec![
            Row { what: "parameter download, cyb", ms: dl, target: "≤ 100 ms", extra: String::new() },
            Row { what: "60-segment upload, cyb", ms: up, target: "≤ 300 ms", extra: String::new() },
            Row {
                what: "parameter download, cyb, lossy proxy",
                ms: ldl,
                target: "",
                extra: format!(
                    "{runs}/{runs} runs complete, {:.1} reads/run, vehicle→gcs loss {loss:.1} %",
                    reads as f64 / runs as f64
                ),
            },
            Row {
                what: "60-segment upload, cyb, lossy proxy",
                ms: lup,
                target: "",
                extra: format!("{runs}/{runs} accepted, {:.1} resends/run", resends as f64 / runs as f64),
            },
        ])
    })?;
    if let Some(py) = &args.python {
        rows.insert(1, pymavlink(py, pym, runs)?.row("parameter download, pymavlink param_fetch_all"));
        rows.insert(4, pymavlink(py, lossy_pym, runs)?.row("parameter download, pymavlink, lossy proxy"));
    }
    Ok(rows)
}

fn main() -> ExitCode {
    let args = Args::parse();
    if cfg!(debug_assertions) {
        eprintln!("warning: a debug build; use --release");
    }
    let rows = match run(&args) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("cyb-bench-link: {e}");
            return ExitCode::FAILURE;
        }
    };
    println!("| exchange (loopback, one SITL) | complete runs | median [ms] | min | max | target | notes |");
    println!("|---|---:|---:|---:|---:|---|---|");
    for r in &rows {
        let min = r.ms.iter().copied().fold(f64::INFINITY, f64::min);
        let max = r.ms.iter().copied().fold(0.0, f64::max);
        let times = if r.ms.is_empty() {
            "— | — | —".to_string()
        } else {
            format!("{:.1} | {min:.1} | {max:.1}", median(&r.ms))
        };
        println!("| {} | {} | {times} | {} | {} |", r.what, r.ms.len(), r.target, r.extra);
    }
    if let (Some(ours), Some(py)) = (rows.first(), rows.get(1).filter(|r| r.what.contains("pymavlink"))) {
        println!("\npymavlink / cyb, median download time: {:.2}×", median(&py.ms) / median(&ours.ms));
    }
    ExitCode::SUCCESS
}
