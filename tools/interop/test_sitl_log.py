"""`cyb-sitl fly --log`: a headless flight's log, read by independent readers. The Python `mcap`
package checks every CRC, `mcap-protobuf-support` decodes `/truth/pose` as foxglove.PoseInFrame
through the descriptors in the file, pymavlink parses every raw frame; the truth is checked against
the SIM_STATE frames of the same instants and against the estimate the vehicle sent, and
`cyb log summary` against the fly report."""

import json
import math
import subprocess

import pytest
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory
from pymavlink.dialects.v20 import cybflight as mavlink

from cli import ROOT, cyb
from conftest import SITL
from test_log import rotate, rotate_wxyz

SPLIT_S = ROOT / "missions" / "data" / "indoor_splits_mid.toml"


def fly(log, seed="2"):
    assert SITL.exists(), f"{SITL} is missing: build it with cargo build --release -p cyb-sitl"
    out = subprocess.run([str(SITL), "fly", "--mission", str(SPLIT_S), "--seed", seed, "--json", "--log", str(log)],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def norm(v):
    return math.sqrt(sum(x * x for x in v))


def test_a_sitl_log_reads_as_a_recording_with_its_truth(tmp_path):
    log = tmp_path / "splits.mcap"
    report = fly(log)
    assert report["completed"], report

    with open(log, "rb") as f:
        reader = make_reader(f, validate_crcs=True, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        topics = {c.topic: c for c in summary.channels.values()}
        schemas = {s.id: s for s in summary.schemas.values()}
        for topic, name in {"/truth/pose": "foxglove.PoseInFrame", "/truth/tf": "foxglove.FrameTransform",
                            "/vehicle/pose": "foxglove.PoseInFrame", "/truth/state": "cyb.TruthState"}.items():
            assert schemas[topics[topic].schema_id].name == name, topic
        state_schema = json.loads(schemas[topics["/truth/state"].schema_id].data)
        assert {"position_enu_m", "velocity_enu_mps", "attitude_wxyz", "body_rate_flu_radps",
                "rotor_speed_radps", "wind_enu_mps"} <= set(state_schema["properties"]), state_schema
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
        assert "SITL" in meta["cyb.vehicle"]["vehicle"] and meta["cyb.vehicle"]["seed"] == "2", meta
        assert meta["cyb.sitl"]["truth_rate_hz"] == "100" and meta["cyb.sitl"]["mission"] == report["mission"]
        armed_ns = round(float(meta["cyb.sitl"]["armed_at_s"]) * 1e9)

        # The truth: protobuf poses (decoded by Foxglove's descriptors) and the JSON state of the
        # same instants, every 10 ms of simulated time.
        poses, states, tf_children = {}, {}, set()
        for _, channel, message, proto in reader.iter_decoded_messages(topics=["/truth/pose", "/truth/tf"]):
            if channel.topic == "/truth/pose":
                assert proto.frame_id == "world"
                assert proto.timestamp.seconds * 10**9 + proto.timestamp.nanos == message.log_time
                poses[message.log_time] = proto.pose
            else:
                tf_children.add((proto.parent_frame_id, proto.child_frame_id))
        assert tf_children == {("world", "base_link_truth")}
        for _, _, message in reader.iter_messages(topics=["/truth/state"]):
            states[message.log_time] = json.loads(message.data)
        assert sorted(poses) == sorted(states) and len(poses) == pytest.approx(report["sim_time_s"] * 100, abs=1)
        assert all(t % 10_000_000 == 0 for t in poses), "every 10 ms of simulated time"
        for t, p in poses.items():
            s = states[t]
            assert (p.position.x, p.position.y, p.position.z) == pytest.approx(s["position_enu_m"], abs=1e-9)
            assert (p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z) == \
                pytest.approx(s["attitude_wxyz"], abs=1e-9)
        assert max(s["position_enu_m"][2] for s in states.values()) > 0.8, "up is +z in ENU"

        # Every raw frame parses in pymavlink. SIM_STATE (50 Hz, NED/FRD) of the same instant as a
        # truth pose says the same: the position's height, the velocity, and the body's forward
        # axis (FRD x = FLU x) rotated into the world.
        parser = mavlink.MAVLink(None)
        frames, sim_checked = 0, 0
        lpn, est_std = [], {}
        for _, _, message in reader.iter_messages(topics=["/mavlink"]):
            m = parser.parse_char(message.data)
            assert m is not None, f"a frame pymavlink does not parse: {message.data.hex()}"
            frames += 1
            t = message.log_time
            if m.get_type() == "SIM_STATE" and t in poses:
                s = states[t]
                assert (m.ve, m.vn, -m.vd) == pytest.approx(s["velocity_enu_mps"], abs=1e-4)
                fwd_enu = rotate(poses[t].orientation, (1.0, 0.0, 0.0))
                fwd_ned = rotate_wxyz((m.q1, m.q2, m.q3, m.q4), (1.0, 0.0, 0.0))
                assert fwd_enu == pytest.approx((fwd_ned[1], fwd_ned[0], -fwd_ned[2]), abs=1e-5)
                sim_checked += 1
            elif m.get_type() == "LOCAL_POSITION_NED" and t >= armed_ns:
                lpn.append((t, (m.y, m.x, -m.z)))
            elif m.get_type() == "CYB_ESTIMATOR_STATUS":
                est_std = m.std_dev
        assert frames == report["log"]["frames"]
        assert sim_checked > 1000, sim_checked

    # The estimate the vehicle sent against the truth at the same simulated time (the truth
    # carried from its last sample by its velocity and acceleration, under 0.02 mm over 10 ms):
    # the estimator's error, which the report measures at 100 Hz from the simulator directly.
    truth_times = sorted(states)
    errors = []
    for t, est in lpn:
        t0 = max(x for x in truth_times[max(0, (t // 10_000_000) - 1):(t // 10_000_000) + 2] if x <= t)
        s, dt = states[t0], (t - t0) * 1e-9
        true = [s["position_enu_m"][k] + s["velocity_enu_mps"][k] * dt + 0.5 * s["acceleration_enu_mps2"][k] * dt * dt
                for k in range(3)]
        errors.append(norm([est[k] - true[k] for k in range(3)]))
    rms = math.sqrt(sum(e * e for e in errors) / len(errors))
    est_rms = report["estimator"]["rms_pos_m"]
    assert rms == pytest.approx(est_rms, rel=0.3, abs=2e-4), (rms, est_rms)
    # And within the estimator's own uncertainty: 6 σ of its position (the ESKF's NEES runs
    # slightly above its dimension, so a little overconfident) plus the f32 positions.
    sigma = norm(est_std[:3])
    assert max(errors) < 6 * sigma + 1e-4, (max(errors), sigma)

    # `cyb log summary` of it: the paper's columns, against the fly report (the relation is in
    # firmware/sitl/tests/flight_log.rs: the tracking error is the same quantity sampled at
    # 20 Hz on some phases of the outer loop, the speed the same estimate at 30 Hz).
    s = cyb(None, "log", "summary", str(log), "--json", check=0).json()
    assert s["closed"] and s["frames"] == frames
    assert s["tracking_m"]["rms"] == pytest.approx(report["tracking_rms_m"], rel=0.25), (s, report)
    assert s["tracking_m"]["max"] <= report["tracking_max_m"] * (1 + 1e-6)
    assert report["max_speed_mps"] * 0.98 <= s["max_speed_mps"] <= report["max_speed_mps"] + 1e-4
    assert s["duration_s"] == pytest.approx(report["sim_time_s"], abs=0.01)
    assert s["position_rejected"] == report["estimator"]["rejected"]

    # A log cut short (as by a kill mid-flight: `fly` writes no summary until it ends) is
    # rewritten whole by `cyb log recover`; the Python reader then finds the first frames of
    # the whole log, in order, and the truth up to the cut.
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(log.read_bytes()[: log.stat().st_size // 2])
    rec = cyb(None, "log", "recover", str(cut), "--json", check=0).json()
    assert rec["ok"] and rec["truncated"], rec
    with open(cut, "rb") as f, open(log, "rb") as g:
        kept = [m.data for _, _, m in make_reader(f, validate_crcs=True).iter_messages(topics=["/mavlink"])]
        whole = [m.data for _, _, m in make_reader(g).iter_messages(topics=["/mavlink"])]
    assert 0.3 * len(whole) < len(kept) < len(whole) and kept == whole[: len(kept)]
    with open(cut, "rb") as f:
        truth_kept = sum(1 for _ in make_reader(f, decoder_factories=[DecoderFactory()])
                         .iter_decoded_messages(topics=["/truth/pose"]))
    assert 0.3 * len(poses) < truth_kept < len(poses), (truth_kept, len(poses))

    # Deterministic: the same seed again gives the same bytes.
    again = tmp_path / "again.mcap"
    fly(again)
    assert again.read_bytes() == log.read_bytes()
