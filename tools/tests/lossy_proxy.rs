//! End to end: the real `cyb-lossy-proxy` between a "vehicle" socket and a "GCS" socket.
//!
//! Each test starts the binary on port 0, reads the bound ports from its first line, sends numbered
//! datagrams in both directions (paced, so no kernel buffer overflows), collects what arrives on
//! each side in background threads, then stops the proxy with SIGTERM and checks its counters
//! against what was actually received.

use std::collections::BTreeSet;
use std::io::{BufRead, BufReader, ErrorKind, Lines};
use std::net::{SocketAddr, UdpSocket};
use std::process::{Child, ChildStdout, Command, Stdio};
use std::thread::{self, JoinHandle};
use std::time::{Duration, Instant};

const PACKETS: u32 = 2000;
/// Datagrams sent between 1 ms pauses.
const BURST: u32 = 5;
/// How long a receiver waits for a datagram before deciding the stream has ended.
const QUIET: Duration = Duration::from_millis(700);

fn proxy_command(extra: &[&str]) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_cyb-lossy-proxy"));
    cmd.args(extra);
    cmd
}

struct Running {
    child: Child,
    lines: Lines<BufReader<ChildStdout>>,
    vehicle_side: SocketAddr,
    gcs_side: SocketAddr,
}

/// Starts the proxy towards `gcs` and parses its start line.
fn start(gcs: SocketAddr, extra: &[&str]) -> Running {
    let gcs = gcs.to_string();
    let mut args = vec!["--gcs", gcs.as_str(), "--duration-s", "60"];
    args.extend_from_slice(extra);
    let mut child = proxy_command(&args).stdout(Stdio::piped()).stderr(Stdio::null()).spawn().unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let first = lines.next().unwrap().unwrap();
    let words: Vec<&str> = first.split(' ').collect();
    assert_eq!(words.len(), 7, "{first}");
    assert_eq!(
        (words[0], words[1], words[3], words[5]),
        ("cyb-lossy-proxy:", "vehicle-side", "gcs-side", "->")
    );
    assert_eq!(words[6], gcs, "{first}");
    let vehicle_side: SocketAddr = words[2].parse().unwrap();
    let gcs_side: SocketAddr = words[4].parse().unwrap();
    assert_ne!(vehicle_side.port(), 0);
    assert_ne!(gcs_side.port(), 0);
    Running { child, lines, vehicle_side, gcs_side }
}

/// Counters of one direction from the proxy's exit line.
#[derive(Debug, Default)]
struct Counters {
    received: u64,
    dropped: u64,
    duplicated: u64,
    reordered: u64,
    delivered: u64,
    undeliverable: u64,
    pending: u64,
}

fn parse_counters(line: &str, label: &str) -> Counters {
    let mut words = line.split(' ');
    assert_eq!(words.next(), Some("cyb-lossy-proxy:"), "{line}");
    assert_eq!(words.next(), Some(label), "{line}");
    let mut c = Counters::default();
    for word in words {
        let (key, value) = word.split_once('=').unwrap();
        let value: u64 = value.parse().unwrap();
        match key {
            "received" => c.received = value,
            "dropped" => c.dropped = value,
            "duplicated" => c.duplicated = value,
            "reordered" => c.reordered = value,
            "delivered" => c.delivered = value,
            "undeliverable" => c.undeliverable = value,
            "pending" => c.pending = value,
            "queue_full" => assert_eq!(value, 0, "{line}"),
            "corrupted" | "bits_flipped" => assert_eq!(value, 0, "no --bit-flip, no flips: {line}"),
            _ => panic!("unknown counter {key} in {line}"),
        }
    }
    c
}

/// Stops the proxy with SIGTERM and returns the counters of (vehicle→gcs, gcs→vehicle).
fn stop(mut running: Running) -> (Counters, Counters) {
    let status = Command::new("kill").args(["-TERM", &running.child.id().to_string()]).status().unwrap();
    assert!(status.success());
    let exit = running.child.wait().unwrap();
    assert!(exit.success(), "SIGTERM is caught and the proxy exits cleanly: {exit:?}");
    let rest: Vec<String> = running.lines.map(Result::unwrap).collect();
    assert_eq!(rest.len(), 2, "{rest:?}");
    (parse_counters(&rest[0], "vehicle->gcs"), parse_counters(&rest[1], "gcs->vehicle"))
}

/// The datagram numbered `n` of a side: a tag, the number, and a payload derived from both.
fn datagram(tag: u8, n: u32) -> Vec<u8> {
    let mut d = vec![tag];
    d.extend_from_slice(&n.to_le_bytes());
    d.extend((0..(n % 40) as u8).map(|k| k.wrapping_mul(31) ^ tag ^ n as u8));
    d
}

/// `socket.recv_from`, retried when a signal interrupts it (with a read timeout set, Linux reports
/// `EINTR` even for handlers installed with `SA_RESTART`).
fn recv_from(socket: &UdpSocket, buf: &mut [u8]) -> std::io::Result<(usize, SocketAddr)> {
    loop {
        match socket.recv_from(buf) {
            Err(e) if e.kind() == ErrorKind::Interrupted => continue,
            other => return other,
        }
    }
}

/// Receives datagrams of `tag` until `QUIET` passes with none; checks each is intact and returns
/// the numbers in arrival order.
fn collect(socket: UdpSocket, tag: u8) -> JoinHandle<Vec<u32>> {
    thread::spawn(move || {
        socket.set_read_timeout(Some(QUIET)).unwrap();
        let mut buf = [0_u8; 2048];
        let mut numbers = Vec::new();
        while let Ok((len, _)) = recv_from(&socket, &mut buf) {
            let d = &buf[..len];
            assert!(len >= 5 && d[0] == tag, "a foreign datagram: {d:?}");
            let n = u32::from_le_bytes([d[1], d[2], d[3], d[4]]);
            assert_eq!(d, datagram(tag, n).as_slice(), "datagram {n} altered");
            numbers.push(n);
        }
        numbers
    })
}

fn send_all(socket: &UdpSocket, to: SocketAddr, tag: u8, first: u32) {
    for n in first..PACKETS {
        socket.send_to(&datagram(tag, n), to).unwrap();
        if n % BURST == BURST - 1 {
            thread::sleep(Duration::from_millis(1));
        }
    }
}

/// A vehicle socket and a GCS socket, both on loopback.
fn peers() -> (UdpSocket, UdpSocket) {
    (UdpSocket::bind("127.0.0.1:0").unwrap(), UdpSocket::bind("127.0.0.1:0").unwrap())
}

const VEHICLE: u8 = b'V';
const GCS: u8 = b'G';

#[test]
fn without_impairment_everything_arrives_unchanged_in_order() {
    let (vehicle, gcs) = peers();
    let proxy = start(gcs.local_addr().unwrap(), &[]);
    // The first vehicle datagram teaches the proxy where the vehicle is.
    vehicle.send_to(&datagram(VEHICLE, 0), proxy.vehicle_side).unwrap();
    gcs.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    let mut buf = [0_u8; 64];
    let (len, from) = recv_from(&gcs, &mut buf).unwrap();
    assert_eq!(&buf[..len], datagram(VEHICLE, 0).as_slice());
    assert_eq!(from, proxy.gcs_side, "the GCS hears the proxy's GCS-side socket");

    let at_gcs = collect(gcs.try_clone().unwrap(), VEHICLE);
    let at_vehicle = collect(vehicle.try_clone().unwrap(), GCS);
    send_all(&vehicle, proxy.vehicle_side, VEHICLE, 1);
    send_all(&gcs, proxy.gcs_side, GCS, 0);
    let (at_gcs, at_vehicle) = (at_gcs.join().unwrap(), at_vehicle.join().unwrap());
    assert_eq!(at_gcs, (1..PACKETS).collect::<Vec<_>>());
    assert_eq!(at_vehicle, (0..PACKETS).collect::<Vec<_>>());

    let (up, down) = stop(proxy);
    assert_eq!(
        (up.received, up.delivered, up.dropped, up.duplicated),
        (PACKETS as u64, PACKETS as u64, 0, 0)
    );
    assert_eq!((down.received, down.delivered, down.undeliverable), (PACKETS as u64, PACKETS as u64, 0));
    assert_eq!(up.reordered + down.reordered + up.pending + down.pending, 0);
}

#[test]
fn half_the_datagrams_are_dropped_in_each_direction() {
    let (vehicle, gcs) = peers();
    let proxy = start(gcs.local_addr().unwrap(), &["--drop", "0.5", "--seed", "7"]);
    let at_gcs = collect(gcs.try_clone().unwrap(), VEHICLE);
    let at_vehicle = collect(vehicle.try_clone().unwrap(), GCS);
    send_all(&vehicle, proxy.vehicle_side, VEHICLE, 0);
    send_all(&gcs, proxy.gcs_side, GCS, 0);
    let (at_gcs, at_vehicle) = (at_gcs.join().unwrap(), at_vehicle.join().unwrap());
    let (up, down) = stop(proxy);

    // A binomial(2000, 0.5) count lies within ±200 of 1000 with overwhelming probability.
    for (name, got) in [("at the GCS", &at_gcs), ("at the vehicle", &at_vehicle)] {
        assert!((800..=1200).contains(&got.len()), "{} datagrams arrived {name}", got.len());
        assert!(got.windows(2).all(|w| w[0] < w[1]), "{name}: each once, in order");
    }
    let (up_set, down_set): (BTreeSet<u32>, BTreeSet<u32>) =
        (at_gcs.iter().copied().collect(), at_vehicle.iter().copied().collect());
    assert_ne!(up_set, down_set, "the directions draw from separate streams");

    assert_eq!((up.received, up.delivered, up.duplicated), (PACKETS as u64, at_gcs.len() as u64, 0));
    assert_eq!(up.dropped, PACKETS as u64 - up.delivered);
    assert_eq!(
        (down.received, down.delivered, down.undeliverable),
        (PACKETS as u64, at_vehicle.len() as u64, 0)
    );
    assert_eq!(down.dropped, PACKETS as u64 - down.delivered);
}

#[test]
fn delay_holds_every_datagram_back() {
    let (vehicle, gcs) = peers();
    let proxy = start(gcs.local_addr().unwrap(), &["--delay-ms", "80"]);
    gcs.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    let mut buf = [0_u8; 64];
    for n in 0..5 {
        let sent = Instant::now();
        vehicle.send_to(&datagram(VEHICLE, n), proxy.vehicle_side).unwrap();
        let (len, _) = recv_from(&gcs, &mut buf).unwrap();
        let latency = sent.elapsed();
        assert_eq!(&buf[..len], datagram(VEHICLE, n).as_slice());
        assert!(latency >= Duration::from_millis(80), "{latency:?}");
    }
    let (up, _) = stop(proxy);
    assert_eq!(up.delivered, 5);
}

#[test]
fn duration_ends_the_run_with_counters() {
    let gcs = UdpSocket::bind("127.0.0.1:0").unwrap();
    let gcs = gcs.local_addr().unwrap().to_string();
    let out =
        proxy_command(&["--gcs", &gcs, "--duration-s", "0.2", "--stats-every-s", "0.05"]).output().unwrap();
    assert!(out.status.success(), "{out:?}");
    let stdout = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 3, "{stdout}");
    assert!(lines[0].starts_with("cyb-lossy-proxy: vehicle-side 127.0.0.1:"), "{stdout}");
    assert_eq!(parse_counters(lines[1], "vehicle->gcs").received, 0);
    assert_eq!(parse_counters(lines[2], "gcs->vehicle").received, 0);
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(stderr.lines().any(|l| l.starts_with("cyb-lossy-proxy: vehicle->gcs received=0 ")), "{stderr}");
}

#[test]
fn a_bad_flag_exits_with_code_2_naming_it() {
    for (flag, value, allowed) in [
        ("--drop", "1.5", "[0, 1]"),
        ("--duplicate", "nan", "[0, 1]"),
        ("--reorder", "-0.1", "[0, 1]"),
        ("--delay-ms", "-5", "milliseconds"),
        ("--jitter-ms", "inf", "milliseconds"),
        ("--reorder-ms", "abc", "milliseconds"),
        ("--duration-s", "-1", "seconds"),
        ("--stats-every-s", "0", "seconds"),
    ] {
        for args in [vec![format!("{flag}={value}")], vec![flag.to_string(), value.to_string()]] {
            let out = proxy_command(&args.iter().map(String::as_str).collect::<Vec<_>>()).output().unwrap();
            assert_eq!(out.status.code(), Some(2), "{args:?}");
            let stderr = String::from_utf8(out.stderr).unwrap();
            assert!(stderr.contains(flag) && stderr.contains(value) && stderr.contains(allowed), "{stderr}");
            assert!(out.stdout.is_empty(), "nothing starts");
        }
    }
}
