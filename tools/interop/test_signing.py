"""MAVLink 2 signing end to end, with pymavlink's signing as the independent peer, against the real
`cyb-sitl run`: a key provisioned by SETUP_SIGNING over the trusted link (the pseudo-terminal),
unsigned, wrongly signed and replayed commands refused, the vehicle's own frames signed, the key
kept across a restart, and `cyb --key` against it (docs/signing.md)."""

import time

from cli import cyb
from conftest import Sitl, connect, free_udp_port
from mav import M, collect, wait

ARM = M.MAV_CMD_COMPONENT_ARM_DISARM


def start(tmp_path, *extra):
    """A SITL with a parameter file (so the key is stored beside it), a UDP link to pymavlink, one
    to `cyb` and the serial pseudo-terminal; returns it, the pymavlink UDP connection, the serial
    path and cyb's link string."""
    port, cyb_port = free_udp_port(), free_udp_port()
    conn = connect(f"udpin:127.0.0.1:{port}")
    sitl = Sitl(
        "--link", f"udpout:127.0.0.1:{port}", "--link", f"udpout:127.0.0.1:{cyb_port}",
        "--serial-pty", "--param-file", str(tmp_path / "vehicle.params"), *extra,
    )
    signing_line = sitl.wait_line("signing: ")
    serial = sitl.wait_line("serial: ").split(" ", 1)[1]
    sitl.wait_line("cyb-sitl: vehicle")
    return sitl, conn, serial, f"udpin:127.0.0.1:{cyb_port}", signing_line


def wait_ready(conn):
    hb = wait(conn, "HEARTBEAT", 10)
    assert hb is not None, "no heartbeat"
    deadline = time.time() + 15
    while hb.system_status != M.MAV_STATE_STANDBY:
        assert time.time() < deadline, f"never ready: {hb}"
        hb = wait(conn, "HEARTBEAT", 2) or hb


def drain(conn):
    """Reads past what the socket has buffered."""
    for _ in range(100_000):
        if conn.recv_match(blocking=False) is None:
            break


def armed(conn):
    """The armed flag of the next heartbeat sent after the call."""
    drain(conn)
    hb = wait(conn, "HEARTBEAT", 3)
    assert hb is not None, "no heartbeat"
    return bool(hb.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED)


def arm_frame(conn, on):
    """An arm/disarm COMMAND_LONG packed (and signed, when the connection signs) as bytes."""
    msg = conn.mav.command_long_encode(1, 1, ARM, 0, 1.0 if on else 0.0, 0, 0, 0, 0, 0, 0)
    return msg.pack(conn.mav)


def send_arm(conn, on, frame=None):
    """Sends an arm/disarm (or `frame` as it is) and returns the ACK's result."""
    conn.write(frame if frame is not None else arm_frame(conn, on))
    ack = wait(conn, "COMMAND_ACK", 3, lambda a: a.command == ARM)
    assert ack is not None, "no COMMAND_ACK"
    return ack.result


def sign(conn, key):
    conn.setup_signing(key, sign_outgoing=True, link_id=0)


def test_a_key_set_on_the_serial_link_guards_every_command_and_signs_the_vehicle(tmp_path):
    key_file = tmp_path / "gcs.key"
    cyb(None, "signing", "keygen", str(key_file), check=0)
    key = bytes.fromhex(key_file.read_text().strip())
    assert len(key) == 32
    sitl, conn, serial, _, line = start(tmp_path)
    try:
        assert line.startswith("signing: off"), line
        wait_ready(conn)
        # Over UDP, unsigned and without a key on the vehicle: not a trusted link.
        conn.mav.setup_signing_send(1, 1, key, int((time.time() - 1420070400) * 1e5))
        texts, _ = collect(conn, 1.0)
        assert any("SETUP_SIGNING refused: not on a trusted link" in t for t in texts), texts
        # Over the pseudo-terminal: taken.
        ser = connect(serial)
        ser.mav.setup_signing_send(1, 1, key, int((time.time() - 1420070400) * 1e5))
        texts, _ = collect(conn, 1.0)
        assert any("signing: key set" in t for t in texts), texts
        ser.close()

        # Unsigned arm: refused, counted in the reply, the vehicle stays disarmed.
        assert send_arm(conn, True) == M.MAV_RESULT_DENIED
        assert not armed(conn)
        # Under a wrong key the vehicle's frames do not verify: pymavlink drops them all.
        sign(conn, bytes(range(32)))
        bad_before = conn.mav.signing.badsig_count
        assert wait(conn, "HEARTBEAT", 1.5) is None
        assert conn.mav.signing.badsig_count > bad_before + 10
        # An arm signed with the wrong key (read back with the right one): refused.
        wrong = arm_frame(conn, True)
        sign(conn, key)
        assert send_arm(conn, True, frame=wrong) == M.MAV_RESULT_DENIED
        assert not armed(conn)

        # The right key: accepted; the vehicle's own frames verify under it, and pymavlink takes
        # no unsigned frame (no allow_unsigned_callback).
        captured = arm_frame(conn, True)
        assert send_arm(conn, True, frame=captured) == M.MAV_RESULT_ACCEPTED
        good_before = conn.mav.signing.goodsig_count
        assert armed(conn)
        assert conn.mav.signing.goodsig_count > good_before
        assert send_arm(conn, False) == M.MAV_RESULT_ACCEPTED
        assert not armed(conn)
        # The captured arm again, byte for byte: its timestamp is not newer. Refused.
        time.sleep(1.0)  # past the one-text-a-second limit of refusals
        drain(conn)
        conn.write(captured)
        texts, acks = collect(conn, 1.0, also=("COMMAND_ACK",))
        assert [a.result for a in acks if a.command == ARM] == [M.MAV_RESULT_DENIED], acks
        assert any("COMMAND_LONG from 255/190 refused: replayed timestamp" in t for t in texts), texts
        assert not armed(conn)
        # Reads are answered unsigned (the default policy).
        conn.mav.signing.sign_outgoing = False
        conn.mav.param_request_read_send(1, 1, b"MIS_TAKEOFF_ALT", -1)
        assert wait(conn, "PARAM_VALUE", 3, lambda p: p.param_id == "MIS_TAKEOFF_ALT") is not None
        conn.mav.signing.sign_outgoing = True
    finally:
        sitl.stop()
        conn.close()


def test_the_key_survives_a_restart_and_cyb_key_flies_while_cyb_without_is_refused(tmp_path):
    key_file = tmp_path / "gcs.key"
    cyb(None, "signing", "keygen", str(key_file), check=0)
    key = bytes.fromhex(key_file.read_text().strip())
    # Provisioned with `cyb signing setup` over the serial link, then the vehicle restarts.
    sitl, conn, serial, link, _ = start(tmp_path)
    try:
        wait_ready(conn)
        r = cyb(f"serial:{serial}:921600", "signing", "setup", str(key_file), "--json", check=0)
        assert r.json()["ok"], r
    finally:
        sitl.stop()
        conn.close()
    assert (tmp_path / "vehicle.params.signing").exists()
    sitl, conn, serial, link, line = start(tmp_path)
    try:
        assert line.startswith("signing: on"), line
        sign(conn, key)
        wait_ready(conn)
        conn.mav.signing.sign_outgoing = False
        assert send_arm(conn, True) == M.MAV_RESULT_DENIED, "unsigned arm after the restart"
        conn.mav.signing.sign_outgoing = True

        # cyb without the key: refused, saying why (cyb's own hint; the vehicle's reason too once
        # its one-text-a-second limit allows).
        r = cyb(link, "arm", check=1)
        assert "pass --key FILE" in r.err, r
        assert not armed(conn)
        time.sleep(1.0)
        r = cyb(link, "params", "set", "MIS_TAKEOFF_ALT", "2.5", check=1)
        assert "PARAM_SET from 255/190 refused: unsigned" in r.err, r
        # cyb with it: arm, disarm, and a parameter set, confirmed.
        cyb(link, "--key", str(key_file), "arm", check=0)
        assert armed(conn)
        cyb(link, "--key", str(key_file), "disarm", check=0)
        r = cyb(link, "--key", str(key_file), "params", "set", "MIS_TAKEOFF_ALT", "2.5", check=0)
        conn.mav.param_request_read_send(1, 1, b"MIS_TAKEOFF_ALT", -1)
        p = wait(conn, "PARAM_VALUE", 3, lambda p: p.param_id == "MIS_TAKEOFF_ALT")
        assert p is not None and abs(p.param_value - 2.5) < 1e-6, p
        # A wrong key file: a clear error naming it.
        bad = tmp_path / "bad.key"
        bad.write_text("not-a-key\n")
        r = cyb(link, "--key", str(bad), "status", check=2)
        assert "bad.key" in r.err and "64 hexadecimal digits" in r.err, r
    finally:
        sitl.stop()
        conn.close()
