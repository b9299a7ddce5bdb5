"""Link faults between `cyb` and a real `cyb-sitl run`, through tools' cyb-lossy-proxy (seeded).

One vehicle, heard on a clean UDP link (the reference) and through the proxy, either as datagrams
(UDP) or as a byte stream (TCP to the vehicle's `tcpin:`, serial-like: chunks dropped whole).

- 30 % loss both ways: a full parameter download equals the clean one, a set is confirmed with
  its exact value, a 60-segment upload is accepted with our CRC, and arm, disarm, takeoff and land
  are acknowledged. Why it cannot flake: one exchange (request out, answer back) gets through with
  probability 0.7² = 0.49; a read, set or command tries 24 times, so it fails with probability
  0.51^24 ≈ 1e-7, and a download retries a missing index until 20 rounds in a row bring nothing,
  each round of 16 reads empty with probability 0.51^16 ≈ 2e-5. The proxy is seeded, so a run
  sees the same drops for the same order of arrivals.
- Bit flips (1e-3 per byte both ways, a bit error rate of 1.25e-4) on top of 30 % loss: the same
  exact results. MAVLink 2's CRC-16 with the message's CRC_EXTRA catches every frame with 1, 2 or
  an odd number of flipped bits; tools/tests/corrupted_frames.rs measures the rest.
- A link cut mid-upload (the proxy killed): the upload ends with a timeout, and the vehicle keeps
  the trajectory it had, whole, and takes a new upload at once.
- A `cyb params load` (one parameter transaction) cut mid-way: nothing is applied, the whole table
  read over the clean link equals the one before; at 30 % loss a load applies every value.

Each test prints its rows of the figures table in docs/link.md, and the module the whole table
(pytest -s shows them).
"""

import os
import re
import signal
import subprocess
import time

import pytest

from cli import ROOT, cyb, status, wait_status
from conftest import Sitl, free_tcp_port, free_udp_port
from test_lossy_link import sixty_segment_mission

PROXY = ROOT / "target" / "release" / "cyb-lossy-proxy"
LOSS = "0.3"
FIGURES = []


class Proxy:
    """A running cyb-lossy-proxy; its final counter lines are parsed on stop."""

    def __init__(self, *args, stderr=None):
        assert PROXY.exists(), f"{PROXY} is missing: cargo build --release -p cyb-tools --bin cyb-lossy-proxy"
        self.proc = subprocess.Popen([str(PROXY), *args], stdout=subprocess.PIPE, stderr=stderr, text=True)
        self.start_line = self.proc.stdout.readline()
        assert self.start_line.startswith("cyb-lossy-proxy: "), self.start_line

    def word_after(self, word):
        return self.start_line.split(word + " ", 1)[1].split()[0]

    def stop(self, sig=signal.SIGTERM):
        """Stops the proxy; returns {direction: {counter: n}} (empty after SIGKILL)."""
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
        out, _ = self.proc.communicate(timeout=5)
        counters = {}
        for line in out.splitlines():
            direction, *fields = line.removeprefix("cyb-lossy-proxy: ").split()
            counters[direction] = {k: int(v) for k, v in (f.split("=") for f in fields)}
        return counters


@pytest.fixture(scope="module", autouse=True)
def figures_table():
    """After the module: the rows gathered by the tests, as docs/link.md shows them."""
    yield
    if FIGURES:
        print("\n| link | impairment | operation | attempts / retries | time [s] | result |")
        print("|---|---|---|---|---:|---|")
        print("\n".join(FIGURES))


@pytest.fixture(scope="module")
def vehicle():
    """One SITL: a clean udpout link, a udpout link for a datagram proxy, and a tcpin server."""
    clean_port, proxy_port, tcp_port = free_udp_port(), free_udp_port(), free_tcp_port()
    sitl = Sitl("--link", f"udpout:127.0.0.1:{clean_port}", "--link", f"udpout:127.0.0.1:{proxy_port}",
                "--link", f"tcpin:127.0.0.1:{tcp_port}")
    sitl.wait_line("cyb-sitl: vehicle")
    clean = f"udpin:127.0.0.1:{clean_port}"
    wait_status(clean, lambda s: s["system_status"] == "standby", 20, "ready")
    yield {"clean": clean, "proxy_port": proxy_port, "tcp_port": tcp_port}
    sitl.stop()


def start_proxy(vehicle, mode, *impairment, seed=7, stderr=None):
    """A proxy in `mode` ("datagram" or "stream") in front of `vehicle`, and the GCS link string."""
    if mode == "stream":
        p = Proxy("--stream", "--vehicle", f"127.0.0.1:{vehicle['tcp_port']}", "--seed", str(seed), *impairment)
        return p, f"tcpout:{p.word_after('listen')}"
    # The vehicle's udpout already targets proxy_port: the proxy's vehicle side binds it.
    gcs_port = free_udp_port()
    p = Proxy("--vehicle-side", f"127.0.0.1:{vehicle['proxy_port']}", "--gcs", f"127.0.0.1:{gcs_port}",
              "--seed", str(seed), *impairment, stderr=stderr)
    return p, f"udpin:127.0.0.1:{gcs_port}"


def timed(link, *args, timeout=60):
    t0 = time.monotonic()
    r = cyb(link, *args, "--json", timeout=timeout)
    return r, time.monotonic() - t0


def record(mode, impairment, operation, retries, seconds, result):
    row = f"| {mode} | {impairment} | {operation} | {retries} | {seconds:.2f} | {result} |"
    FIGURES.append(row)
    print(row)


def check_params_set_upload(link, clean, mode, label, tmp_path, value):
    """The download, a set and an upload through `link`, each checked against the clean link."""
    want = cyb(clean, "params", "list", "--json", check=0).json()["params"]
    r, s = timed(link, "params", "list")
    assert r.code == 0, r
    got = r.json()
    assert got["params"] == want and len(want) >= 100, "a value differs from the clean download"
    record(mode, label, "params list", f"{got['stats']['reads_sent']} reads", s, f"{len(want)} values, exact")

    r, s = timed(link, "params", "set", "MIS_TAKEOFF_ALT", str(value))
    assert r.code == 0, r
    assert r.json()["value"] == value, r
    (echo,) = cyb(clean, "params", "get", "MIS_TAKEOFF_ALT", "--json", check=0).json()["params"]
    assert echo["value"] == value, echo
    record(mode, label, "params set", f"{r.json()['attempts']} attempts", s, "confirmed, exact")

    mission = tmp_path / "sixty.toml"
    sixty_segment_mission(mission)
    r, s = timed(link, "traj", "upload", str(mission), "--frame", "absolute")
    assert r.code == 0, r
    up = r.json()
    assert up["result"] == "ACCEPTED" and up["vehicle_crc32"] == up["crc32"] and up["segments"] == 60, up
    t = status(clean)["trajectory"]
    assert (t["state"], t["id"], t["crc32"], t["segment_count"]) == ("loaded", up["id"], up["crc32"], 60), t
    record(mode, label, "traj upload (60 segments)", f"{up['resends']} resends", s, "ACCEPTED, CRC equal")


def command(link, mode, label, *args):
    r, s = timed(link, *args)
    assert r.code == 0, r
    c = r.json()
    assert c["result"] == "ACCEPTED", c
    record(mode, label, " ".join(args), f"{c['attempts']} attempts", s, "ACCEPTED")


@pytest.mark.parametrize("mode", ["datagram", "stream"])
def test_thirty_percent_loss_every_exchange_completes_exactly(vehicle, mode, tmp_path):
    clean = vehicle["clean"]
    proxy, link = start_proxy(vehicle, mode, "--drop", LOSS, seed=11)
    label = "30 % loss"
    try:
        check_params_set_upload(link, clean, mode, label, tmp_path, 1.25 if mode == "stream" else 1.5)
        command(link, mode, label, "arm")
        command(link, mode, label, "disarm")
        command(link, mode, label, "arm")
        command(link, mode, label, "takeoff", "1.0")
        wait_status(clean, lambda s: s["phase"] == "hover", 20, "hovering after takeoff")
        command(link, mode, label, "land")
        wait_status(clean, lambda s: not s["armed"], 30, "disarmed after landing")
    finally:
        counters = proxy.stop()
    for direction in ("vehicle->gcs", "gcs->vehicle"):
        c = counters[direction]
        assert 0.25 < c["dropped"] / c["received"] < 0.35, (direction, c)


@pytest.mark.parametrize("mode", ["datagram", "stream"])
def test_bit_flips_and_loss_never_give_a_wrong_value(vehicle, mode, tmp_path):
    clean = vehicle["clean"]
    proxy, link = start_proxy(vehicle, mode, "--drop", LOSS, "--bit-flip", "1e-3", seed=23)
    label = "30 % loss + 1e-3 flips/byte"
    try:
        check_params_set_upload(link, clean, mode, label, tmp_path, 1.75 if mode == "stream" else 2.0)
    finally:
        counters = proxy.stop()
    corrupted = sum(c["corrupted"] for c in counters.values())
    assert corrupted > 10, f"too few corrupted units for the test to test anything: {counters}"
    units = sum(c["delivered"] for c in counters.values())
    record(mode, label, "units delivered corrupted", "", 0.0, f"{corrupted} of {units}, none taken as a value")


def test_an_upload_cut_by_the_link_leaves_the_old_trajectory(vehicle, tmp_path):
    clean = vehicle["clean"]
    old = tmp_path / "old.toml"
    sixty_segment_mission(old)
    a = cyb(clean, "traj", "upload", str(old), "--frame", "absolute", "--json", check=0).json()
    assert a["result"] == "ACCEPTED", a
    new = tmp_path / "new.toml"
    # Another trajectory: the same waypoints 10 cm higher, so another CRC.
    new.write_text(old.read_text().replace(", 1.0]", ", 1.1]"))
    # 10 ms each way: the 60 segments take well over a second, so the cut below lands mid-upload.
    proxy, link = start_proxy(vehicle, "datagram", "--drop", LOSS, "--delay-ms", "10", "--stats-every-s", "0.05",
                              seed=5, stderr=subprocess.PIPE)
    t0 = time.monotonic()
    upload = subprocess.Popen(
        [str(ROOT / "target" / "release" / "cyb"), "--link", link, "traj", "upload", str(new), "--frame",
         "absolute", "--json"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # The cut: once 30 frames went to the vehicle (the limits read, the BEGIN, some 20 segments).
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline:
        line = proxy.proc.stderr.readline()
        if line.startswith("cyb-lossy-proxy: gcs->vehicle") and int(line.split("received=")[1].split()[0]) >= 30:
            break
    assert upload.poll() is None, "the upload ended before the cut: the test tests nothing"
    counters = proxy.stop()  # the link goes dead: nothing more is forwarded
    out, err = upload.communicate(timeout=30)
    elapsed = time.monotonic() - t0
    assert counters["gcs->vehicle"]["delivered"] >= 10, f"the vehicle got too little of the upload: {counters}"
    assert upload.returncode != 0, out
    assert "trajectory upload" in err and "no answer from the vehicle" in err, err
    record("datagram", "cut mid-upload", "traj upload", f"{counters['gcs->vehicle']['delivered']} frames in",
           elapsed, "timeout; old trajectory kept")
    t = status(clean)["trajectory"]
    assert (t["state"], t["id"], t["crc32"], t["segment_count"]) == ("loaded", a["id"], a["crc32"], 60), t
    b = cyb(clean, "traj", "upload", str(new), "--frame", "absolute", "--json", check=0).json()
    assert b["result"] == "ACCEPTED" and b["crc32"] != a["crc32"], b
    assert status(clean)["trajectory"]["crc32"] == b["crc32"]


LOAD = {"MIS_TAKEOFF_SPD": 0.8, "MIS_LAND_SPD": 0.6, "MIS_TRANSFER_SPD": 1.2, "MIS_START_TOL": 0.35,
        "TRJ_THRUST_FRAC": 0.85, "FS_EST_TIMEOUT": 0.2, "FS_LINK_TIMEOUT": 6.0, "TRJ_RATE_FRAC": 1.5}


def full_table(link):
    return {p["name"]: p["value"] for p in cyb(link, "params", "list", "--json", check=0).json()["params"]}


def test_a_params_load_cut_by_the_link_leaves_the_vehicle_table_exactly_as_it_was(vehicle, tmp_path):
    """A load is one parameter transaction: cut part way through the sets, the vehicle applies
    none of them (they were staged), and its whole table, read over the clean link, is unchanged.
    """
    clean = vehicle["clean"]
    old = full_table(clean)
    assert all(abs(old[k] - v) > 1e-3 for k, v in LOAD.items()), "the file must change every value"
    f = tmp_path / "load.toml"
    f.write_text("".join(f"{k} = {v}\n" for k, v in LOAD.items()))
    # 150 ms each way, nothing lost: the download, the cancel and the start take about 1.5 s,
    # every set 0.3 s, so 2.7 s in about four of the eight values are staged (measured: a cut at
    # 1.8 s stopped at the second).
    proxy, link = start_proxy(vehicle, "datagram", "--delay-ms", "150", seed=3)
    t0 = time.monotonic()
    load = subprocess.Popen([str(ROOT / "target" / "release" / "cyb"), "--link", link, "params", "load", str(f)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(2.7)
    assert load.poll() is None, "the load ended before the cut: the test tests nothing"
    counters = proxy.stop()
    out, err = load.communicate(timeout=30)
    elapsed = time.monotonic() - t0
    assert load.returncode == 3, (out, err)
    m = re.search(r"nothing changed on the vehicle: the load stopped at (\S+) .* before the commit", err)
    assert m, err
    assert list(LOAD).index(m[1]) >= 2, f"cut before two values were staged: {err}"
    assert full_table(clean) == old, "a value changed: the load was half applied"
    record("datagram", "cut mid-load", f"params load ({len(LOAD)} values)",
           f"cut at {m[1]}, {counters['gcs->vehicle']['delivered']} frames in", elapsed,
           "timeout; nothing applied (whole table equal)")
    # Loading again on a working link applies all of it, at once.
    r = cyb(clean, "params", "load", str(f), "--json", check=0).json()
    assert r["transaction"] and sorted(r["written"]) == sorted(LOAD), r
    assert cyb(clean, "params", "diff", str(f), "--json", check=0).json()["differences"] == []
    cyb(clean, "params", "load", str(write_table(tmp_path, old, LOAD)), check=0)


def write_table(tmp_path, values, names):
    """A file of `values` for `names`."""
    f = tmp_path / "restore.toml"
    f.write_text("".join(f"{k} = {values[k]!r}\n" for k in names))
    return f


def test_a_params_load_at_thirty_percent_loss_applies_every_value(vehicle, tmp_path):
    clean = vehicle["clean"]
    old = full_table(clean)
    f = tmp_path / "load.toml"
    f.write_text("".join(f"{k} = {v}\n" for k, v in LOAD.items()))
    proxy, link = start_proxy(vehicle, "datagram", "--drop", LOSS, seed=11)
    try:
        r, s = timed(link, "params", "load", str(f), timeout=120)
    finally:
        proxy.stop()
    got = r.json()
    assert got["transaction"] and sorted(got["written"]) == sorted(LOAD), got
    now = full_table(clean)
    assert {k: now[k] for k in LOAD} == pytest.approx(LOAD, abs=1e-6)
    assert {k: v for k, v in now.items() if k not in LOAD} == {k: v for k, v in old.items() if k not in LOAD}
    record("datagram", "30 % loss", f"params load ({len(LOAD)} values)", "transaction", s,
           "committed, every value equal")
    cyb(clean, "params", "load", str(write_table(tmp_path, old, LOAD)), check=0)
