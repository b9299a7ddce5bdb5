"""Parameter transactions (MAV_CMD_PARAM_TRANSACTION) as an independent peer sees them: pymavlink
against the real `cyb-sitl run`. The sets of a transaction are staged (echoed, not live) until
COMMIT applies all of them; CANCEL and a refused COMMIT apply none; another peer is refused while
one is open; a commit is saved by the param file, a cancelled transaction is not."""

import time

from pymavlink import mavutil

from conftest import GCS_COMPONENT, Sitl, connect, free_udp_port
from mav import M, collect_texts, f32, param_set, wait

START, COMMIT, CANCEL = (M.PARAM_TRANSACTION_ACTION_START, M.PARAM_TRANSACTION_ACTION_COMMIT,
                         M.PARAM_TRANSACTION_ACTION_CANCEL)


def read(conn, name):
    conn.mav.param_request_read_send(1, 1, name.encode(), -1)
    p = wait(conn, "PARAM_VALUE", 3.0, lambda p: p.param_id == name)
    assert p is not None, f"no value of {name}"
    return p.param_value


def transaction(conn, action):
    """The result of `action`, from the ACK addressed to `conn` (every link hears every ACK)."""
    conn.mav.command_long_send(1, 1, M.MAV_CMD_PARAM_TRANSACTION, 0, action, M.PARAM_TRANSACTION_TRANSPORT_PARAM,
                               0, 0, 0, 0, 0)
    me = conn.mav.srcSystem
    ack = wait(conn, "COMMAND_ACK", 3.0, lambda a: a.command == M.MAV_CMD_PARAM_TRANSACTION and a.target_system == me)
    assert ack is not None, "no COMMAND_ACK"
    return ack.result


def test_staged_sets_apply_at_the_commit_all_at_once(vehicle):
    before = read(vehicle, "INDI_RATE_K_X"), read(vehicle, "MIS_TAKEOFF_SPD")
    assert transaction(vehicle, START) == M.MAV_RESULT_ACCEPTED
    assert param_set(vehicle, "INDI_RATE_K_X", 100.0).param_value == 100.0, "the echo is the staged value"
    assert param_set(vehicle, "MIS_TAKEOFF_SPD", 0.8).param_value == f32(0.8)
    assert (read(vehicle, "INDI_RATE_K_X"), read(vehicle, "MIS_TAKEOFF_SPD")) == before, "reads are live"
    assert transaction(vehicle, COMMIT) == M.MAV_RESULT_ACCEPTED
    assert (read(vehicle, "INDI_RATE_K_X"), read(vehicle, "MIS_TAKEOFF_SPD")) == (100.0, f32(0.8))
    assert transaction(vehicle, COMMIT) == M.MAV_RESULT_ACCEPTED, "a repeated commit is acknowledged again"


def test_cancel_and_a_conflicting_commit_apply_nothing(vehicle):
    assert transaction(vehicle, START) == M.MAV_RESULT_ACCEPTED
    param_set(vehicle, "MIS_TAKEOFF_SPD", 0.8)
    assert transaction(vehicle, CANCEL) == M.MAV_RESULT_ACCEPTED
    assert read(vehicle, "MIS_TAKEOFF_SPD") != f32(0.8)
    assert transaction(vehicle, COMMIT) == M.MAV_RESULT_DENIED, "nothing is open after the cancel"
    # Alone, LOOP_INNER_HZ = 250 breaks INDI_SYNC_HZ = 200 (it must stay below 0.45 × 250 Hz).
    assert param_set(vehicle, "INDI_SYNC_HZ", 200.0).param_value == 200.0
    inner = read(vehicle, "LOOP_INNER_HZ")
    assert transaction(vehicle, START) == M.MAV_RESULT_ACCEPTED
    param_set(vehicle, "MIS_TAKEOFF_SPD", 0.8)
    param_set(vehicle, "LOOP_INNER_HZ", 250.0)
    collect_texts(vehicle, 0.3)
    assert transaction(vehicle, COMMIT) == M.MAV_RESULT_DENIED
    texts = collect_texts(vehicle, 1.0)
    assert any("nothing applied: INDI_SYNC_HZ" in t for t in texts), texts
    assert read(vehicle, "LOOP_INNER_HZ") == inner
    assert read(vehicle, "MIS_TAKEOFF_SPD") != f32(0.8), "the valid value was not applied either"


def test_another_ground_station_is_refused_while_one_is_open():
    ports = free_udp_port(), free_udp_port()
    a = connect(f"udpin:127.0.0.1:{ports[0]}")
    b = mavutil.mavlink_connection(f"udpin:127.0.0.1:{ports[1]}", dialect="cybflight", source_system=254,
                                   source_component=GCS_COMPONENT)
    sitl = Sitl("--link", f"udpout:127.0.0.1:{ports[0]}", "--link", f"udpout:127.0.0.1:{ports[1]}")
    try:
        sitl.wait_line("cyb-sitl: vehicle")
        assert a.wait_heartbeat(timeout=10) is not None and b.wait_heartbeat(timeout=10) is not None
        assert transaction(a, START) == M.MAV_RESULT_ACCEPTED
        assert transaction(b, START) == M.MAV_RESULT_TEMPORARILY_REJECTED
        busy = wait(b, "STATUSTEXT", 2.0, lambda t: "busy: 255/190" in t.text)
        assert busy is not None, "the refusal is not said"
        assert transaction(a, CANCEL) == M.MAV_RESULT_ACCEPTED
        assert transaction(b, START) == M.MAV_RESULT_ACCEPTED, "free once the first is closed"
        assert transaction(b, CANCEL) == M.MAV_RESULT_ACCEPTED
    finally:
        sitl.stop()
        a.close()
        b.close()


def test_a_commit_is_saved_and_a_cancelled_transaction_is_not(tmp_path):
    path = tmp_path / "params.bin"
    for boot in (1, 2):
        port = free_udp_port()
        conn = connect(f"udpin:127.0.0.1:{port}")
        sitl = Sitl("--link", f"udpout:127.0.0.1:{port}", "--param-file", str(path))
        try:
            sitl.wait_line("cyb-sitl: vehicle")
            assert conn.wait_heartbeat(timeout=10) is not None
            if boot == 1:
                assert transaction(conn, START) == M.MAV_RESULT_ACCEPTED
                param_set(conn, "MIS_TAKEOFF_ALT", 1.8)
                param_set(conn, "MIS_TAKEOFF_SPD", 0.8)
                assert transaction(conn, COMMIT) == M.MAV_RESULT_ACCEPTED
                assert transaction(conn, START) == M.MAV_RESULT_ACCEPTED
                param_set(conn, "MIS_LAND_SPD", 0.6)
                assert transaction(conn, CANCEL) == M.MAV_RESULT_ACCEPTED
                time.sleep(1.5)  # the autosave waits 0.5 s of sim time after the last change
            else:
                assert (read(conn, "MIS_TAKEOFF_ALT"), read(conn, "MIS_TAKEOFF_SPD")) == (f32(1.8), f32(0.8))
                assert read(conn, "MIS_LAND_SPD") != f32(0.6), "a cancelled value was saved"
        finally:
            sitl.stop()
            conn.close()
