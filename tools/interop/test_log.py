"""Flight logs end to end: `cyb record` against the real `cyb-sitl run` while `cyb` flies the
Split-S, read back by independent readers: the Python `mcap` package (every channel, every CRC
checked), `mcap-protobuf-support` for the Foxglove protobuf channels (their schemas recognised by
name), and pymavlink for the raw MAVLink frames. Then a recorder killed with SIGKILL: the file
keeps all but about the last second, and `cyb log recover` rewrites it whole."""

import json
import os
import signal
import subprocess
import time

import pytest
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory
from pymavlink.dialects.v20 import cybflight as mavlink

from cli import CYB, ROOT, cyb, wait_status
from conftest import Sitl, free_udp_port

SPLIT_S = ROOT / "missions" / "data" / "indoor_splits_mid.toml"
FOXGLOVE = {"/vehicle/pose": "foxglove.PoseInFrame", "/tf": "foxglove.FrameTransform",
            "/reference/pose": "foxglove.PoseInFrame", "/log": "foxglove.Log"}
JSON = {"/controller": "CYB_CONTROLLER_STATUS", "/estimator": "CYB_ESTIMATOR_STATUS",
        "/motors/commands": "ACTUATOR_OUTPUT_STATUS", "/params": "PARAM_VALUE", "/heartbeat": "HEARTBEAT"}


@pytest.fixture
def link(tmp_path):
    # The vehicle listens and answers every ground station it hears, so the recorder and the
    # commands can talk to it at the same time.
    port = free_udp_port()
    sitl = Sitl("--link", f"udpin:127.0.0.1:{port}", "--param-file", str(tmp_path / "vehicle.params"))
    sitl.wait_line("cyb-sitl: vehicle")
    link = f"udpout:127.0.0.1:{port}"
    wait_status(link, lambda s: s["system_status"] == "standby", 20, "estimator ready")
    yield link, sitl
    sitl.stop()


def rotate_wxyz(q, v):
    """`v` rotated by the unit quaternion `q` = (w, x, y, z)."""
    w, x, y, z = q
    vx, vy, vz = v
    # v' = v + 2 w (u × v) + 2 u × (u × v), u = (x, y, z)
    cx, cy, cz = y * vz - z * vy, z * vx - x * vz, x * vy - y * vx
    ccx, ccy, ccz = y * cz - z * cy, z * cx - x * cz, x * cy - y * cx
    return (vx + 2 * (w * cx + ccx), vy + 2 * (w * cy + ccy), vz + 2 * (w * cz + ccz))


def rotate(q, v):
    return rotate_wxyz((q.w, q.x, q.y, q.z), v)


def record(link, path):
    return subprocess.Popen([str(CYB), "--link", link, "--json", "record", "-o", str(path)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def wait_file(path, timeout=10.0):
    """Until the recorder has written its first chunks."""
    deadline = time.time() + timeout
    while time.time() < deadline and (not path.exists() or path.stat().st_size < 1000):
        time.sleep(0.1)
    assert path.exists() and path.stat().st_size >= 1000, f"{path} was not written to"


def record_a_split_s(link, log):
    """`cyb record` to `log` while `cyb` arms, takes off, uploads and flies the Split-S, and lands;
    returns the recorder's standard output."""
    rec = record(link, log)
    try:
        wait_file(log)
        cyb(link, "arm", check=0)
        cyb(link, "takeoff", "1.0", "--wait", check=0)
        cyb(link, "traj", "upload", str(SPLIT_S), "--frame", "relative", check=0)
        cyb(link, "fly", "--wait", timeout=90, check=0)
        cyb(link, "land", "--wait", timeout=60, check=0)
    finally:
        rec.send_signal(signal.SIGINT)
        out, err = rec.communicate(timeout=20)
    assert rec.returncode == 0, (out, err)
    return out


def test_a_split_s_flight_log_reads_in_independent_readers(link, tmp_path):
    link, _ = link
    log = tmp_path / "splits.mcap"
    out = record_a_split_s(link, log)
    report = json.loads(out.strip().splitlines()[-1])
    assert report["frames"] > 5000 and report["missed"] == 0, report

    with open(log, "rb") as f:
        reader = make_reader(f, validate_crcs=True, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        assert summary is not None and summary.statistics.message_count > report["frames"], "a summary"
        topics = {c.topic: c for c in summary.channels.values()}
        schemas = {s.id: s for s in summary.schemas.values()}
        for topic, name in {**FOXGLOVE, **JSON}.items():
            assert topic in topics, f"{topic} missing; channels {sorted(topics)}"
            s = schemas[topics[topic].schema_id]
            assert s.name == name, (topic, s.name)
            assert s.encoding == ("protobuf" if topic in FOXGLOVE else "jsonschema"), (topic, s.encoding)
        assert topics["/mavlink"].message_encoding == "mavlink" and topics["/mavlink"].schema_id == 0
        counts = summary.statistics.channel_message_counts
        assert counts[topics["/mavlink"].id] == report["frames"]
        for topic in list(FOXGLOVE) + list(JSON):
            assert counts[topics[topic].id] > 0, topic

        meta = {m.name: m.metadata for m in reader.iter_metadata()}
        assert int(meta["cyb.vehicle"]["system_id"]) == 1, meta
        assert float(meta["cyb.parameters"]["MPC_W_CONTOUR"]) > 0 and len(meta["cyb.parameters"]) > 100

        # Every channel reads, with CRCs checked; the protobuf ones decode through the Foxglove
        # descriptors the file carries.
        decoded = {}
        poses = {}
        for schema, channel, message, proto in reader.iter_decoded_messages(topics=list(FOXGLOVE)):
            decoded[channel.topic] = decoded.get(channel.topic, 0) + 1
            if channel.topic == "/vehicle/pose":
                assert proto.frame_id == "world"
                poses[message.log_time] = proto.pose
        parser = mavlink.MAVLink(None)
        names = {}
        positions, attitude, checked = {}, None, 0
        for schema, channel, message in reader.iter_messages(topics=list(JSON) + ["/mavlink"]):
            if channel.topic == "/mavlink":
                m = parser.parse_char(message.data)
                assert m is not None, f"a frame pymavlink does not parse: {message.data.hex()}"
                names[m.get_type()] = names.get(m.get_type(), 0) + 1
                if m.get_type() == "ATTITUDE_QUATERNION":
                    attitude = m
                elif m.get_type() == "LOCAL_POSITION_NED" and message.log_time in poses and attitude:
                    # The pose is the same position in ENU, and the same attitude: rotating the
                    # body's forward (FLU x) by it gives NED forward (FRD x) as ENU.
                    p = poses[message.log_time]
                    assert (p.position.x, p.position.y, p.position.z) == pytest.approx((m.y, m.x, -m.z), abs=1e-5)
                    fwd_enu = rotate(p.orientation, (1.0, 0.0, 0.0))
                    fwd_ned = rotate_wxyz((attitude.q1, attitude.q2, attitude.q3, attitude.q4), (1.0, 0.0, 0.0))
                    assert fwd_enu == pytest.approx((fwd_ned[1], fwd_ned[0], -fwd_ned[2]), abs=1e-4)
                    checked += 1
                    positions[message.log_time] = -m.z
            else:
                fields = json.loads(message.data)
                assert isinstance(fields, dict) and fields, channel.topic
        assert set(decoded) == set(FOXGLOVE), decoded
        assert checked > 300, f"{checked} poses matched to their frames"
        assert max(positions.values()) > 0.8, "the pose's height is up, in metres"
        for n in ["HEARTBEAT", "LOCAL_POSITION_NED", "ATTITUDE_QUATERNION", "CYB_CONTROLLER_STATUS"]:
            assert names.get(n, 0) > 0, (n, sorted(names))
        assert sum(names.values()) == report["frames"], "every raw frame parses"

    info = cyb(None, "log", "info", str(log), "--json", check=0).json()
    assert info["closed"] and info["frames"] == report["frames"], info

    # The summary's tracking figures, against the same computed here from the decoded JSON
    # channels: the error while the trajectory is active.
    summary = cyb(None, "log", "summary", str(log), "--json", check=0).json()
    active, errors = False, []
    with open(log, "rb") as f:
        for _, channel, message in make_reader(f).iter_messages(topics=["/trajectory/progress", "/controller"]):
            fields = json.loads(message.data)
            if channel.topic == "/trajectory/progress":
                active = "ACTIVE" in str(fields["state"]).upper() or fields["state"] == 2
            elif active:
                errors.append(fields["tracking_error"])
    assert errors, "controller status while the trajectory was active"
    rms = (sum(e * e for e in errors) / len(errors)) ** 0.5
    t = summary["tracking_m"]
    assert t["samples"] == len(errors) and abs(t["rms"] - rms) < 1e-6 * max(rms, 1e-9), (t, rms)
    assert abs(t["max"] - max(errors)) < 1e-6, (t, max(errors))
    assert 0.0 < t["rms"] < 0.1, t
    assert 14.0 < summary["trajectory_s"] < 18.0, summary  # the Split-S lasts 16 s
    assert summary["max_speed_mps"] > 5.0, summary

    # Replay is deterministic: the log sent again at 4× (`cyb replay --to`), recorded by a second
    # `cyb record` listening for it, has the same summary as the live flight.
    port = free_udp_port()
    again = tmp_path / "replayed.mcap"
    rec = subprocess.Popen([str(CYB), "--link", f"udpin:127.0.0.1:{port}", "--json", "record", "-o", str(again)],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        time.sleep(0.5)
        played = cyb(None, "replay", str(log), "--to", f"udpout:127.0.0.1:{port}", "--speed", "4", "--json",
                     timeout=60, check=0).json()
        assert played["frames"] == report["frames"] and played["unsent"] == 0, played
        assert played["elapsed_s"] < summary["duration_s"] / 4 + 2.0, (played, summary["duration_s"])
        time.sleep(1.0)
    finally:
        rec.send_signal(signal.SIGINT)
        out, err = rec.communicate(timeout=20)
    assert rec.returncode == 0, (out, err)
    replayed = cyb(None, "log", "summary", str(again), "--json", check=0).json()
    for key in ["tracking_m", "solve_time_us", "iterations", "saturation_pct", "max_speed_mps",
                "position_rejected", "baro_rejected", "mag_rejected"]:
        assert replayed[key] == summary[key], (key, replayed[key], summary[key])
    assert replayed["trajectory_s"] * 4 == pytest.approx(summary["trajectory_s"], rel=0.05), (replayed, summary)


def test_a_recorder_killed_with_sigkill_loses_at_most_about_a_second_and_recovers(link, tmp_path):
    link, sitl = link
    log = tmp_path / "killed.mcap"
    rec = record(link, log)
    wait_file(log)
    time.sleep(4.0)
    killed_ns = time.time_ns()
    os.kill(rec.pid, signal.SIGKILL)
    rec.wait(timeout=5)

    info = cyb(None, "log", "info", str(log), "--json", check=0).json()
    assert not info["closed"], "a killed recorder writes no summary"
    assert info["frames"] > 500, info
    lost_s = (killed_ns - info["last_ns"]) * 1e-9
    assert lost_s < 1.5, f"the newest frame kept is {lost_s:.2f} s before the kill"

    # With the traffic stopped (the vehicle paused), the writer's tick still closes the chunk:
    # everything up to the pause is kept, though the recorder is killed 2 s after it.
    quiet = tmp_path / "quiet.mcap"
    rec = record(link, quiet)
    wait_file(quiet)
    time.sleep(2.0)
    os.kill(sitl.proc.pid, signal.SIGSTOP)
    paused_ns = time.time_ns()
    try:
        time.sleep(2.0)
        os.kill(rec.pid, signal.SIGKILL)
        rec.wait(timeout=5)
    finally:
        os.kill(sitl.proc.pid, signal.SIGCONT)
    q = cyb(None, "log", "info", str(quiet), "--json", check=0).json()
    assert (paused_ns - q["last_ns"]) * 1e-9 < 0.3, f"frames before the pause lost: {q}"

    fixed = cyb(None, "log", "recover", str(log), "--json", check=0).json()
    assert fixed["messages"] >= info["frames"], fixed
    assert (tmp_path / "killed.mcap.orig").exists()
    with open(log, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        summary = reader.get_summary()
        assert summary is not None, "the recovered file has a summary"
        frames = sum(1 for _ in reader.iter_messages(topics=["/mavlink"]))
    assert frames == info["frames"]
    again = cyb(None, "log", "info", str(log), "--json", check=0).json()
    assert again["closed"] and again["frames"] == info["frames"], again
