"""End-to-end tests of the `cyb` ground station against the real `cyb-sitl run`, over UDP and over
the pseudo-terminal serial link: parameters, a flown mission, arming and kill, and the errors a
user meets. Each test runs `cyb` as a subprocess and reads its exit code and its --json output."""

import re
import time
from pathlib import Path

import pytest

from cli import ROOT, cyb, status, wait_status
from conftest import Sitl, free_tcp_port, free_udp_port

SLOW_MISSION = ROOT / "missions" / "data" / "indoor_circle_slow.toml"


def start_vehicle(tmp_path, transport):
    port = free_udp_port()
    sitl = Sitl("--link", f"udpout:127.0.0.1:{port}", "--serial-pty", "--param-file", str(tmp_path / "vehicle.params"))
    serial = sitl.wait_line("serial: ").split(" ", 1)[1]
    sitl.wait_line("cyb-sitl: vehicle")
    link = f"udpin:127.0.0.1:{port}" if transport == "udp" else f"serial:{serial}:921600"
    wait_status(link, lambda s: s["system_status"] == "standby", 20, "estimator ready")
    return sitl, link


@pytest.fixture(params=["udp", "serial"])
def vehicle_link(request, tmp_path):
    sitl, link = start_vehicle(tmp_path, request.param)
    yield link
    sitl.stop()


@pytest.fixture
def udp_link(tmp_path):
    sitl, link = start_vehicle(tmp_path, "udp")
    yield link
    sitl.stop()


def test_status_json_has_the_documented_keys(udp_link):
    s = status(udp_link)
    for key in ("armed", "mode", "phase", "system_status", "position_ned_m", "trajectory", "controller", "link"):
        assert key in s, s
    assert (s["armed"], s["mode"], s["phase"]) == (False, "disarmed", "disarmed")
    link = s["link"]
    assert link["heartbeat_age_s"] is not None and link["heartbeat_age_s"] < 1.5, link
    assert link["msgs_per_s"] > 50, link
    assert link["loss_pct"] == 0.0, link


def test_parameter_round_trip_save_change_load_diff_is_empty(vehicle_link, tmp_path):
    saved = tmp_path / "saved.toml"
    r = cyb(vehicle_link, "params", "save", str(saved), "--json", check=0).json()
    assert r["count"] >= 100, r
    text = saved.read_text()
    assert "INDI_RATE_K_X = " in text and "# " in text, text[:400]

    before = {p["name"]: p["value"] for p in cyb(vehicle_link, "params", "list", "--json", check=0).json()["params"]}
    changes = {"INDI_RATE_K_X": 37.0, "MIS_TAKEOFF_ALT": 1.25, "COM_DISARM_IDLE": before["COM_DISARM_IDLE"] + 1}
    for name, value in changes.items():
        r = cyb(vehicle_link, "params", "set", name, str(value), "--json", check=0).json()
        assert r["value"] == pytest.approx(value), r

    d = cyb(vehicle_link, "params", "diff", str(saved), "--json", check=0).json()
    assert sorted(x["name"] for x in d["differences"]) == sorted(changes), d
    for x in d["differences"]:
        assert x["vehicle"] == pytest.approx(changes[x["name"]]) and x["file"] == pytest.approx(before[x["name"]]), x

    r = cyb(vehicle_link, "params", "load", str(saved), "--json", check=0).json()
    assert sorted(r["written"]) == sorted(changes) and r["refused"] == [], r
    d = cyb(vehicle_link, "params", "diff", str(saved), "--json", check=0).json()
    assert d["differences"] == [], d
    human = cyb(vehicle_link, "params", "diff", str(saved), check=0)
    assert "no differences" in human.out, human


def test_slow_mission_uploaded_flown_to_completion_and_landed(vehicle_link):
    cyb(vehicle_link, "arm", check=0)
    cyb(vehicle_link, "takeoff", "1.0", "--wait", check=0)
    s = status(vehicle_link)
    assert s["phase"] == "hover" and s["armed"], s
    hover = s["position_ned_m"]
    assert hover[2] == pytest.approx(-1.0, abs=0.15), s

    up = cyb(vehicle_link, "traj", "upload", str(SLOW_MISSION), "--frame", "relative", "--json", check=0).json()
    assert up["result"] == "ACCEPTED" and up["crc32"] == up["vehicle_crc32"], up
    s = status(vehicle_link)
    assert s["trajectory"]["state"] == "loaded" and s["trajectory"]["crc32"] == up["crc32"], s

    cyb(vehicle_link, "fly", check=0)
    s = wait_status(vehicle_link, lambda s: s["phase"] == "trajectory", 5, "trajectory started")
    watched = cyb(vehicle_link, "watch", "progress", "controller", "--count", "6", "--json", check=0).json_lines()
    assert {w["name"] for w in watched} <= {"CYB_TRAJECTORY_PROGRESS", "CYB_CONTROLLER_STATUS"} and len(watched) == 6
    errors = [w["msg"]["tracking_error"] for w in watched if w["name"] == "CYB_CONTROLLER_STATUS"]
    assert errors and max(errors) < 0.2, watched
    s = wait_status(vehicle_link, lambda s: s["trajectory"]["state"] == "finished", 40, "trajectory finished")
    assert s["phase"] == "hover", s
    # Relative: the circle starts and ends where the vehicle hovered.
    end = s["position_ned_m"]
    assert max(abs(a - b) for a, b in zip(end, hover)) < 0.15, (end, hover)

    cyb(vehicle_link, "land", "--wait", check=0)
    s = status(vehicle_link)
    assert (s["phase"], s["armed"]) == ("disarmed", False), s
    assert s["position_ned_m"][2] == pytest.approx(0.0, abs=0.1), s


def test_the_learned_policy_is_selected_and_flies_the_uploaded_mission(udp_link):
    # `nn` is one more compiled-in outer loop: selected on the ground like any other, it flies the
    # takeoff, the uploaded circle and the landing (docs/nn.md).
    cyb(udp_link, "ctrl", "set", "--outer", "nn", check=0)
    ctrl = cyb(udp_link, "ctrl", "list", "--json", check=0).json()
    assert ctrl["outer"]["selected"] == "nn" and "nn" in ctrl["outer"]["compiled"], ctrl
    cyb(udp_link, "arm", check=0)
    cyb(udp_link, "takeoff", "1.0", "--wait", check=0)
    s = status(udp_link)
    assert s["phase"] == "hover" and s["position_ned_m"][2] == pytest.approx(-1.0, abs=0.15), s
    cyb(udp_link, "traj", "upload", str(SLOW_MISSION), "--frame", "relative", check=0)
    cyb(udp_link, "fly", check=0)
    wait_status(udp_link, lambda s: s["phase"] == "trajectory", 5, "trajectory started")
    watched = cyb(udp_link, "watch", "controller", "--count", "5", "--json", check=0).json_lines()
    errors = [w["msg"]["tracking_error"] for w in watched]
    assert errors and max(errors) < 0.2, watched
    s = wait_status(udp_link, lambda s: s["trajectory"]["state"] == "finished", 40, "trajectory finished")
    assert s["phase"] == "hover", s
    cyb(udp_link, "land", "--wait", check=0)
    s = status(udp_link)
    assert (s["phase"], s["armed"]) == ("disarmed", False), s
    assert cyb(udp_link, "ctrl", "list", "--json", check=0).json()["outer"]["selected"] == "nn"


def test_arm_disarm_and_kill(vehicle_link):
    r = cyb(vehicle_link, "arm", "--json", check=0).json()
    assert r["ok"] and r["result"] == "ACCEPTED", r
    assert status(vehicle_link)["phase"] == "idle"
    cyb(vehicle_link, "disarm", check=0)
    assert status(vehicle_link)["armed"] is False

    cyb(vehicle_link, "arm", check=0)
    cyb(vehicle_link, "takeoff", "1.5", check=0)
    wait_status(vehicle_link, lambda s: s["position_ned_m"][2] < -0.5, 10, "climbing")
    # Off a terminal, kill needs --yes and sends nothing without it.
    r = cyb(vehicle_link, "kill", check=2)
    assert "--yes" in r.err, r
    assert status(vehicle_link)["armed"] is True
    # A plain disarm in the air is refused by the vehicle: exit code 1, with its reason.
    r = cyb(vehicle_link, "disarm", check=1)
    assert "refused" in r.err, r
    cyb(vehicle_link, "kill", "--yes", check=0)
    s = status(vehicle_link)
    assert (s["armed"], s["phase"]) == (False, "disarmed"), s


def test_refusals_exit_1_with_the_vehicles_reason(udp_link):
    r = cyb(udp_link, "takeoff", check=1)
    assert "takeoff refused" in r.err and ("DENIED" in r.err or "TEMPORARILY_REJECTED" in r.err), r
    r = cyb(udp_link, "ctrl", "set", "--outer", "lqr", "--json", check=2)
    assert "unknown outer controller 'lqr'" in r.err and "nn" in r.err, r
    assert r.json()["error"]["kind"] == "input", r


def test_bad_input_gets_a_clear_message_and_exit_2(udp_link, tmp_path):
    r = cyb(udp_link, "params", "set", "INDI_RATE_KX", "10", check=2)
    assert "no parameter is named 'INDI_RATE_KX'" in r.err and "INDI_RATE_K_X" in r.err, r
    r = cyb(udp_link, "params", "set", "INDI_RATE_K_X", "900", check=2)
    assert "INDI_RATE_K_X = 900" in r.err and "allowed 1" in r.err, r
    assert status(udp_link)["armed"] is False

    bad = tmp_path / "bad.toml"
    bad.write_text("INDI_RATE_K_X = 50\nINDI_RATE_K_Y = = 3\n")
    r = cyb(udp_link, "params", "load", str(bad), check=2)
    assert "bad.toml:2" in r.err and "TOML" in r.err, r
    ranged = tmp_path / "ranged.toml"
    ranged.write_text("INDI_RATE_K_X = 50\nINDI_RATE_K_Y = 900\nNOT_A_PARAM = 1\n")
    r = cyb(udp_link, "params", "load", str(ranged), check=2)
    assert "ranged.toml:2" in r.err and "INDI_RATE_K_Y = 900" in r.err and "ranged.toml:3" in r.err, r
    # Nothing was half applied.
    assert cyb(udp_link, "params", "get", "INDI_RATE_K_X", "--json", check=0).json()["params"][0]["value"] != 50

    r = cyb(udp_link, "traj", "upload", str(tmp_path / "missing.toml"), check=2)
    assert "missing.toml" in r.err, r

    timeopt = ROOT / "missions" / "data" / "indoor_splits_timeopt.toml"
    fast = tmp_path / "too_fast.toml"
    text = timeopt.read_text()
    # The same waypoints in a tenth of the time: far beyond any limit.
    fast.write_text(re.sub(r"t_s = ([0-9.]+)", lambda m: f"t_s = {float(m.group(1)) / 10:.4f}", text))
    r = cyb(udp_link, "traj", "upload", str(fast), check=2)
    assert "infeasible" in r.err and "segment" in r.err and "TRJ_" in r.err, r
    s = status(udp_link)
    assert s["trajectory"]["state"] == "none", s


def test_no_vehicle_on_the_link_exits_3():
    port = free_udp_port()
    t0 = time.time()
    r = cyb(f"udpin:127.0.0.1:{port}", "status", "--timeout", "1", "--json", check=3)
    assert time.time() - t0 < 5
    assert "no vehicle on udpin:127.0.0.1" in r.err and r.json()["error"]["kind"] == "link", r
    r = cyb("serial:/dev/nonexistent-tty:57600", "status", check=3)
    assert "/dev/nonexistent-tty" in r.err, r
    r = cyb("udpin:nowhere", "status", check=2)
    assert "expected udpin:HOST:PORT" in r.err, r


def test_sysid_picks_one_of_two_vehicles_on_one_link():
    port = free_udp_port()
    link = f"udpin:127.0.0.1:{port}"
    sitls = [Sitl("--link", f"udpout:127.0.0.1:{port}", "--system-id", str(n)) for n in (1, 2)]
    try:
        for s in sitls:
            s.wait_line("cyb-sitl: vehicle")
        time.sleep(1.5)  # both have sent heartbeats
        for n in (1, 2):
            s = cyb(link, "--sysid", str(n), "status", "--json", check=0).json()
            assert s["system_id"] == n, s
        r = cyb(link, "--sysid", "3", "status", "--timeout", "1.5", check=3)
        assert "heard system(s) 1, 2, but not --sysid 3" in r.err, r
        r = cyb(link, "status", "--timeout", "3", check=0)
        assert "several" in r.err and "--sysid" in r.err, r
    finally:
        for s in sitls:
            s.stop()


def test_tcp_links_both_ways():
    port = free_tcp_port()
    sitl = Sitl("--link", f"tcpin:127.0.0.1:{port}")
    try:
        sitl.wait_line("cyb-sitl: vehicle")
        s = wait_status(f"tcpout:127.0.0.1:{port}", lambda s: s["system_status"] == "standby", 20, "ready")
        assert s["link"]["link"] == f"tcpout:127.0.0.1:{port}" and s["link"]["received"] > 0, s
        ctrl = cyb(f"tcpout:127.0.0.1:{port}", "ctrl", "list", "--json", check=0).json()
        assert ctrl["inner"]["selected"] == "indi" and "pid" in ctrl["inner"]["compiled"], ctrl
    finally:
        sitl.stop()
    r = cyb(f"tcpout:127.0.0.1:{port}", "status", check=3)
    assert f"tcpout:127.0.0.1:{port}" in r.err and "refused" in r.err.lower(), r
