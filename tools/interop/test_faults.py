"""Fault injection end to end: pymavlink sends CYB_FAULT_INJECT (and PX4's MAV_CMD_INJECT_FAILURE)
to a real `cyb-sitl run` and sees the fault's effect in the telemetry, its CYB_FAULT_STATUS answer
and its STATUSTEXTs; `cyb fault` drives the same over its own link."""

import time

from pymavlink.dialects.v20 import cybflight as M

from cli import cyb
from conftest import Sitl, free_udp_port
from mav import collect, command, wait


def fault(conn, action, kind=0, instance=0, magnitude=0.0, duration=0.0):
    conn.mav.cyb_fault_inject_send(1, 1, action, kind, instance, magnitude, duration)


def status_of(conn, timeout=2.0):
    m = wait(conn, "CYB_FAULT_STATUS", timeout)
    assert m is not None, "no CYB_FAULT_STATUS"
    return m


def test_battery_telemetry_then_a_dropout_stops_it_until_cleared(vehicle):
    b = wait(vehicle, "BATTERY_STATUS", 3.0)
    assert b is not None, "no BATTERY_STATUS"
    # A full 6S pack on the ground: 25.2 V open circuit, less the avionics' 0.5 A through 18 mΩ.
    assert 25.0 < b.voltages[0] / 1000 < 25.2, b
    assert b.battery_remaining == 100 and b.type == M.MAV_BATTERY_TYPE_LIPO, b
    s = wait(vehicle, "SYS_STATUS", 3.0)
    assert abs(s.voltage_battery - b.voltages[0]) < 20 and s.battery_remaining == 100, s

    fault(vehicle, M.CYB_FAULT_ACTION_INJECT, M.CYB_FAULT_KIND_SENSOR_DROPOUT, M.CYB_FAULT_SENSOR_BATTERY)
    ack = status_of(vehicle)
    assert ack.result == M.CYB_FAULT_RESULT_ACCEPTED and ack.fault_count == 1, ack
    assert ack.kind == M.CYB_FAULT_KIND_SENSOR_DROPOUT and ack.remaining == -1, ack
    # The last sample goes stale after 1 s: then no BATTERY_STATUS, and SYS_STATUS says unknown.
    texts, msgs = collect(vehicle, 2.5, also=("BATTERY_STATUS", "SYS_STATUS"))
    assert any("fault injected: battery dropout" in t for t in texts), texts
    late = [m for m in msgs if m.get_type() == "SYS_STATUS"][-1:]
    assert late and late[0].voltage_battery == 65535 and late[0].battery_remaining == -1, late
    vehicle.recv_match(type="BATTERY_STATUS", blocking=False)
    assert wait(vehicle, "BATTERY_STATUS", 1.5) is None, "BATTERY_STATUS still sent during the dropout"

    fault(vehicle, M.CYB_FAULT_ACTION_CLEAR_ALL)
    cleared = status_of(vehicle)
    assert cleared.result == M.CYB_FAULT_RESULT_CLEARED and cleared.fault_count == 1, cleared
    assert wait(vehicle, "BATTERY_STATUS", 2.0) is not None, "BATTERY_STATUS did not come back"


def test_a_position_jump_reaches_the_estimator(vehicle):
    before = wait(vehicle, "CYB_ESTIMATOR_STATUS", 2.0)
    pos0 = wait(vehicle, "LOCAL_POSITION_NED", 2.0)
    fault(vehicle, M.CYB_FAULT_ACTION_INJECT, M.CYB_FAULT_KIND_GNSS_JUMP, 1, 3.0, 2.0)  # 3 m north, 2 s
    ack = status_of(vehicle)
    assert ack.result == M.CYB_FAULT_RESULT_ACCEPTED and abs(ack.remaining - 2.0) < 0.1, ack
    time.sleep(1.0)
    after = wait(vehicle, "CYB_ESTIMATOR_STATUS", 2.0)
    pos1 = wait(vehicle, "LOCAL_POSITION_NED", 2.0)
    # The fixes step 3 m north: the estimate follows them (x is north) or the gate rejects them.
    moved = pos1.x - pos0.x
    rejected = after.position_rejected - before.position_rejected
    assert moved > 1.0 or rejected > 20, (moved, rejected)
    texts = collect(vehicle, 1.5)[0]
    assert any("fault ended: position jump +3 m north" in t for t in texts), texts


def test_link_loss_silences_the_vehicle_for_its_duration(vehicle):
    fault(vehicle, M.CYB_FAULT_ACTION_INJECT, M.CYB_FAULT_KIND_LINK_LOSS, 0, 0.0, 2.0)
    assert status_of(vehicle).result == M.CYB_FAULT_RESULT_ACCEPTED
    time.sleep(0.2)
    while vehicle.recv_match(blocking=False) is not None:
        pass
    start = time.time()
    # Anything (attitude streams at 50 Hz): the first message after the 2 s window.
    m = vehicle.recv_match(blocking=True, timeout=5.0)
    assert m is not None, "the link never came back"
    silent = time.time() - start
    assert 1.4 < silent < 2.2, f"silent for {silent:.2f} s after the first 0.2 s"


def test_bad_requests_are_refused_with_the_reason_and_the_list_reports_what_is_held(vehicle):
    fault(vehicle, M.CYB_FAULT_ACTION_INJECT, M.CYB_FAULT_KIND_MOTOR, 7, 0.0)
    texts, msgs = collect(vehicle, 1.0, also=("CYB_FAULT_STATUS",))
    assert msgs and msgs[0].result == M.CYB_FAULT_RESULT_INVALID and msgs[0].fault_count == 0, msgs
    assert any("motors are 1 to 4" in t for t in texts), texts
    fault(vehicle, M.CYB_FAULT_ACTION_INJECT, M.CYB_FAULT_KIND_WIND_GUST, 0, 4.0, 30.0)
    assert status_of(vehicle).result == M.CYB_FAULT_RESULT_ACCEPTED
    fault(vehicle, M.CYB_FAULT_ACTION_LIST)
    listed = status_of(vehicle)
    assert listed.result == M.CYB_FAULT_RESULT_LISTED and listed.fault_count == 1, listed
    assert listed.kind == M.CYB_FAULT_KIND_WIND_GUST and listed.magnitude == 4.0, listed
    # PX4's failure injection maps onto the same faults: the battery monitor off.
    ack = command(vehicle, M.MAV_CMD_INJECT_FAILURE, M.FAILURE_UNIT_SYSTEM_BATTERY, M.FAILURE_TYPE_OFF)
    assert ack.result == M.MAV_RESULT_ACCEPTED, ack
    ack = command(vehicle, M.MAV_CMD_INJECT_FAILURE, M.FAILURE_UNIT_SENSOR_AIRSPEED, M.FAILURE_TYPE_OFF)
    assert ack.result == M.MAV_RESULT_UNSUPPORTED, ack
    fault(vehicle, M.CYB_FAULT_ACTION_LIST)
    assert status_of(vehicle).fault_count == 2


def test_boot_faults_from_the_command_line_start_on_time():
    port = free_udp_port()
    from conftest import connect

    conn = connect(f"udpin:127.0.0.1:{port}")
    sitl = Sitl("--link", f"udpout:127.0.0.1:{port}", "--fault", "bias:battery:-2@1+1", "--battery-soc", "0.25")
    try:
        sitl.wait_line("cyb-sitl: vehicle")
        b = wait(conn, "BATTERY_STATUS", 3.0)
        # 25 % charge: 6 × 3.725 V, and the voltage estimate says so although nothing was counted.
        assert b is not None and 22.2 < b.voltages[0] / 1000 < 22.5, b
        assert 20 <= b.battery_remaining <= 26, b
        sitl.wait_line("1.00 s: fault started: battery bias -2 V", timeout=5)
        sitl.wait_line("2.00 s: fault ended", timeout=5)
    finally:
        sitl.stop()
        conn.close()


def test_cyb_fault_inject_list_clear_and_its_errors():
    port = free_udp_port()
    sitl = Sitl("--link", f"udpout:127.0.0.1:{port}")
    link = f"udpin:127.0.0.1:{port}"
    try:
        sitl.wait_line("cyb-sitl: vehicle")
        r = cyb(link, "fault", "inject", "motor", "--instance", "2", "--magnitude", "0.5", "--duration", "60", "--json", check=0)
        j = r.json()
        assert j["ok"] and j["fault"]["kind"] == "motor" and j["fault"]["instance"] == 2, j
        assert 59 < j["fault"]["remaining_s"] <= 60, j
        r = cyb(link, "fault", "inject", "bias", "--instance", "baro", "--magnitude", "-1.5", check=0)
        assert "injected: baro bias -1.5" in r.err + r.out, r
        listed = cyb(link, "fault", "list", "--json", check=0).json()["faults"]
        assert [f["kind"] for f in listed] == ["motor", "bias"], listed
        assert cyb(link, "fault", "clear", "--json", check=0).json()["cleared"] == 2
        assert cyb(link, "fault", "list", "--json", check=0).json()["faults"] == []
        # Refused by the vehicle: exit 1, with the reason.
        r = cyb(link, "fault", "inject", "motor", "--instance", "9", check=1)
        assert "refused" in r.err, r
        # Bad input: exit 2 before anything is sent.
        r = cyb(link, "fault", "inject", "melt", check=2)
        assert "unknown fault kind 'melt'" in r.err and "gnss-jump" in r.err, r
        r = cyb(link, "fault", "inject", "dropout", "--instance", "lidar", check=2)
        assert "'lidar'" in r.err and "battery" in r.err, r
    finally:
        sitl.stop()
