//! `cyb-lossy-proxy`: a seeded lossy proxy between a MAVLink vehicle and a ground station.
//!
//! Datagram mode (default): the vehicle's `udpout:` link targets `--vehicle-side`; the ground
//! station listens (`udpin:`) at `--gcs`. Stream mode (`--stream`): the ground station connects
//! (`tcpout:`) to `--listen`, and the proxy connects to the vehicle's `tcpin:` server at
//! `--vehicle`, one client at a time. Both directions are impaired with the same settings and
//! separate seeded RNG streams; `cyb_tools::lossy` documents the model.
//!
//! Output: on start, one line on stdout with the bound ports,
//! `cyb-lossy-proxy: vehicle-side ADDR gcs-side ADDR -> GCS_ADDR` (datagrams) or
//! `cyb-lossy-proxy: stream listen ADDR -> VEHICLE_ADDR`; on exit (after `--duration-s`,
//! or on SIGTERM/SIGINT) one counter line per direction on stdout,
//! `cyb-lossy-proxy: vehicle->gcs received=N dropped=N duplicated=N reordered=N delivered=N
//! queue_full=N undeliverable=N pending=N corrupted=N bits_flipped=N`, then `gcs->vehicle`. `--stats-every-s` prints the
//! same lines on stderr periodically. Bad flags exit with code 2, a failure to bind with code 1.

use clap::Parser;
use cyb_tools::lossy::config::{
    parse_milliseconds, parse_positive_seconds, parse_probability, parse_seconds,
};
use cyb_tools::lossy::{
    Direction, DirectionCounters, ImpairmentConfig, Proxy, ProxyAddrs, ProxyConfig, RunningProxy,
    StreamProxy, StreamProxyConfig, shutdown,
};
use std::io::Write;
use std::net::SocketAddr;
use std::process::ExitCode;
use std::thread;
use std::time::{Duration, Instant};

/// Longest sleep of the main loop between checks for a stop request.
const MAIN_POLL: Duration = Duration::from_millis(50);

#[derive(Parser)]
#[command(
    name = "cyb-lossy-proxy",
    allow_negative_numbers = true,
    about = "Seeded lossy UDP or TCP-stream proxy for MAVLink link tests: drop, duplicate, delay, jitter, \
             reorder and bit flips"
)]
struct Args {
    /// Proxy a TCP byte stream (serial-like) instead of UDP datagrams: listen for the ground
    /// station at --listen and connect to the vehicle's tcpin: server at --vehicle.
    #[arg(long)]
    stream: bool,
    /// Stream mode: where the ground station's `tcpout:` link connects (port 0: any).
    #[arg(long, value_name = "ADDR", default_value = "127.0.0.1:0", requires = "stream")]
    listen: SocketAddr,
    /// Stream mode: the vehicle's TCP server (`cyb-sitl run --link tcpin:ADDR`).
    #[arg(long, value_name = "ADDR", required_if_eq("stream", "true"), requires = "stream")]
    vehicle: Option<SocketAddr>,
    /// Stream mode: cut what each read returns into chunks of at most N bytes, the unit of drop,
    /// duplicate and reorder (0: each read is one chunk).
    #[arg(long, value_name = "N", default_value_t = 0, requires = "stream")]
    max_chunk_bytes: usize,
    /// Probability in [0, 1] that a byte has one of its bits inverted (bit error rate: P / 8).
    #[arg(long, value_name = "P", default_value_t = 0.0, value_parser = parse_probability)]
    bit_flip: f64,
    /// Address of the vehicle-side socket, which the vehicle's `udpout:` link targets (port 0: any).
    #[arg(long, value_name = "ADDR", default_value = "127.0.0.1:0")]
    vehicle_side: SocketAddr,
    /// Address of the GCS-side socket, the source the ground station sees (port 0: any).
    #[arg(long, value_name = "ADDR", default_value = "127.0.0.1:0")]
    gcs_side_bind: SocketAddr,
    /// The ground station's listening (`udpin:`) address.
    #[arg(long, value_name = "ADDR", default_value = "127.0.0.1:14550")]
    gcs: SocketAddr,
    /// Probability in [0, 1] that a datagram is dropped.
    #[arg(long, value_name = "P", default_value_t = 0.0, value_parser = parse_probability)]
    drop: f64,
    /// Probability in [0, 1] that a datagram that is not dropped is delivered twice.
    #[arg(long, value_name = "P", default_value_t = 0.0, value_parser = parse_probability)]
    duplicate: f64,
    /// Probability in [0, 1] that a datagram is held back by --reorder-ms, so later ones overtake it.
    #[arg(long, value_name = "P", default_value_t = 0.0, value_parser = parse_probability)]
    reorder: f64,
    /// Extra hold-back of a reordered datagram [ms].
    #[arg(long, value_name = "MS", default_value_t = 20.0, value_parser = parse_milliseconds)]
    reorder_ms: f64,
    /// Fixed one-way delay of every datagram [ms].
    #[arg(long, value_name = "MS", default_value_t = 0.0, value_parser = parse_milliseconds)]
    delay_ms: f64,
    /// Extra uniform delay in [0, MS) drawn for every copy [ms].
    #[arg(long, value_name = "MS", default_value_t = 0.0, value_parser = parse_milliseconds)]
    jitter_ms: f64,
    /// Seed of the impairment decisions (each direction derives its own stream from it).
    #[arg(long, value_name = "N", default_value_t = 1)]
    seed: u64,
    /// Exit after this many seconds (default: run until SIGTERM or SIGINT).
    #[arg(long, value_name = "S", value_parser = parse_seconds)]
    duration_s: Option<f64>,
    /// Print the counters on stderr every S seconds.
    #[arg(long, value_name = "S", value_parser = parse_positive_seconds)]
    stats_every_s: Option<f64>,
}

impl Args {
    fn impairment(&self) -> ImpairmentConfig {
        ImpairmentConfig {
            drop_p: self.drop,
            duplicate_p: self.duplicate,
            reorder_p: self.reorder,
            reorder_ms: self.reorder_ms,
            delay_ms: self.delay_ms,
            jitter_ms: self.jitter_ms,
            bit_flip_p: self.bit_flip,
        }
    }

    fn proxy_config(&self) -> ProxyConfig {
        ProxyConfig {
            vehicle_side: self.vehicle_side,
            gcs_side_bind: self.gcs_side_bind,
            gcs: self.gcs,
            impairment: self.impairment(),
            seed: self.seed,
        }
    }

    fn stream_config(&self, vehicle: SocketAddr) -> StreamProxyConfig {
        StreamProxyConfig {
            listen: self.listen,
            vehicle,
            max_chunk_bytes: self.max_chunk_bytes,
            impairment: self.impairment(),
            seed: self.seed,
        }
    }

    /// Binds and starts the proxy the flags ask for; returns it with its start line.
    fn start(&self) -> Result<(RunningProxy, String), cyb_tools::lossy::ProxyError> {
        match (self.stream, self.vehicle) {
            (true, Some(vehicle)) => {
                let proxy = StreamProxy::bind(&self.stream_config(vehicle))?;
                let line = format!("cyb-lossy-proxy: stream listen {} -> {vehicle}", proxy.listen_addr()?);
                Ok((proxy.start()?, line))
            }
            _ => {
                let proxy = Proxy::bind(&self.proxy_config())?;
                let line = start_line(&proxy.addrs());
                Ok((proxy.start()?, line))
            }
        }
    }
}

/// A time after `start` given in seconds, or `None` if it is unset or not representable.
fn after(start: Instant, seconds: Option<f64>) -> Option<Instant> {
    start.checked_add(Duration::try_from_secs_f64(seconds?).ok()?)
}

/// Writes `lines` and flushes; a closed stream is not an error worth stopping for.
fn emit(mut out: impl Write, lines: &[String]) {
    for line in lines {
        let _ = writeln!(out, "{line}");
    }
    let _ = out.flush();
}

fn counter_lines(counters: &[DirectionCounters; 2]) -> Vec<String> {
    Direction::BOTH.iter().zip(counters).map(|(d, c)| c.line(*d)).collect()
}

fn start_line(addrs: &ProxyAddrs) -> String {
    format!(
        "cyb-lossy-proxy: vehicle-side {} gcs-side {} -> {}",
        addrs.vehicle_side, addrs.gcs_side, addrs.gcs
    )
}

fn main() -> ExitCode {
    let args = Args::parse();
    if !shutdown::stop_on_termination_signals() {
        eprintln!(
            "cyb-lossy-proxy: cannot catch SIGTERM/SIGINT; counters are printed only after --duration-s"
        );
    }
    let running = match args.start() {
        Ok((running, line)) => {
            emit(std::io::stdout().lock(), &[line]);
            running
        }
        Err(e) => {
            eprintln!("cyb-lossy-proxy: {e}");
            return ExitCode::FAILURE;
        }
    };

    let start = Instant::now();
    let deadline = after(start, args.duration_s);
    let stats_period = args.stats_every_s.and_then(|s| Duration::try_from_secs_f64(s).ok());
    let mut next_stats = stats_period.and_then(|p| start.checked_add(p));
    loop {
        let now = Instant::now();
        if shutdown::stop_requested() || deadline.is_some_and(|d| now >= d) {
            break;
        }
        if let (Some(due), Some(period)) = (next_stats, stats_period)
            && now >= due
        {
            emit(std::io::stderr().lock(), &counter_lines(&running.counters()));
            next_stats = due.checked_add(period).map(|next| next.max(now));
        }
        let wake = [deadline, next_stats].into_iter().flatten().min();
        let nap = wake.map_or(MAIN_POLL, |w| w.saturating_duration_since(now)).min(MAIN_POLL);
        thread::sleep(nap);
    }
    emit(std::io::stdout().lock(), &counter_lines(&running.stop()));
    ExitCode::SUCCESS
}
