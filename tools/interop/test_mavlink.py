"""The vehicle as a stock MAVLink peer sees it: pymavlink against the real `cyb-sitl run` over UDP
(and TCP and a pseudo-terminal serial port). Each test starts a fresh vehicle."""

import json
import math
import subprocess
import time

from conftest import ROOT, Sitl, connect, free_tcp_port
from mav import M, collect, collect_texts, command, f32, hold_segment, param_set, quintic, upload, wait

EARTH_RADIUS_M = 6378137.0


def test_heartbeat_is_that_of_a_quadrotor_and_arrives_at_1_hz(vehicle):
    beats = []
    deadline = time.time() + 3.5
    while time.time() < deadline:
        hb = vehicle.recv_match(type="HEARTBEAT", blocking=True, timeout=1)
        if hb is not None:
            beats.append((time.time(), hb))
    assert len(beats) >= 3, beats
    hb = beats[-1][1]
    assert hb.type == M.MAV_TYPE_QUADROTOR
    assert hb.autopilot == M.MAV_AUTOPILOT_GENERIC
    assert hb.mavlink_version == 3
    assert hb.base_mode & M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
    assert not hb.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED
    assert hb.get_srcSystem() == 1 and hb.get_srcComponent() == 1
    period = (beats[-1][0] - beats[0][0]) / (len(beats) - 1)
    assert 0.9 <= period <= 1.1, period


def test_what_a_stock_ground_station_asks_on_connect_is_answered(vehicle):
    vehicle.mav.mission_request_list_send(1, 1, M.MAV_MISSION_TYPE_MISSION)
    count = wait(vehicle, "MISSION_COUNT")
    assert count is not None and count.count == 0 and count.mission_type == M.MAV_MISSION_TYPE_MISSION
    vehicle.mav.timesync_send(0, 123456789)
    sync = wait(vehicle, "TIMESYNC", cond=lambda t: t.ts1 == 123456789)
    assert sync is not None and sync.tc1 > 0
    command(vehicle, M.MAV_CMD_REQUEST_MESSAGE, M.MAVLINK_MSG_ID_AUTOPILOT_VERSION)
    vehicle.mav.command_long_send(1, 1, M.MAV_CMD_REQUEST_MESSAGE, 0, M.MAVLINK_MSG_ID_AUTOPILOT_VERSION, 0, 0, 0, 0, 0, 0)
    av = wait(vehicle, "AUTOPILOT_VERSION")
    assert av is not None
    assert av.capabilities & M.MAV_PROTOCOL_CAPABILITY_MAVLINK2
    assert av.capabilities & M.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST


def metadata():
    out = subprocess.run(
        [str(ROOT / "target" / "release" / "cyb-params-doc"), "--json"], check=True, capture_output=True, text=True
    ).stdout
    return json.loads(out)


def test_full_parameter_download_is_exact(vehicle):
    meta = metadata()
    t0 = time.time()
    vehicle.mav.param_request_list_send(1, 1)
    got = {}
    count = None
    while time.time() - t0 < 10:
        p = vehicle.recv_match(type="PARAM_VALUE", blocking=True, timeout=1)
        if p is None:
            break
        assert p.param_index not in got, f"index {p.param_index} twice"
        got[p.param_index] = p
        count = p.param_count
        if len(got) == count:
            break
    elapsed = time.time() - t0
    print(f"\nfull parameter download: {len(got)} values in {elapsed * 1000:.0f} ms")
    assert count == len(meta) == len(got)
    assert sorted(got) == list(range(count))
    for i, entry in enumerate(meta):
        p = got[i]
        assert p.param_id == entry["name"], (i, p.param_id, entry["name"])
        assert p.param_value == f32(entry["default"]), (entry["name"], p.param_value, entry["default"])
        want = M.MAV_PARAM_TYPE_REAL32 if entry["mavlink_type"] == "REAL32" else M.MAV_PARAM_TYPE_INT32
        assert p.param_type == want, entry["name"]


def test_an_in_range_set_takes_effect_and_shows_in_the_controller_status(vehicle):
    status = wait(vehicle, "CYB_CONTROLLER_STATUS")
    assert status.inner == 1, "INDI flies by default"
    echo = param_set(vehicle, "CTL_INNER", 0)
    assert echo.param_value == 0.0
    vehicle.mav.param_request_read_send(1, 1, b"CTL_INNER", -1)
    read = wait(vehicle, "PARAM_VALUE", cond=lambda p: p.param_id == "CTL_INNER")
    assert read.param_value == 0.0
    vehicle.mav.param_request_read_send(1, 1, b"", read.param_index)
    by_index = wait(vehicle, "PARAM_VALUE", cond=lambda p: p.param_index == read.param_index)
    assert by_index.param_id == "CTL_INNER" and by_index.param_value == 0.0
    status = wait(vehicle, "CYB_CONTROLLER_STATUS", cond=lambda s: s.inner == 0)
    assert status is not None, "the switch to PID never showed"


def test_an_in_range_set_changes_how_the_vehicle_flies(vehicle):
    assert param_set(vehicle, "MIS_TAKEOFF_ALT", 1.6).param_value == f32(1.6)
    assert command(vehicle, M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
    assert command(vehicle, M.MAV_CMD_NAV_TAKEOFF).result == M.MAV_RESULT_ACCEPTED
    pos = wait(vehicle, "LOCAL_POSITION_NED", 12, lambda p: p.z < -1.55)
    assert pos is not None, "never climbed to the 1.6 m set"
    time.sleep(1.0)
    pos = wait(vehicle, "LOCAL_POSITION_NED")
    assert abs(pos.z + 1.6) < 0.05, pos.z


def test_an_out_of_range_set_is_refused_echoing_the_value_and_naming_the_range(vehicle):
    before = param_set(vehicle, "INDI_RATE_K_X", 70.0).param_value
    vehicle.mav.param_set_send(1, 1, b"INDI_RATE_K_X", 900.0, M.MAV_PARAM_TYPE_REAL32)
    echo = wait(vehicle, "PARAM_VALUE", cond=lambda p: p.param_id == "INDI_RATE_K_X")
    assert echo.param_value == before == 70.0
    text = wait(vehicle, "STATUSTEXT", cond=lambda t: "INDI_RATE_K_X" in t.text)
    assert text is not None and "900" in text.text and "allowed" in text.text, text
    vehicle.mav.param_set_send(1, 1, b"INDI_RATE_K_X", float("nan"), M.MAV_PARAM_TYPE_REAL32)
    echo = wait(vehicle, "PARAM_VALUE", cond=lambda p: p.param_id == "INDI_RATE_K_X")
    assert echo.param_value == 70.0
    # A controller index past the last one the project knows: refused, echoing the value in force.
    # (Every known controller, nn included, is compiled into the SITL, so "not compiled" cannot be
    # reached here; the parameter crate's own build tests it.)
    vehicle.mav.param_set_send(1, 1, b"CTL_OUTER", 9.0, M.MAV_PARAM_TYPE_INT32)
    texts, values = collect(vehicle, 1.0, also=["PARAM_VALUE"])
    assert [p.param_value for p in values if p.param_id == "CTL_OUTER"] == [0.0]
    assert any("CTL_OUTER" in t and "9" in t for t in texts), texts
    # nn is compiled in: accepted and echoed, then back to geometric.
    for value in (3.0, 0.0):
        vehicle.mav.param_set_send(1, 1, b"CTL_OUTER", value, M.MAV_PARAM_TYPE_INT32)
        echo = wait(vehicle, "PARAM_VALUE", cond=lambda p: p.param_id == "CTL_OUTER")
        assert echo is not None and echo.param_value == value, echo


def test_arming_is_acknowledged_and_shows_in_the_heartbeat(vehicle):
    ack = command(vehicle, M.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    assert ack.result == M.MAV_RESULT_ACCEPTED
    hb = wait(vehicle, "HEARTBEAT", 3, lambda h: h.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED)
    assert hb is not None
    # A repeat is idempotent.
    assert command(vehicle, M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
    # Hold on the ground is denied, with the reason.
    assert command(vehicle, M.MAV_CMD_DO_PAUSE_CONTINUE, 0).result == M.MAV_RESULT_DENIED
    assert any("hold denied" in t for t in collect_texts(vehicle, 1.0))
    assert command(vehicle, M.MAV_CMD_COMPONENT_ARM_DISARM, 0).result == M.MAV_RESULT_ACCEPTED
    hb = wait(vehicle, "HEARTBEAT", 3, lambda h: not h.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED)
    assert hb is not None


def observed_rate_hz(conn, kind, seconds):
    """Rate from the vehicle's own timestamps, so host scheduling does not blur it."""
    stamps = []
    deadline = time.time() + seconds
    while time.time() < deadline:
        m = conn.recv_match(type=kind, blocking=True, timeout=0.5)
        if m is not None:
            stamps.append(m.time_boot_ms)
    assert len(stamps) > 2, stamps
    return (len(stamps) - 1) / ((stamps[-1] - stamps[0]) / 1000.0)


def test_set_message_interval_changes_the_observed_rate(vehicle):
    rates = {}
    for hz in (100.0, 5.0):
        ack = command(vehicle, M.MAV_CMD_SET_MESSAGE_INTERVAL, M.MAVLINK_MSG_ID_ATTITUDE_QUATERNION, 1e6 / hz)
        assert ack.result == M.MAV_RESULT_ACCEPTED
        time.sleep(0.3)
        vehicle.recv_match(type="ATTITUDE_QUATERNION", blocking=False)
        rates[hz] = observed_rate_hz(vehicle, "ATTITUDE_QUATERNION", 3.0 if hz > 10 else 4.0)
        assert abs(rates[hz] - hz) <= 0.1 * hz, rates
        p = [M.MAVLINK_MSG_ID_ATTITUDE_QUATERNION] + [0.0] * 6
        vehicle.mav.command_long_send(1, 1, M.MAV_CMD_GET_MESSAGE_INTERVAL, 0, *p)
        iv = wait(vehicle, "MESSAGE_INTERVAL", cond=lambda m: m.message_id == M.MAVLINK_MSG_ID_ATTITUDE_QUATERNION)
        assert iv.interval_us == int(1e6 / hz)
    print(f"\nATTITUDE_QUATERNION: asked 100 Hz got {rates[100.0]:.1f} Hz, asked 5 Hz got {rates[5.0]:.2f} Hz")
    for kind, default_hz in [("ODOMETRY", 30.0), ("HIGHRES_IMU", 50.0), ("CYB_CONTROLLER_STATUS", 20.0)]:
        stamp = "time_usec" if kind in ("ODOMETRY", "HIGHRES_IMU") else "time_boot_ms"
        ts = []
        deadline = time.time() + 2.0
        while time.time() < deadline:
            m = vehicle.recv_match(type=kind, blocking=True, timeout=0.5)
            if m is not None:
                ts.append(getattr(m, stamp) / (1e6 if stamp == "time_usec" else 1e3))
        rate = (len(ts) - 1) / (ts[-1] - ts[0])
        print(f"{kind}: default {default_hz:.0f} Hz, observed {rate:.1f} Hz")
        assert abs(rate - default_hz) <= 0.1 * default_hz, (kind, rate)
    assert command(vehicle, M.MAV_CMD_SET_MESSAGE_INTERVAL, 12345, 1e5).result == M.MAV_RESULT_UNSUPPORTED


def ned_of(sim, origin):
    """Local NED of a SIM_STATE against the first one (flat earth, a few metres from the origin)."""
    lat0 = math.radians(origin.lat_int * 1e-7)
    dn = math.radians((sim.lat_int - origin.lat_int) * 1e-7) * EARTH_RADIUS_M
    de = math.radians((sim.lon_int - origin.lon_int) * 1e-7) * EARTH_RADIUS_M * math.cos(lat0)
    return dn, de, -(sim.alt - origin.alt)


def rotate(q, v):
    w, x, y, z = q
    r = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]
    return [sum(r[i][j] * v[j] for j in range(3)) for i in range(3)]


def test_odometry_is_ned_frd_against_the_simulator_s_truth(vehicle):
    origin = wait(vehicle, "SIM_STATE")
    assert command(vehicle, M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
    assert command(vehicle, M.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, 0, 0, 0, 1.2).result == M.MAV_RESULT_ACCEPTED
    assert wait(vehicle, "HEARTBEAT", 10, lambda h: h.custom_mode == 3) is not None, "no hold after the takeoff"
    # North 1.5 m and east 1 m in 3 s, then rest: a move whose signs a frame mix-up would flip.
    t = 3.0
    seg = (t, quintic(0.0, 1.5, t), quintic(0.0, 1.0, t), [-1.2] + [0.0] * 7, [math.pi / 2] + [0.0] * 7)
    rest = hold_segment(1.5, 1.0, -1.2, math.pi / 2, 2.0)
    # The takeoff holds near (0, 0, -1.2); the vehicle flies there first, then the trajectory.
    ack = upload(vehicle, 21, [seg, rest])
    assert ack.result == M.CYB_TRAJECTORY_RESULT_ACCEPTED, ack
    assert command(vehicle, M.MAV_CMD_MISSION_START).result == M.MAV_RESULT_ACCEPTED
    worst_p, worst_v, worst_q, moving = 0.0, 0.0, 0.0, 0
    last_sim = None
    deadline = time.time() + 8.0
    odom = None
    while time.time() < deadline:
        m = vehicle.recv_match(type=["ODOMETRY", "SIM_STATE"], blocking=True, timeout=1)
        if m is None:
            continue
        if m.get_type() == "SIM_STATE":
            last_sim = m
            continue
        if last_sim is None:
            continue
        odom = m
        assert m.frame_id == M.MAV_FRAME_LOCAL_NED and m.child_frame_id == M.MAV_FRAME_BODY_FRD
        n, e, d = ned_of(last_sim, origin)
        worst_p = max(worst_p, math.dist((m.x, m.y, m.z), (n, e, d)))
        v_ned = rotate(m.q, (m.vx, m.vy, m.vz))
        speed = math.hypot(last_sim.vn, last_sim.ve)
        if speed > 0.2:
            moving += 1
        worst_v = max(worst_v, math.dist(v_ned, (last_sim.vn, last_sim.ve, last_sim.vd)))
        dot = abs(sum(a * b for a, b in zip(m.q, (last_sim.q1, last_sim.q2, last_sim.q3, last_sim.q4))))
        worst_q = max(worst_q, math.degrees(2 * math.acos(min(1.0, dot))))
    print(f"\nODOMETRY vs SIM_STATE: position {worst_p * 100:.1f} cm, velocity {worst_v:.3f} m/s, attitude {worst_q:.2f} deg")
    assert moving > 20, "the vehicle never moved"
    # One SIM_STATE interval (20 ms) of motion at up to 0.9 m/s separates the pairs.
    assert worst_p < 0.05 and worst_v < 0.15 and worst_q < 2.0
    # It ended north-east of the start and above the floor: NED signs.
    assert odom.x > 1.3 and odom.y > 0.8 and odom.z < -1.0, odom
    # The reference it holds is the trajectory's end, in the same frame.
    target = wait(vehicle, "POSITION_TARGET_LOCAL_NED")
    assert math.dist((target.x, target.y, target.z), (1.5, 1.0, -1.2)) < 0.01, target
    assert abs(target.yaw - math.pi / 2) < 0.01


def test_an_upload_is_accepted_and_a_wrong_crc_leaves_the_old_trajectory(vehicle):
    good = [hold_segment(0.0, 0.0, 0.0, 0.0, 2.0), hold_segment(0.0, 0.0, 0.0, 0.0, 3.0)]
    ack = upload(vehicle, 31, good)
    assert ack.result == M.CYB_TRAJECTORY_RESULT_ACCEPTED
    progress = wait(vehicle, "CYB_TRAJECTORY_PROGRESS", cond=lambda p: p.trajectory_id == 31)
    assert progress.segment_count == 2 and progress.duration == 5.0
    assert progress.crc32 == ack.crc32 and progress.state == M.CYB_TRAJECTORY_STATE_LOADED
    other = [hold_segment(1.0, 0.0, -1.0, 0.0, 4.0)]
    bad = upload(vehicle, 32, other, crc=0x12345678)
    assert bad.result == M.CYB_TRAJECTORY_RESULT_CRC_MISMATCH
    assert any("CRC" in t for t in collect_texts(vehicle, 1.0))
    time.sleep(0.5)
    progress = wait(vehicle, "CYB_TRAJECTORY_PROGRESS")
    assert progress.trajectory_id == 31 and progress.segment_count == 2 and progress.duration == 5.0
    # Far too fast for the rotors: refused with the reason, the old one still loaded.
    t = 0.5
    violent = [(t, quintic(0.0, 20.0, t), [0.0] * 8, [-1.0] + [0.0] * 7, [0.0] * 8)]
    inf = upload(vehicle, 33, violent)
    assert inf.result == M.CYB_TRAJECTORY_RESULT_INFEASIBLE and inf.failed_segment == 0
    reason = [t for t in collect_texts(vehicle, 1.0) if "infeasible" in t]
    print(f"\ninfeasible upload: {reason}")
    assert reason and "seg 0" in reason[0] and ("rate" in reason[0] or "thrust" in reason[0]), reason
    assert wait(vehicle, "CYB_TRAJECTORY_PROGRESS").trajectory_id == 31


def test_tcp_and_serial_links_serve_the_same_vehicle():
    port = free_tcp_port()
    sitl = Sitl("--link", f"tcpin:127.0.0.1:{port}", "--serial-pty")
    try:
        path = sitl.wait_line("serial: ").split(": ", 1)[1]
        sitl.wait_line("cyb-sitl: vehicle")
        for url in (f"tcp:127.0.0.1:{port}", path):
            conn = connect(url) if url.startswith("tcp") else connect(url + ",921600")
            try:
                assert conn.wait_heartbeat(timeout=10) is not None, url
                conn.mav.param_request_read_send(1, 1, b"CTL_OUTER", -1)
                p = wait(conn, "PARAM_VALUE", 5, lambda p: p.param_id == "CTL_OUTER")
                assert p is not None and p.param_value == 0.0, url
            finally:
                conn.close()
    finally:
        sitl.stop()


def test_parameters_persist_across_a_restart(tmp_path):
    from conftest import free_udp_port

    path = tmp_path / "params.bin"
    for boot, expect in ((1, None), (2, 1.8)):
        port = free_udp_port()
        conn = connect(f"udpin:127.0.0.1:{port}")
        sitl = Sitl("--link", f"udpout:127.0.0.1:{port}", "--param-file", str(path))
        try:
            sitl.wait_line("cyb-sitl: vehicle")
            assert conn.wait_heartbeat(timeout=10) is not None
            conn.mav.param_request_read_send(1, 1, b"MIS_TAKEOFF_ALT", -1)
            p = wait(conn, "PARAM_VALUE", 5, lambda p: p.param_id == "MIS_TAKEOFF_ALT")
            if expect is None:
                assert p.param_value == 1.0, "a fresh file starts from the defaults"
                assert param_set(conn, "MIS_TAKEOFF_ALT", 1.8).param_value == f32(1.8)
                time.sleep(1.5)  # the autosave waits 0.5 s of sim time after the last change
            else:
                assert p.param_value == f32(expect), f"boot {boot}: {p.param_value}"
        finally:
            sitl.stop()
            conn.close()


def position_spread(conn, seconds):
    pts = []
    deadline = time.time() + seconds
    while time.time() < deadline:
        m = conn.recv_match(type="LOCAL_POSITION_NED", blocking=True, timeout=0.5)
        if m is not None:
            pts.append((m.x, m.y, m.z))
    centre = [sum(c) / len(pts) for c in zip(*pts)]
    return max(math.dist(p, centre) for p in pts), centre


def test_a_controller_switch_in_flight_is_bumpless_and_a_missing_one_is_refused(vehicle):
    assert command(vehicle, M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
    assert command(vehicle, M.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, 0, 0, 0, 1.2).result == M.MAV_RESULT_ACCEPTED
    assert wait(vehicle, "HEARTBEAT", 10, lambda h: h.custom_mode == 3) is not None
    time.sleep(1.0)
    before, centre = position_spread(vehicle, 1.0)
    results = []
    for inner in (0, 1):  # PID, then back to INDI
        ack = command(vehicle, M.MAV_CMD_CYB_SELECT_CONTROLLER, -1, inner)
        assert ack.result == M.MAV_RESULT_ACCEPTED
        status = wait(vehicle, "CYB_CONTROLLER_STATUS", 2, lambda s: s.inner == inner)
        assert status is not None
        spread, after = position_spread(vehicle, 2.0)
        results.append((inner, spread, math.dist(after, centre)))
    print(f"\nhover spread before the switch {before * 100:.1f} cm; after (inner, spread, drift): "
          + ", ".join(f"({i}, {s * 100:.1f} cm, {d * 100:.1f} cm)" for i, s, d in results))
    for _, spread, drift in results:
        assert spread < 0.05 and drift < 0.05
    # The outer loop to MPCTC in the air: it solves (iterations, a finite KKT residual and cost in
    # the status) and holds the hover; then back to geometric.
    assert command(vehicle, M.MAV_CMD_CYB_SELECT_CONTROLLER, 1, -1).result == M.MAV_RESULT_ACCEPTED
    status = wait(vehicle, "CYB_CONTROLLER_STATUS", 2, lambda s: s.outer == 1 and s.iterations >= 1)
    assert status is not None and math.isfinite(status.kkt) and math.isfinite(status.cost), status
    assert status.fallback == 0 and status.solve_time_us > 0, status

    def holds_then_back_to_geometric(name):
        spread, after = position_spread(vehicle, 2.0)
        print(f"{name} hover: spread {spread * 100:.1f} cm, drift {math.dist(after, centre) * 100:.1f} cm")
        assert spread < 0.05 and math.dist(after, centre) < 0.05
        assert command(vehicle, M.MAV_CMD_CYB_SELECT_CONTROLLER, 0, -1).result == M.MAV_RESULT_ACCEPTED
        assert wait(vehicle, "CYB_CONTROLLER_STATUS", 2, lambda s: s.outer == 0) is not None

    holds_then_back_to_geometric("MPCTC")
    # The learned policy in the air: it holds the hover as well; then back to geometric.
    assert command(vehicle, M.MAV_CMD_CYB_SELECT_CONTROLLER, 3, -1).result == M.MAV_RESULT_ACCEPTED
    assert wait(vehicle, "CYB_CONTROLLER_STATUS", 2, lambda s: s.outer == 3) is not None
    holds_then_back_to_geometric("nn")
    # An outer loop the project does not know: refused, and said why.
    assert command(vehicle, M.MAV_CMD_CYB_SELECT_CONTROLLER, 7, -1).result == M.MAV_RESULT_DENIED
    assert any("compiled in" in t for t in collect_texts(vehicle, 1.0))
    vehicle.mav.param_request_read_send(1, 1, b"CTL_INNER", -1)
    assert wait(vehicle, "PARAM_VALUE", cond=lambda p: p.param_id == "CTL_INNER").param_value == 1.0
