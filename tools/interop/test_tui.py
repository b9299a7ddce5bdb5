"""The terminal ground station end to end, in tmux: `cyb sim` starts its own SITL; the keys arm the
vehicle, take off, switch the outer loop to MPCTC, load, check and upload a Split-S on the plan
page, fly it, and on the tune page change an MPCTC weight while it flies; then land, and `q` quits.
Afterwards the terminal is restored and no SITL is left running. The flight's recording then plays
in `cyb replay`: the clock runs at the speed asked, pauses, seeks both ways, and the end of the log
shows the weight changed in flight."""

import os
import re
import shutil
import subprocess
import time

import pytest
from mcap.reader import make_reader

from cli import CYB, ROOT

pytestmark = pytest.mark.skipif(shutil.which("tmux") is None, reason="tmux is missing (tools/test.sh installs it)")

SESSION = "cyb-tui-test"
# A tmux server of our own (and no user config), so another run on the machine cannot interfere.
SERVER = f"cyb-tui-test-{os.getpid()}"


def tmux(*args, check=True):
    return subprocess.run(["tmux", "-L", SERVER, "-f", "/dev/null", *args],
                          capture_output=True, text=True, check=check).stdout


def screen():
    return tmux("capture-pane", "-t", SESSION, "-p")


def wait_screen(text, timeout, what):
    deadline, s = time.time() + timeout, ""
    while time.time() < deadline:
        s = screen()
        if text in s:
            return s
        time.sleep(0.2)
    raise AssertionError(f"{what}: {text!r} not on screen within {timeout} s:\n{s}")


def keys(*k):
    for key in k:
        tmux("send-keys", "-t", SESSION, key)
        time.sleep(0.25)


def descendants(pid):
    """The processes below `pid`, as (pid, command) pairs."""
    out = subprocess.run(["ps", "-e", "-o", "pid=,ppid=,args="], capture_output=True, text=True).stdout
    rows = [l.split(None, 2) for l in out.splitlines() if len(l.split(None, 2)) == 3]
    found, frontier = [], {str(pid)}
    while frontier:
        kids = [(p, a) for p, pp, a in rows if pp in frontier]
        found += kids
        frontier = {p for p, _ in kids}
    return found


def sitls(pane_pid):
    return [p for p, a in descendants(pane_pid) if "cyb-sitl run" in a]


def open_and_filter(page_key, title, words):
    """Opens a page by its key and types `/WORDS` Enter into its list's filter."""
    keys(page_key)
    wait_screen(title, 5, f"the page of {title}")
    keys("/")
    tmux("send-keys", "-t", SESSION, words, "Enter")


def tracking_now(s):
    """The control panel's tracking error now [m]."""
    lines = [l for l in s.splitlines() if "tracking" in l and " m now" in l]
    assert lines, s
    return float(lines[0].split("tracking", 1)[1].split("m now")[0].strip())


def replay_position(s):
    """The status bar's replay position, log length [s] and speed."""
    m = re.search(r"replay (\d+\.\d) / (\d+\.\d) s ×(\S+)", s.split("\n")[0])
    assert m, f"no replay position in the status bar:\n{s}"
    return float(m[1]), float(m[2]), m[3]


def wait_replay(check, what, timeout=5.0):
    """Until the status bar's replay position, length and speed pass `check`; returns them."""
    deadline, s = time.time() + timeout, ""
    while time.time() < deadline:
        s = screen()
        if check(*replay_position(s)):
            return replay_position(s)
        time.sleep(0.1)
    raise AssertionError(f"{what}: the replay is at {replay_position(s)}:\n{s}")


def replay_the_recording(log):
    """`cyb replay LOG` in the TUI (module docs)."""
    tmux("kill-session", "-t", SESSION, check=False)
    tmux("new-session", "-d", "-s", SESSION, "-x", "200", "-y", "55", "-c", str(ROOT),
         f"{CYB} replay {log} --speed 4; echo CYB-EXITED rc=$?; sleep 60")
    s = wait_screen("▶ replay", 10, "the replay playing")
    assert "Space pause" in s.splitlines()[-1], f"the footer recalls the replay's keys:\n{s}"
    p0, length, speed = replay_position(s)
    assert speed == "4" and length > 20, (p0, length, speed)
    time.sleep(1.0)
    p1, _, _ = replay_position(screen())
    assert 2.0 <= p1 - p0 <= 7.0, f"1 s at 4x moved the replay from {p0} to {p1} s"

    keys("Space")
    wait_screen("⏸ replay", 5, "Space pauses")
    paused, _, _ = replay_position(screen())
    time.sleep(1.0)
    assert replay_position(screen())[0] == paused, "the clock stands while paused"
    keys("Right", "Right", "Right")
    wait_replay(lambda p, _, __: abs(p - (paused + 15)) < 0.11, "Right seeks 5 s ahead")
    keys("Left", "Left")
    wait_replay(lambda p, _, __: abs(p - (paused + 5)) < 0.11, "Left seeks 5 s back")
    time.sleep(1.0)
    assert abs(replay_position(screen())[0] - (paused + 5)) < 0.11, "still paused after the seeks"

    # To the end, fast: the weight changed in flight is in the table the log holds.
    keys("]", "]", "]", "]")
    wait_replay(lambda _, __, speed: speed == "64", "] doubles the speed, up to 64")
    for _ in range(12):
        keys("S-Right")
    s = wait_screen("■ replay", 10, "the end of the log")
    assert "end of the log" in s.splitlines()[-1], s
    assert "mode disarmed" in s.splitlines()[0], f"the log ends landed and disarmed:\n{s}"
    open_and_filter("p", "6 Tuning", "w_contour")
    s = wait_screen("was 3000.0", 5, "the weight's row, filtered")
    assert "as the log has them" in s, f"the table says its values are the log's:\n{s}"
    row = [l for l in s.splitlines() if "MPC_W_CONTOUR" in l and "was 3000.0" in l]
    assert row and "2500.0" in row[0], f"the weight changed in flight, as logged:\n{s}"

    # No vehicle: the vehicle keys say so and open no confirmation.
    keys("Escape", "a")
    s = wait_screen("this is a replay of a log", 5, "a says there is no vehicle")
    assert "Arm the motors?" not in s, s
    keys("0")
    wait_replay(lambda p, _, __: p < 0.5, "0 goes back to the start")
    s = wait_screen("⏸ replay", 5, "paused at the start, as at the end")
    assert "disarmed" in s.splitlines()[0], f"the vehicle at the start of the log:\n{s}"
    keys("q")
    wait_screen("CYB-EXITED rc=0", 10, "the replay quits")
    assert "replay" not in screen().split("CYB-EXITED")[0], "the terminal was not restored"


def test_cyb_sim_fly_a_split_s_retune_mpctc_in_flight_land_and_quit_clean(tmp_path):
    assert CYB.exists(), f"{CYB} is missing"
    log = tmp_path / "tui.mcap"
    # From the repository's root, as the README runs it: the plan page lists missions/data.
    tmux("new-session", "-d", "-s", SESSION, "-x", "200", "-y", "55", "-c", str(ROOT),
         f"{CYB} sim --record {log}; echo CYB-EXITED rc=$?; sleep 60")
    try:
        pane = int(tmux("list-panes", "-t", SESSION, "-F", "#{pane_pid}").split()[0])
        wait_screen("phase disarmed", 20, "the TUI on the simulated vehicle")
        wait_screen("state healthy", 20, "the estimator ready")
        wait_screen("press a, then y, to arm", 5, "the screen says what to do next")
        assert "● REC" in screen().split("\n")[0], "--record shows in the status bar"
        children = sitls(pane)
        assert len(children) == 1, f"cyb sim started one SITL: {descendants(pane)}"

        keys("a")
        time.sleep(0.5)  # several redraws
        assert "ARMED" not in screen().split("\n")[0], "one key does not arm"
        keys("y")
        wait_screen("ARMED", 5, "armed after a, y")
        keys("t", "y")
        wait_screen("phase hover", 20, "hovering after the takeoff")

        # The outer loop to MPCTC, by the prompt.
        keys(":")
        tmux("send-keys", "-t", SESSION, "ctrl outer mpctc", "Enter")
        wait_screen("outer mpctc · inner indi", 5, "the control panel shows MPCTC flying")
        keys(":")
        tmux("send-keys", "-t", SESSION, "set INDI_RATE_K_X 90", "Enter")
        wait_screen("INDI_RATE_K_X = 90.0", 5, "the confirmed parameter value, set by the prompt")

        # The plan page: filter the list, load and check the Split-S, upload it.
        open_and_filter("m", "7 Trajectory", "indoor_splits_mid")
        keys("Enter")
        wait_screen("feasible against the vehicle's limits", 10, "the Split-S loaded and checked")
        keys("u")
        s = wait_screen("uploaded: id", 10, "the Split-S uploaded")
        assert "press f, then y, to fly it" in s, s
        keys("f")
        time.sleep(0.5)
        assert "phase trajectory" not in screen(), "one key does not fly"
        keys("y")
        wait_screen("phase trajectory", 10, "flying the Split-S")

        # The tune page, while it flies: find MPC_W_CONTOUR, step it once, then type a value.
        open_and_filter("p", "6 Tuning", "w_contour")
        keys("Enter")
        wait_screen("MPC_W_CONTOUR [0.0 … 10000.0 1/m², step 200.0] = 3000.0", 5, "the edit prompt with range and step")
        keys("Up")
        wait_screen("= 3200.0", 5, "Up steps the value")
        keys("C-u")
        tmux("send-keys", "-t", SESSION, "2500", "Enter")
        s = wait_screen("● was 3000.0", 5, "the value the vehicle confirmed, beside its startup value")
        row = [l for l in s.splitlines() if "MPC_W_CONTOUR" in l and "was 3000.0" in l]
        assert row and "2500.0" in row[0], s
        assert "phase trajectory" in s.splitlines()[0], f"still flying the Split-S when it changed:\n{s}"
        time.sleep(1.5)  # flown by MPCTC on the new weight
        s = screen()
        assert "outer mpctc · inner indi · no fallback" in s, f"MPCTC is not the one flying:\n{s}"
        now = tracking_now(s)
        assert 0.0 <= now < 0.3, now

        wait_screen("traj finished", 30, "the Split-S flown to its end")
        keys("l")
        wait_screen("phase disarmed", 40, "landed and disarmed")
        keys("q")
        wait_screen("CYB-EXITED rc=0", 10, "quit")
        s = screen()
        assert "Flight" not in s and "phase" not in s, f"the terminal was not restored:\n{s}"
        time.sleep(0.5)
        left = [p for p in children if subprocess.run(["kill", "-0", p], capture_output=True).returncode == 0]
        assert not left, f"the SITL child {left} was left running"

        # The recording, read by the Python mcap package: closed, with the planned path of the
        # upload and the uploaded segments beside the vehicle's stream.
        with open(log, "rb") as f:
            reader = make_reader(f, validate_crcs=True)
            summary = reader.get_summary()
            assert summary is not None, "the TUI finished its log on quit"
            topics = {c.topic: c.id for c in summary.channels.values()}
            counts = summary.statistics.channel_message_counts
            assert counts[topics["/plan"]] == 1 and counts[topics["/mavlink"]] > 5000, counts
            attachments = [a.name for a in reader.iter_attachments()]
            assert len(attachments) == 1 and attachments[0].startswith("trajectory-"), attachments
            meta = {m.name: m.metadata for m in reader.iter_metadata()}
            assert "cyb.parameters" in meta and int(meta["cyb.vehicle"]["system_id"]) == 1, meta

        replay_the_recording(log)
    finally:
        tmux("kill-server", check=False)


def test_sigterm_to_cyb_sim_restores_the_terminal_and_stops_the_sitl():
    tmux("new-session", "-d", "-s", SESSION, "-x", "160", "-y", "45",
         f"{CYB} sim; echo CYB-EXITED rc=$?; sleep 60")
    try:
        pane = int(tmux("list-panes", "-t", SESSION, "-F", "#{pane_pid}").split()[0])
        wait_screen("phase disarmed", 20, "the TUI on the simulated vehicle")
        procs = descendants(pane)
        cyb = [p for p, a in procs if a.split()[0] == str(CYB)]
        children = sitls(pane)
        assert len(cyb) == 1 and len(children) == 1, procs
        subprocess.run(["kill", "-TERM", cyb[0]], check=True)
        wait_screen("CYB-EXITED rc=0", 10, "cyb ends on SIGTERM")
        assert "phase" not in screen(), "the terminal was not restored"
        time.sleep(0.5)
        left = [p for p in children if subprocess.run(["kill", "-0", p], capture_output=True).returncode == 0]
        assert not left, f"the SITL child {left} was left running"
    finally:
        tmux("kill-server", check=False)
