"""The supervisor's failsafes and pre-arm checks against the real `cyb-sitl run`, with pymavlink as
the ground station: what the vehicle says (STATUSTEXT, HEARTBEAT system_status), what it does
(lands, disarms) and which commands it refuses meanwhile."""

import time

from pymavlink import mavutil

from mav import M, collect, command, f32, hold_segment, param_set, quintic, upload

ARMED = mavutil.mavlink.MAV_MODE_FLAG_SAFETY_ARMED


def heartbeat(conn):
    conn.mav.heartbeat_send(M.MAV_TYPE_GCS, M.MAV_AUTOPILOT_INVALID, 0, 0, 0)


def fly(conn, seconds, beat=True):
    """`seconds` of the link: a ground-station HEARTBEAT every 0.5 s when `beat`; returns the
    STATUSTEXTs and the vehicle's HEARTBEATs and LOCAL_POSITION_NEDs, in order."""
    texts, others = [], []
    end = time.time() + seconds
    while time.time() < end:
        if beat:
            heartbeat(conn)
        t, o = collect(conn, min(0.5, max(0.0, end - time.time())), also=("HEARTBEAT", "LOCAL_POSITION_NED"))
        texts += t
        others += o
    return texts, others


def vehicle_heartbeats(msgs):
    return [m for m in msgs if m.get_type() == "HEARTBEAT" and m.get_srcSystem() == 1]


def take_off(conn, height=1.0):
    heartbeat(conn)
    assert command(conn, M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
    ack = command(conn, M.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, 0, 0, 0, height)
    assert ack.result == M.MAV_RESULT_ACCEPTED
    _, msgs = fly(conn, 5.0)
    z = [m.z for m in msgs if m.get_type() == "LOCAL_POSITION_NED"]
    assert z and z[-1] < -0.8 * height, f"did not climb: {z[-5:]}"


def test_a_ground_station_that_goes_silent_lands_the_vehicle_and_it_disarms(vehicle):
    assert param_set(vehicle, "FS_LINK_TIMEOUT", 2.0).param_value == 2.0
    take_off(vehicle)
    # Silence: after 2 s the vehicle lands, says why, and marks itself CRITICAL while it does.
    silent_from = time.time()
    texts, msgs = fly(vehicle, 4.0, beat=False)
    failsafe = [t for t in texts if t.startswith("failsafe: no ground station")]
    assert failsafe == ["failsafe: no ground station for 2.0 s: landing"], texts
    assert "mode: land" in texts, texts
    assert any(h.system_status == M.MAV_STATE_CRITICAL for h in vehicle_heartbeats(msgs)), "no CRITICAL"
    # A takeoff from a ground station that is still silent is refused, with the reason.
    ack = command(vehicle, M.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, 0, 0, 0, 1.5)
    assert ack.result != M.MAV_RESULT_ACCEPTED, ack
    texts, msgs = fly(vehicle, 6.0, beat=False)
    assert any("failsafe in progress (ground link lost: landing)" in t for t in texts), texts
    hbs = vehicle_heartbeats(msgs)
    assert hbs and not hbs[-1].base_mode & ARMED, f"still armed {time.time() - silent_from:.1f} s after silence"
    z = [m.z for m in msgs if m.get_type() == "LOCAL_POSITION_NED"]
    assert z and abs(z[-1]) < 0.1, f"not on the floor: {z[-3:]}"


def test_a_breached_ceiling_lands_and_a_trajectory_outside_the_fence_is_refused(vehicle):
    take_off(vehicle, 1.0)
    # Lower the ceiling under the vehicle: a breach of 0.4 m, and the default action lands.
    assert param_set(vehicle, "GF_ALT_MAX", 0.6).param_value == f32(0.6)
    texts, msgs = fly(vehicle, 8.0)
    breach = [t for t in texts if t.startswith("failsafe: geofence breached by")]
    assert len(breach) == 1 and breach[0].endswith(": landing"), texts
    hbs = vehicle_heartbeats(msgs)
    assert hbs and not hbs[-1].base_mode & ARMED, "not disarmed after the landing"
    # On the ground, a trajectory that leaves the fence (2 m east, past GF_EAST_MAX = 1 m) loads
    # but arming is refused with the reason.
    assert param_set(vehicle, "GF_ALT_MAX", 100.0).param_value == 100.0
    assert param_set(vehicle, "GF_EAST_MAX", 1.0).param_value == 1.0
    still = quintic(0.0, 0.0, 4.0)
    segments = [(4.0, still, quintic(0.0, 2.0, 4.0), still, [0.0] * 8), hold_segment(0.0, 2.0, 0.0, 0.0, 1.0)]
    assert upload(vehicle, 7, segments).result == M.CYB_TRAJECTORY_RESULT_ACCEPTED
    heartbeat(vehicle)
    ack = command(vehicle, M.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    assert ack.result != M.MAV_RESULT_ACCEPTED, ack
    texts, _ = fly(vehicle, 1.0)
    assert any("the loaded trajectory leaves the geofence" in t for t in texts), texts
