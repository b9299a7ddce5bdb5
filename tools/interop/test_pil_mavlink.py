"""The MAVLink endpoint inside the PIL firmware: pymavlink against `cyb-sitl run --pil`, where the
flight stack and its endpoint run as Thumb-2 code in `qemu-system-arm -M mps2-an500` and the host
only bridges the firmware's UART1 to UDP. Skipped (with the reason) when QEMU or the firmware ELF
is missing, as firmware/sitl/tests/pil.rs skips; the ELF is built by
`cargo build --release -p cyb-pil-fw --target thumbv7em-none-eabihf` (that test builds it in CI).
About 65 s on the shared 2-core machine (the lockstep flight is 45 s of it)."""

import json
import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest

from conftest import ROOT, Sitl, connect, free_udp_port
from mav import M, command, f32, hold_segment, param_set, upload, wait

QEMU = "qemu-system-arm"


def elf():
    target = Path(os.environ["CARGO_TARGET_DIR"]) if "CARGO_TARGET_DIR" in os.environ else ROOT / "target"
    return target / "thumbv7em-none-eabihf" / "release" / "cyb-pil-fw"


def skip_reason():
    if shutil.which(QEMU) is None:
        return f"{QEMU} is not installed (apt-get install qemu-system-arm)"
    if not elf().is_file():
        return (
            f"{elf()} is missing: cargo build --release -p cyb-pil-fw --target thumbv7em-none-eabihf"
        )
    return None


def children(pid):
    """The process ids whose parent is `pid`."""
    kids = []
    for task in Path(f"/proc/{pid}/task").iterdir():
        kids += [int(k) for k in (task / "children").read_text().split()]
    return kids


def start(*args):
    """`cyb-sitl run --pil` sending to a pymavlink udpin, and the connection once it is STANDBY."""
    port = free_udp_port()
    conn = connect(f"udpin:127.0.0.1:{port}")
    sitl = Sitl("--pil", "--pil-elf", str(elf()), "--link", f"udpout:127.0.0.1:{port}", *args)
    line = sitl.wait_line("cyb-sitl: vehicle", timeout=30)
    conn.sitl = sitl
    conn.boot_line = line
    hb = conn.wait_heartbeat(timeout=30)
    assert hb is not None, "no heartbeat from the firmware"
    deadline = time.time() + 60
    while hb.system_status != M.MAV_STATE_STANDBY:
        assert time.time() < deadline, f"never ready: {hb}"
        hb = conn.recv_match(type="HEARTBEAT", blocking=True, timeout=5) or hb
    return conn


def param_table(conn, timeout=30.0):
    """The whole table as {name: value}, by PARAM_REQUEST_LIST, and the count the vehicle states."""
    conn.mav.param_request_list_send(1, 1)
    values, count, deadline = {}, None, time.time() + timeout
    while time.time() < deadline and (count is None or len(values) < count):
        p = conn.recv_match(type="PARAM_VALUE", blocking=True, timeout=1)
        if p is not None:
            values[p.param_id] = p.param_value
            count = p.param_count
    return values, count


@pytest.fixture
def pil():
    reason = skip_reason()
    if reason:
        pytest.skip(reason)
    conn = start()
    yield conn
    conn.sitl.stop()
    conn.close()


def test_the_firmware_in_qemu_is_a_mavlink_vehicle_a_ground_station_can_fly(pil):
    t0 = time.time()
    assert "emulated Cortex-M7" in pil.boot_line, pil.boot_line
    hb = wait(pil, "HEARTBEAT", 10)
    assert hb.type == M.MAV_TYPE_QUADROTOR and hb.autopilot == M.MAV_AUTOPILOT_GENERIC
    assert hb.get_srcSystem() == 1 and hb.get_srcComponent() == 1
    assert not hb.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED

    # The firmware's table is the SITL's: same names, count and defaults.
    values, count = param_table(pil)
    assert count == len(values), (count, len(values))
    port = free_udp_port()
    ref = connect(f"udpin:127.0.0.1:{port}")
    sitl = Sitl("--link", f"udpout:127.0.0.1:{port}")
    try:
        sitl.wait_line("cyb-sitl: vehicle")
        assert ref.wait_heartbeat(timeout=10) is not None
        sitl_values, sitl_count = param_table(ref)
    finally:
        sitl.stop()
        ref.close()
    assert count == sitl_count, (count, sitl_count)
    assert values == sitl_values, {k: (values.get(k), v) for k, v in sitl_values.items() if values.get(k) != v}

    # A set applied in the firmware, then read back by name.
    assert values["MIS_TAKEOFF_ALT"] != f32(1.3)
    echo = param_set(pil, "MIS_TAKEOFF_ALT", 1.3)
    assert echo is not None and echo.param_value == f32(1.3), echo
    pil.mav.param_request_read_send(1, 1, b"MIS_TAKEOFF_ALT", -1)
    read = wait(pil, "PARAM_VALUE", 10, lambda p: p.param_id == "MIS_TAKEOFF_ALT")
    assert read is not None and read.param_value == f32(1.3), read

    # A trajectory upload, checked and accepted by the firmware's endpoint (CRC, continuity).
    ack = upload(pil, 7, [hold_segment(0.0, 0.0, -1.3, 0.0, 1.0) for _ in range(10)], timeout=60)
    assert ack.result == M.CYB_TRAJECTORY_RESULT_ACCEPTED, ack

    # Arm and take off: the firmware's telemetry climbs to the altitude just set.
    assert command(pil, M.MAV_CMD_COMPONENT_ARM_DISARM, 1, timeout=10).result == M.MAV_RESULT_ACCEPTED
    assert command(pil, M.MAV_CMD_NAV_TAKEOFF, timeout=10).result == M.MAV_RESULT_ACCEPTED
    ground = wait(pil, "LOCAL_POSITION_NED", 10)
    assert ground is not None and ground.z > -0.2, ground
    top = wait(pil, "LOCAL_POSITION_NED", 60, lambda p: p.z < -1.2)
    assert top is not None, "never climbed towards the 1.3 m set"
    hb = wait(pil, "HEARTBEAT", 10)
    assert hb.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED

    # The endpoint lives in the emulator: freeze QEMU and the telemetry stops; thaw it, it resumes.
    qemu = [k for k in children(pil.sitl.proc.pid) if Path(f"/proc/{k}/comm").read_text().strip() == QEMU]
    assert len(qemu) == 1, qemu
    os.kill(qemu[0], signal.SIGSTOP)
    try:
        time.sleep(0.5)
        while pil.recv_match(blocking=False) is not None:
            pass
        assert wait(pil, "LOCAL_POSITION_NED", 2) is None, "telemetry while the emulator was frozen"
    finally:
        os.kill(qemu[0], signal.SIGCONT)
    assert wait(pil, "LOCAL_POSITION_NED", 10) is not None, "no telemetry after the thaw"
    print(f"PIL MAVLink test: {time.time() - t0:.1f} s after STANDBY")

    # The pace, said every 10 s of wall time: sim time slower than real time, never faster.
    pil.sitl.stop()
    lines = pil.sitl.lines + pil.sitl.proc.stdout.read().splitlines()
    pace = [line for line in lines if line.startswith("pil: sim ")]
    assert pace, lines
    ratio = float(pace[-1].split(", ")[1].split("x")[0])
    assert 0.0 < ratio <= 1.05, pace
    print(pace[-1])


def test_run_pil_refuses_what_the_firmware_cannot_do(tmp_path):
    # Refused before QEMU starts, so this needs neither QEMU nor the ELF.
    for args, needle in [
        (["--param-file", str(tmp_path / "p.bin")], "--param-file"),
        (["--system-id", "7"], "--system-id 7"),
        (["--fault", "motor:2:0@5+3"], "--fault"),
        (["--position-source", "mavlink"], "--position-source mavlink"),
    ]:
        sitl = Sitl("--pil", "--pil-elf", str(elf()), *args)
        out, _ = sitl.proc.communicate(timeout=10)
        assert sitl.proc.returncode != 0, out
        assert f"--pil: {needle}" in out, out


SHORT_MISSION = """format_version = 1
name = "pil_short"
env = "indoor"
shape = "line"
speed = "slow"
start_m = [0.0, 0.0, 1.0]

[[waypoint]]
t_s = 2.0
position_m = [1.0, 0.0, 1.0]
"""


def test_a_ground_station_watches_a_lockstep_flight_without_changing_it(tmp_path):
    """`fly --pil --link`: pymavlink hears the firmware fly a short mission (10 s of sim time,
    about 45 s of wall time), sending nothing, and the report is the in-process SITL's."""
    reason = skip_reason()
    if reason:
        pytest.skip(reason)
    mission = tmp_path / "short.toml"
    mission.write_text(SHORT_MISSION)
    fly = [str(ROOT / "target" / "release" / "cyb-sitl"), "fly", "--mission", str(mission), "--json"]
    sitl = json.loads(subprocess.run(fly, check=True, capture_output=True, text=True).stdout)
    port = free_udp_port()
    conn = connect(f"udpin:127.0.0.1:{port}")
    proc = subprocess.Popen(
        fly + ["--pil", "--pil-elf", str(elf()), "--link", f"udpout:127.0.0.1:{port}"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    armed, lowest_z, positions = False, 0.0, 0
    try:
        deadline = time.time() + 120
        while proc.poll() is None and time.time() < deadline:
            m = conn.recv_match(type=["HEARTBEAT", "LOCAL_POSITION_NED"], blocking=True, timeout=0.5)
            if m is None:
                continue
            if m.get_type() == "HEARTBEAT":
                armed |= bool(m.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED)
            else:
                positions += 1
                lowest_z = min(lowest_z, m.z)
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
        conn.close()
    assert proc.returncode == 0, err
    assert armed, "no armed heartbeat during the flight"
    assert positions > 50 and lowest_z < -0.8, (positions, lowest_z)
    pil = json.loads(out)
    assert pil["completed"] is True
    for k in ("wall_time_s", "realtime_factor"):
        sitl.pop(k)
        pil.pop(k)
    assert pil == sitl
