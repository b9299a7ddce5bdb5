"""Flights in Rerun end to end, read back by the `rerun-sdk` Python package at the crate's version
(its `rerun` CLI and its RRD reader), so nothing here shares code with `cyb`.

- `cyb log rerun LOG --save OUT.rrd` on a real Split-S log of `cyb record` against `cyb-sitl run`:
  one pose per LOCAL_POSITION_NED after the first attitude, at the log's times and in ENU, the
  plots, the reference and executed paths, the world's axes.
- `cyb sim --rerun URL` in tmux, streaming to the `rerun` CLI as a headless gRPC server that saves
  what it receives (`rerun --save FILE --bind 127.0.0.1 --port P`): the live recording holds the poses and the plan
  of an upload, and the same entities as the export of the TUI's own flight log.
- `cyb sim --rerun` to a port where nothing listens: the TUI runs and quits as usual and says the
  viewer did not take the data.
"""

import json
import math
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pyarrow as pa
import pytest
from mcap.reader import make_reader
from pymavlink.dialects.v20 import cybflight as mavlink
from rerun.experimental import RrdReader

from cli import CYB, ROOT, cyb
from conftest import free_tcp_port
from test_log import link, record_a_split_s  # noqa: F401 (`link` is the SITL fixture)
from test_tui import SESSION, keys, open_and_filter, screen, tmux, wait_screen

# The rerun-sdk's CLI, beside this Python.
RERUN = Path(sys.executable).parent / "rerun"
# The rerun CLI sends no usage data where CI is set.
RERUN_ENV = {**os.environ, "CI": "true"}


@pytest.fixture(autouse=True)
def built_with_rerun(tmp_path):
    """A cyb without Rerun fails these tests, saying how to build one."""
    r = cyb(None, "log", "rerun", str(tmp_path / "none.mcap"), "--save", str(tmp_path / "none.rrd"))
    assert "without the `rerun` feature" not in r.err, r.err


class Recording:
    """An .rrd file's chunks by entity path, read by the rerun-sdk."""

    def __init__(self, path):
        self.chunks = {}
        for c in RrdReader(str(path)).stream().to_chunks():
            self.chunks.setdefault(c.entity_path, []).append((c.is_static, c.to_record_batch()))

    def entities(self):
        return {e for e in self.chunks if not e.startswith("/__")}

    def table(self, entity, static=False):
        batches = [b for s, b in self.chunks.get(entity, []) if s == static]
        assert batches, f"no {'static' if static else 'temporal'} data at {entity}; entities {sorted(self.chunks)}"
        t = pa.Table.from_batches(batches[:1]) if len(batches) == 1 else pa.concat_tables(
            [pa.Table.from_batches([b]) for b in batches], promote_options="default")
        return t.sort_by("log_time") if not static else t

    def column(self, entity, name, static=False):
        t = self.table(entity, static)
        assert name in t.column_names, (entity, t.column_names)
        return t.column(name).to_pylist()

    def times_ns(self, entity):
        return self.table(entity).column("log_time").cast(pa.int64()).to_pylist()


def mavlink_of(log):
    """(log time, message) of every raw frame of the log, parsed by pymavlink."""
    parser, out = mavlink.MAVLink(None), []
    with open(log, "rb") as f:
        for _, _, m in make_reader(f).iter_messages(topics=["/mavlink"]):
            msg = parser.parse_char(m.data)
            if msg is not None:
                out.append((m.log_time, msg))
    return out


def expected_poses(messages):
    """(log time, ENU position) of each LOCAL_POSITION_NED after the first finite attitude."""
    attitude, poses = False, []
    for t, m in messages:
        if m.get_type() == "ATTITUDE_QUATERNION" and all(math.isfinite(q) for q in (m.q1, m.q2, m.q3, m.q4)):
            attitude = True
        elif m.get_type() == "LOCAL_POSITION_NED" and attitude and all(math.isfinite(v) for v in (m.x, m.y, m.z)):
            poses.append((t, (m.y, m.x, -m.z)))
    return poses


def flat(points):
    return [x for p in points for x in p]


def verify(rrd):
    r = subprocess.run([str(RERUN), "rrd", "verify", str(rrd)], capture_output=True, text=True, env=RERUN_ENV,
                       timeout=60)
    assert r.returncode == 0, (r.stdout, r.stderr)


def test_a_split_s_log_in_rerun_has_its_poses_paths_and_plots(link, tmp_path):
    link, _ = link
    log, rrd = tmp_path / "splits.mcap", tmp_path / "splits.rrd"
    record_a_split_s(link, log)

    started = time.time()
    report = cyb(None, "log", "rerun", str(log), "--save", str(rrd), "--json", check=0).json()
    export_s = time.time() - started
    messages = mavlink_of(log)
    poses = expected_poses(messages)
    assert report["frames"] == len(messages) and report["poses"] == len(poses) > 500, (report, len(poses))
    assert report["bytes"] == rrd.stat().st_size > 0, report
    print(f"\n  {len(messages)} frames → {rrd.stat().st_size / 1e6:.2f} MB .rrd in {export_s:.1f} s")
    verify(rrd)
    r = Recording(rrd)

    # The world is ENU, Z up.
    assert r.column("/world", "ViewCoordinates:xyz", static=True), "the world's view coordinates"
    # One pose per position after the first attitude, at its log time, the position in ENU.
    assert r.times_ns("/world/vehicle") == [t for t, _ in poses]
    translations = [p[0] for p in r.column("/world/vehicle", "Transform3D:translation")]
    assert flat(translations) == pytest.approx(flat(p for _, p in poses), abs=1e-4)
    quats = [q[0] for q in r.column("/world/vehicle", "Transform3D:quaternion")]
    assert len(quats) == len(poses) and all(abs(math.hypot(*q) - 1.0) < 1e-3 for q in quats)
    assert "flight_time" in r.table("/world/vehicle").column_names, "the second timeline"
    assert r.column("/world/vehicle/body", "Boxes3D:half_sizes", static=True)

    # The plots: one tracking error per controller status, small while flying; solve time,
    # iterations, speed (the Split-S is fast), each motor's command in [0, 1].
    statuses = [m for _, m in messages if m.get_type() == "CYB_CONTROLLER_STATUS"]
    tracking = [v[0] for v in r.column("/plots/tracking_error_m", "Scalars:scalars")]
    expected = [m.tracking_error for m in statuses if math.isfinite(m.tracking_error)]
    assert len(expected) > 100 and tracking == pytest.approx(expected, abs=1e-6)
    assert 0.0 < max(tracking) < 1.0, max(tracking)
    assert len(r.column("/plots/iterations", "Scalars:scalars")) == len(statuses)
    # Solve times only where measured (the geometric controller flying here reports 0).
    measured = [m.solve_time_us for m in statuses if m.solve_time_us > 0]
    solve = [v[0] for v in r.column("/plots/solve_time_us", "Scalars:scalars")] if measured else []
    assert solve == measured and ("/plots/solve_time_us" in r.entities()) == bool(measured)
    speeds = [v[0] for v in r.column("/plots/speed_mps", "Scalars:scalars")]
    fastest = max(math.sqrt(m.vx ** 2 + m.vy ** 2 + m.vz ** 2) for _, m in messages
                  if m.get_type() == "LOCAL_POSITION_NED")
    assert max(speeds) == pytest.approx(fastest, rel=1e-5) and 5.0 < fastest < 30.0, (max(speeds), fastest)
    for i in range(4):
        commands = [v[0] for v in r.column(f"/plots/motor_command/{i}", "Scalars:scalars")]
        assert commands and all(0.0 <= c <= 1.0 for c in commands), i

    # The paths: the reference flown and the executed path, both spanning the Split-S, the
    # executed one coloured segment by segment.
    reference = r.column("/world/path/reference", "LineStrips3D:strips")[-1][0]
    executed = r.column("/world/path/executed", "LineStrips3D:strips")[-1]
    colours = r.column("/world/path/executed", "LineStrips3D:colors")[-1]
    assert len(reference) > 100 and len(executed) > 100 and len(colours) == len(executed), (
        len(reference), len(executed))
    for path in (reference, [s[0] for s in executed]):
        span = max(math.dist(a, b) for a in path[:: max(1, len(path) // 50)] for b in path[:: max(1, len(path) // 50)])
        assert span > 5.0, span
    assert len(set(colours)) > 10, "coloured by speed"
    # Scrubbing: the path is logged as it grew, not once at the end.
    assert len(r.times_ns("/world/path/executed")) > 20


def test_bad_files_get_clear_errors(tmp_path):
    missing = tmp_path / "missing.mcap"
    r = cyb(None, "log", "rerun", str(missing), "--save", str(tmp_path / "x.rrd"), check=2)
    assert str(missing) in r.err, r
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not an mcap file at all")
    r = cyb(None, "log", "rerun", str(junk), "--save", str(tmp_path / "x.rrd"), check=2)
    assert str(junk) in r.err, r
    assert not (tmp_path / "x.rrd").exists(), "nothing written for a bad log"


def wait_port(port, timeout=20.0):
    deadline = time.time() + timeout
    while time.time() < deadline:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.2)
    raise AssertionError(f"nothing listens on {port}")


def test_cyb_sim_streams_live_to_a_headless_rerun_the_same_entities_as_its_log(tmp_path):
    port = free_tcp_port()
    live, log, exported = tmp_path / "live.rrd", tmp_path / "tui.mcap", tmp_path / "tui.rrd"
    server = subprocess.Popen([str(RERUN), "--save", str(live), "--bind", "127.0.0.1", "--port", str(port)], env=RERUN_ENV,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        wait_port(port)
        url = f"rerun+http://127.0.0.1:{port}/proxy"
        tmux("new-session", "-d", "-s", SESSION, "-x", "200", "-y", "55", "-c", str(ROOT),
             f"{CYB} sim --rerun {url} --record {log}; echo CYB-EXITED rc=$?; sleep 60")
        wait_screen("phase disarmed", 20, "the TUI on the simulated vehicle")
        wait_screen("state healthy", 20, "the estimator ready")
        keys("a", "y")
        wait_screen("ARMED", 5, "armed")
        keys("t", "y")
        wait_screen("phase hover", 20, "hovering after the takeoff")
        open_and_filter("m", "7 Trajectory", "indoor_splits_mid")
        keys("Enter")
        wait_screen("feasible against the vehicle's limits", 10, "the Split-S loaded and checked")
        keys("u")
        wait_screen("uploaded: id", 10, "the Split-S uploaded")
        time.sleep(2.0)
        keys("q", "y")
        s = wait_screen("CYB-EXITED rc=0", 15, "quit")
        assert "messages streamed to" in s and url in s, s
    finally:
        tmux("kill-server", check=False)
        server.send_signal(signal.SIGINT)
        try:
            server.wait(timeout=10)
        except subprocess.TimeoutExpired:
            server.kill()
    # `rerun --save` streams to disk and, stopped by Ctrl-C, leaves no footer (`rrd verify` wants
    # one), so the live file is read by the reader's whole-file scan.
    r = Recording(live)
    poses = len(r.times_ns("/world/vehicle"))
    assert poses > 100, poses
    plan = r.column("/world/path/plan", "LineStrips3D:strips")[-1][0]
    assert len(plan) > 100, len(plan)
    assert r.column("/plots/tracking_error_m", "Scalars:scalars")

    # The TUI's own log of the same session, exported: the same entities, about as many poses.
    cyb(None, "log", "rerun", str(log), "--save", str(exported), "--json", check=0)
    verify(exported)
    e = Recording(exported)
    assert r.entities() == e.entities(), (sorted(r.entities() ^ e.entities()))
    assert abs(len(e.times_ns("/world/vehicle")) - poses) < 0.1 * poses, (len(e.times_ns("/world/vehicle")), poses)
    # The plan is the same path in both.
    assert flat(e.column("/world/path/plan", "LineStrips3D:strips")[-1][0]) == pytest.approx(flat(plan), abs=1e-4)


def test_a_viewer_that_is_not_there_is_an_outcome_not_a_hang(tmp_path):
    url = f"rerun+http://127.0.0.1:{free_tcp_port()}/proxy"
    tmux("new-session", "-d", "-s", SESSION, "-x", "200", "-y", "55", "-c", str(ROOT),
         f"{CYB} sim --rerun {url}; echo CYB-EXITED rc=$?; sleep 60")
    try:
        wait_screen("phase disarmed", 20, "the TUI runs without a viewer")
        time.sleep(2.0)
        started = time.time()
        keys("q")
        s = wait_screen("CYB-EXITED rc=0", 15, "quit")
        assert time.time() - started < 8.0, "quitting waited too long for the viewer"
        assert "did not take" in s and url in s, s
    finally:
        tmux("kill-server", check=False)
