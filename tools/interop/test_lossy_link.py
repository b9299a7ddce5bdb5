"""The ground station through a lossy UDP link (tools' cyb-lossy-proxy: 20 % drop, 5 % duplication
and some reordering, both ways, seeded): a full parameter download and a 60-segment upload must end
exactly as they do on a clean link to the same vehicle.

The upload first reads the vehicle's limits by name (TRJ_MAX_TILT and others). One read (request out,
answer back) gets through with probability 0.8² = 0.64; the client tries 24 times, so a read fails
with probability 0.36^24 ≈ 2e-11 here (and 0.51^24 ≈ 1e-7 at 30 % loss, test_link_faults.py). With
the 5 attempts it used to make, 0.36^5 ≈ 0.6 % per read, which is how this test failed about one
run in 20 over its few reads."""

import subprocess

import pytest

from cli import ROOT, cyb, status
from conftest import Sitl, free_udp_port

PROXY = ROOT / "target" / "release" / "cyb-lossy-proxy"


def sixty_segment_mission(path):
    """A slow square spiral of 60 timed waypoints around (0, 0, 1) m ENU: one segment each."""
    lines = ['format_version = 1', 'name = "sixty"', 'env = "indoor"', 'shape = "spiral"', 'speed = "slow"',
             'start_m = [0.0, 0.0, 1.0]']
    for i in range(60):
        r = 0.2 + 0.01 * i
        x, y = [(r, 0.0), (0.0, r), (-r, 0.0), (0.0, -r)][i % 4]
        lines += ["", "[[waypoint]]", f"t_s = {1.5 * (i + 1):.1f}", f"position_m = [{x:.3f}, {y:.3f}, 1.0]"]
    lines[-1] = "position_m = [0.0, 0.0, 1.0]"
    path.write_text("\n".join(lines) + "\n")


@pytest.fixture
def two_links(tmp_path):
    """One vehicle, heard on a clean link and through the proxy."""
    clean_port, gcs_port = free_udp_port(), free_udp_port()
    assert PROXY.exists(), f"{PROXY} is missing: cargo build --release -p cyb-tools --bin cyb-lossy-proxy"
    proxy = subprocess.Popen(
        [str(PROXY), "--gcs", f"127.0.0.1:{gcs_port}", "--drop", "0.2", "--duplicate", "0.05",
         "--reorder", "0.1", "--reorder-ms", "15", "--delay-ms", "1", "--jitter-ms", "2", "--seed", "7"],
        stdout=subprocess.PIPE, text=True)
    line = proxy.stdout.readline()
    vehicle_side = line.split("vehicle-side ", 1)[1].split()[0]
    sitl = Sitl("--link", f"udpout:127.0.0.1:{clean_port}", "--link", f"udpout:{vehicle_side}")
    sitl.wait_line("cyb-sitl: vehicle")
    clean, lossy = f"udpin:127.0.0.1:{clean_port}", f"udpin:127.0.0.1:{gcs_port}"
    yield clean, lossy
    sitl.stop()
    proxy.terminate()
    proxy.wait(timeout=5)


def test_parameter_download_and_upload_through_a_lossy_link_match_the_clean_link(two_links, tmp_path):
    clean, lossy = two_links
    want = cyb(clean, "params", "list", "--json", check=0).json()
    got = cyb(lossy, "params", "list", "--json", check=0).json()
    assert got["params"] == want["params"] and len(want["params"]) >= 100
    assert got["stats"]["reads_sent"] > 0, "the proxy lost nothing: the test tests nothing"

    mission = tmp_path / "sixty.toml"
    sixty_segment_mission(mission)
    a = cyb(clean, "traj", "upload", str(mission), "--frame", "absolute", "--json", check=0).json()
    assert a["segments"] == 60 and a["result"] == "ACCEPTED" and a["vehicle_crc32"] == a["crc32"], a
    b = cyb(lossy, "traj", "upload", str(mission), "--frame", "absolute", "--json", check=0).json()
    assert b["result"] == "ACCEPTED" and b["vehicle_crc32"] == b["crc32"] == a["crc32"], b
    assert b["resends"] > 0, b
    s = status(clean)["trajectory"]
    assert (s["state"], s["id"], s["crc32"], s["segment_count"]) == ("loaded", b["id"], a["crc32"], 60), s
    link = status(lossy)["link"]
    assert 5 < link["loss_pct"] < 40, link
