"""Small helpers over pymavlink for the interop tests."""

import struct
import time
import zlib

from pymavlink.dialects.v20 import cybflight as M


def f32(x):
    """x rounded to the nearest float32, as the wire carries it."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def wait(conn, kind, timeout=5.0, cond=None):
    deadline = time.time() + timeout
    while time.time() < deadline:
        m = conn.recv_match(type=kind, blocking=True, timeout=max(0.01, deadline - time.time()))
        if m is not None and (cond is None or cond(m)):
            return m
    return None


def command(conn, cmd, *params, timeout=3.0):
    p = list(params) + [0.0] * (7 - len(params))
    conn.mav.command_long_send(1, 1, cmd, 0, *p)
    ack = wait(conn, "COMMAND_ACK", timeout, lambda a: a.command == cmd)
    assert ack is not None, f"no COMMAND_ACK for {cmd}"
    return ack


def collect_texts(conn, seconds):
    """STATUSTEXTs for `seconds`, long ones reassembled from their chunks (same id, chunk_seq from
    0, the last one shorter than 50 bytes)."""
    return collect(conn, seconds)[0]


def collect(conn, seconds, also=()):
    """STATUSTEXTs (reassembled, as `collect_texts`) and the messages of the types in `also`, in one
    pass: pymavlink drops what a receive does not ask for, so asking separately loses chunks."""
    texts, others, parts, deadline = [], [], {}, time.time() + seconds
    while time.time() < deadline:
        m = conn.recv_match(type=["STATUSTEXT", *also], blocking=True, timeout=0.05)
        if m is None:
            continue
        if m.get_type() != "STATUSTEXT":
            others.append(m)
            continue
        raw = m.text.encode("utf-8", "surrogateescape") if isinstance(m.text, str) else bytes(m.text)
        if m.id == 0:
            texts.append(raw.decode("utf-8", "replace"))
            continue
        parts.setdefault(m.id, {})[m.chunk_seq] = raw
        if len(raw) < 50:
            chunks = parts.pop(m.id)
            assert sorted(chunks) == list(range(len(chunks))), f"chunks of {m.id}: {sorted(chunks)}"
            texts.append(b"".join(chunks[i] for i in range(len(chunks))).decode("utf-8", "replace"))
    return texts, others


def param_set(conn, name, value):
    conn.mav.param_set_send(1, 1, name.encode(), value, M.MAV_PARAM_TYPE_REAL32)
    return wait(conn, "PARAM_VALUE", 3.0, lambda p: p.param_id == name)


def segment_bytes(duration, cx, cy, cz, cyaw):
    return struct.pack("<f", duration) + struct.pack("<32f", *cx, *cy, *cz, *cyaw)


def upload(conn, trajectory_id, segments, crc=None, flags=0, timeout=10.0):
    """Uploads `segments` ([(duration, cx, cy, cz, cyaw)], NED, 8 coefficients each) the way the
    protocol says: BEGIN, then answer each REQUEST_SEGMENT, until the ACK. Returns the ACK."""
    if crc is None:
        crc = zlib.crc32(b"".join(segment_bytes(*s) for s in segments)) & 0xFFFFFFFF
    conn.mav.cyb_trajectory_begin_send(1, 1, trajectory_id, len(segments), crc, flags)
    deadline = time.time() + timeout
    while time.time() < deadline:
        m = conn.recv_match(type=["CYB_TRAJECTORY_REQUEST_SEGMENT", "CYB_TRAJECTORY_ACK"], blocking=True, timeout=1)
        if m is None or m.trajectory_id != trajectory_id:
            continue
        if m.get_type() == "CYB_TRAJECTORY_ACK":
            return m
        d, cx, cy, cz, cyaw = segments[m.seq]
        conn.mav.cyb_trajectory_segment_send(1, 1, trajectory_id, m.seq, d, cx, cy, cz, cyaw)
    raise AssertionError("upload: no ACK")


def hold_segment(north, east, down, yaw_ned, duration):
    z = [0.0] * 7
    return (duration, [north] + z, [east] + z, [down] + z, [yaw_ned] + z)


def quintic(p0, p1, t):
    """Rest-to-rest minimum-jerk coefficients (8, ascending) from p0 to p1 in t seconds."""
    h = p1 - p0
    return [p0, 0.0, 0.0, 10 * h / t**3, -15 * h / t**4, 6 * h / t**5, 0.0, 0.0]
