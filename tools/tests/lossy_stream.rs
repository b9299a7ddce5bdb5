//! End to end: the real `cyb-lossy-proxy --stream` between a TCP "ground station" and a TCP
//! "vehicle" server, checked against the bytes that actually arrive and the proxy's counters.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::process::{Child, Command, Stdio};
use std::thread;
use std::time::Duration;

const BYTES: usize = 40_000;

struct Running {
    child: Child,
    out: BufReader<std::process::ChildStdout>,
    listen: SocketAddr,
}

fn start(vehicle: SocketAddr, extra: &[&str]) -> Running {
    let vehicle = vehicle.to_string();
    let mut args = vec!["--stream", "--vehicle", vehicle.as_str(), "--duration-s", "60", "--seed", "5"];
    args.extend_from_slice(extra);
    let mut child = Command::new(env!("CARGO_BIN_EXE_cyb-lossy-proxy"))
        .args(&args)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut out = BufReader::new(child.stdout.take().unwrap());
    let mut first = String::new();
    out.read_line(&mut first).unwrap();
    let words: Vec<&str> = first.split_whitespace().collect();
    assert_eq!(words[..3], ["cyb-lossy-proxy:", "stream", "listen"], "{first}");
    assert_eq!(words[5], vehicle, "{first}");
    Running { child, out, listen: words[3].parse().unwrap() }
}

/// The fields of one counter line, e.g. `("dropped", 12)`.
type Fields = Vec<(String, u64)>;

/// Stops the proxy; returns the counter lines' fields for (vehicle→gcs, gcs→vehicle).
fn stop(mut r: Running) -> [Fields; 2] {
    let status = Command::new("kill").args(["-TERM", &r.child.id().to_string()]).status().unwrap();
    assert!(status.success());
    assert!(r.child.wait().unwrap().success());
    let mut rest = String::new();
    r.out.read_to_string(&mut rest).unwrap();
    let lines: Vec<&str> = rest.lines().collect();
    assert_eq!(lines.len(), 2, "{rest}");
    [0, 1].map(|i| {
        let label = ["vehicle->gcs", "gcs->vehicle"][i];
        let mut words = lines[i].split(' ');
        assert_eq!((words.next(), words.next()), (Some("cyb-lossy-proxy:"), Some(label)), "{}", lines[i]);
        words
            .map(|w| {
                let (k, v) = w.split_once('=').unwrap();
                (k.to_string(), v.parse().unwrap())
            })
            .collect()
    })
}

fn get(fields: &Fields, key: &str) -> u64 {
    fields.iter().find(|(k, _)| k == key).map(|(_, v)| *v).unwrap_or_else(|| panic!("no {key}"))
}

/// Sends `BYTES` bytes from the ground station through the proxy (paced) and returns what the
/// vehicle received until the ground station closed, plus the sent bytes.
fn pass_through(extra: &[&str]) -> (Vec<u8>, Vec<u8>, [Fields; 2]) {
    let vehicle = TcpListener::bind("127.0.0.1:0").unwrap();
    let proxy = start(vehicle.local_addr().unwrap(), extra);
    let mut gcs = TcpStream::connect(proxy.listen).unwrap();
    let (mut at_vehicle, _) = vehicle.accept().unwrap();
    let reader = thread::spawn(move || {
        let mut got = Vec::new();
        at_vehicle.read_to_end(&mut got).unwrap();
        got
    });
    let sent: Vec<u8> = (0..BYTES).map(|i| (i * 7 % 256) as u8).collect();
    for piece in sent.chunks(100) {
        gcs.write_all(piece).unwrap();
        thread::sleep(Duration::from_micros(300));
    }
    // Give the proxy time to forward, then close: the proxy closes the vehicle side in turn.
    thread::sleep(Duration::from_millis(300));
    drop(gcs);
    let got = reader.join().unwrap();
    (sent, got, stop(proxy))
}

#[test]
fn an_unimpaired_stream_arrives_byte_for_byte() {
    let (sent, got, [_, to_vehicle]) = pass_through(&["--max-chunk-bytes", "16"]);
    assert_eq!(got, sent);
    assert_eq!(get(&to_vehicle, "dropped"), 0);
    assert!(get(&to_vehicle, "received") >= (BYTES / 16) as u64, "{to_vehicle:?}");
}

#[test]
fn dropped_chunks_leave_gaps_of_whole_chunks() {
    let (sent, got, [_, to_vehicle]) = pass_through(&["--max-chunk-bytes", "10", "--drop", "0.3"]);
    let fraction = got.len() as f64 / sent.len() as f64;
    assert!((0.62..0.78).contains(&fraction), "kept {fraction}");
    let (received, dropped) = (get(&to_vehicle, "received"), get(&to_vehicle, "dropped"));
    assert!((0.25..0.35).contains(&(dropped as f64 / received as f64)), "{to_vehicle:?}");
    // What arrives is the sent stream with pieces cut out: a subsequence, in order.
    let mut rest = sent.iter();
    assert!(got.iter().all(|b| rest.any(|s| s == b)), "the bytes that arrive keep their order");
}

#[test]
fn bit_flips_change_one_bit_per_corrupted_byte_and_are_counted() {
    let (sent, got, [_, to_vehicle]) = pass_through(&["--bit-flip", "0.01"]);
    assert_eq!(got.len(), sent.len());
    let differing: Vec<u32> = sent.iter().zip(&got).map(|(a, b)| (a ^ b).count_ones()).collect();
    assert!(differing.iter().all(|&bits| bits <= 1));
    let flipped: u64 = differing.iter().map(|&b| u64::from(b)).sum();
    assert_eq!(flipped, get(&to_vehicle, "bits_flipped"), "{to_vehicle:?}");
    // Binomial(40 000, 0.01): mean 400, standard deviation 20.
    assert!((300..500).contains(&flipped), "{flipped}");
}

#[test]
fn reordered_chunks_land_after_later_ones() {
    let (sent, got, [_, to_vehicle]) =
        pass_through(&["--max-chunk-bytes", "20", "--reorder", "0.2", "--reorder-ms", "5"]);
    assert_eq!(got.len(), sent.len());
    assert_ne!(got, sent, "some chunks overtaken");
    let (mut a, mut b) = (got.clone(), sent.clone());
    a.sort_unstable();
    b.sort_unstable();
    assert_eq!(a, b, "the same bytes, in another order");
    assert!(get(&to_vehicle, "reordered") > 0);
}
