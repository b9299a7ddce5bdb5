"""Position fixes over MAVLink, as a board gets them: `cyb-sitl run --position-source mavlink` has
no simulated position sensor, and pymavlink plays the motion-capture bridge. It turns the SITL's
SIM_STATE (the truth) into ODOMETRY messages, the way a MoCap relay sends a tracked rigid body.
Without them the vehicle does not arm. With them it arms, takes off and hovers, and its estimate
follows the truth. When they stop, the position failsafe lands it."""

import math
import time

from pymavlink import mavutil

from conftest import Sitl, connect, free_udp_port
from mav import M

EARTH_RADIUS_M = 6378137.0
NAN = float("nan")


class MocapBridge:
    """A MoCap system on the link: each SIM_STATE becomes an ODOMETRY fix (local NED, relative to
    where the vehicle booted; body FRD; stamped 0, "sampled on arrival")."""

    def __init__(self, conn):
        self.conn = conn
        self.origin = None
        self.sending = True
        self.sent = 0
        self.truth_ned = None

    def ned_of(self, s):
        lat, lon = s.lat_int * 1e-7, s.lon_int * 1e-7
        if self.origin is None:
            self.origin = (lat, lon, s.alt)
        lat0, lon0, alt0 = self.origin
        north = math.radians(lat - lat0) * EARTH_RADIUS_M
        east = math.radians(lon - lon0) * EARTH_RADIUS_M * math.cos(math.radians(lat0))
        return north, east, -(s.alt - alt0)

    def on(self, m):
        if m.get_type() != "SIM_STATE":
            return
        self.truth_ned = self.ned_of(m)
        if not self.sending:
            return
        n, e, d = self.truth_ned
        covariance = [NAN] + [0.0] * 20
        self.conn.mav.odometry_send(
            0, M.MAV_FRAME_LOCAL_NED, M.MAV_FRAME_BODY_FRD, n, e, d, [m.q1, m.q2, m.q3, m.q4],
            NAN, NAN, NAN, NAN, NAN, NAN, covariance, covariance, 0, M.MAV_ESTIMATOR_TYPE_MOCAP, 100,
        )
        self.sent += 1

    def run(self, seconds, also=()):
        """`seconds` of the link, bridging; a GCS heartbeat every 0.5 s. Returns the STATUSTEXTs and
        the messages of the types in `also`."""
        texts, others = [], []
        end, beat = time.time() + seconds, 0.0
        while time.time() < end:
            if time.time() >= beat:
                self.conn.mav.heartbeat_send(M.MAV_TYPE_GCS, M.MAV_AUTOPILOT_INVALID, 0, 0, 0)
                beat = time.time() + 0.5
            m = self.conn.recv_match(blocking=True, timeout=0.05)
            if m is None:
                continue
            self.on(m)
            if m.get_type() == "STATUSTEXT":
                texts.append(m.text)
            elif m.get_type() in also:
                others.append(m)
        return texts, others

    def command(self, cmd, *params, timeout=3.0):
        p = list(params) + [0.0] * (7 - len(params))
        self.conn.mav.command_long_send(1, 1, cmd, 0, *p)
        end = time.time() + timeout
        while time.time() < end:
            _, acks = self.run(0.05, also=("COMMAND_ACK",))
            for a in acks:
                if a.command == cmd:
                    return a
        raise AssertionError(f"no COMMAND_ACK for {cmd}")


def test_mocap_over_odometry_flies_the_vehicle_and_losing_it_lands(tmp_path):
    port = free_udp_port()
    conn = connect(f"udpin:127.0.0.1:{port}")
    sitl = Sitl("--link", f"udpout:127.0.0.1:{port}", "--position-source", "mavlink")
    try:
        sitl.wait_line("cyb-sitl: vehicle")
        assert conn.wait_heartbeat(timeout=10) is not None, "no heartbeat"
        bridge = MocapBridge(conn)

        # No fixes yet: there is no position, so arming is refused.
        bridge.sending = False
        bridge.run(2.0)
        ack = bridge.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1)
        assert ack.result != M.MAV_RESULT_ACCEPTED, "armed without a position source"

        # The bridge on: the estimate converges on the truth and the vehicle arms.
        bridge.sending = True
        _, msgs = bridge.run(4.0, also=("LOCAL_POSITION_NED", "HEARTBEAT"))
        assert bridge.sent > 100, f"only {bridge.sent} fixes sent"
        ready = [h for h in msgs if h.get_type() == "HEARTBEAT" and h.get_srcSystem() == 1]
        assert ready and ready[-1].system_status == mavutil.mavlink.MAV_STATE_STANDBY, ready[-1:]
        ack = bridge.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1)
        assert ack.result == M.MAV_RESULT_ACCEPTED, ack
        ack = bridge.command(M.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, 0, 0, 0, 1.0)
        assert ack.result == M.MAV_RESULT_ACCEPTED, ack
        _, msgs = bridge.run(5.0, also=("LOCAL_POSITION_NED",))
        est = [m for m in msgs if m.get_type() == "LOCAL_POSITION_NED"]
        assert est and est[-1].z < -0.8, f"did not climb: {[round(m.z, 2) for m in est[-5:]]}"
        n, e, d = bridge.truth_ned
        assert d < -0.8, f"the truth did not climb: {bridge.truth_ned}"
        off_m = math.dist((est[-1].x, est[-1].y, est[-1].z), (n, e, d))
        assert off_m < 0.05, f"estimate {est[-1]} is {off_m:.3f} m from the truth {bridge.truth_ned}"

        # The MoCap stops: the position failsafe lands the vehicle, and it disarms on the floor.
        # On dead reckoning, then on attitude alone once its position is too uncertain, the descent
        # takes a while: up to 40 s are allowed, and the wait ends at the disarm.
        bridge.sending = False
        texts, armed, deadline = [], True, time.time() + 40.0
        while armed and time.time() < deadline:
            t, msgs = bridge.run(1.0, also=("HEARTBEAT",))
            texts += t
            beats = [h for h in msgs if h.get_srcSystem() == 1]
            armed = not beats or bool(beats[-1].base_mode & mavutil.mavlink.MAV_MODE_FLAG_SAFETY_ARMED)
        said = " | ".join(texts)
        assert "failsafe: no position fix" in said and "landing" in said, said
        assert not armed, f"still armed 40 s after the fixes stopped: {said}"
        assert bridge.truth_ned[2] > -0.1, f"not on the floor: {bridge.truth_ned}"
    finally:
        sitl.stop()
        conn.close()
