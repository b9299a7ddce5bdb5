"""`cyb log plot` end to end: `cyb record` against the real `cyb-sitl run` while `cyb` flies the
Split-S and then a circle, the figures drawn from those logs and read back by an independent PNG
decoder (Pillow). The pixels are found through the panel boxes and axis ranges `--json` reports,
and checked against values computed elsewhere: the mean tracking error from `cyb log summary`,
the executed path's extent from the Foxglove poses read by the Python `mcap` package. A log with
no flown trajectory, a wrong extension and an unwritable output are refused, naming the file."""

import json
import signal
import subprocess
import time

import pytest
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory
from PIL import Image

from cli import CYB, ROOT, cyb, wait_status
from conftest import Sitl, free_udp_port

SPLIT_S = ROOT / "missions" / "data" / "indoor_splits_mid.toml"
CIRCLE = ROOT / "missions" / "data" / "indoor_circle_mid.toml"
# The figure's colours (gcs/src/plot/mod.rs), looked for exactly.
PLAN = (105, 105, 120)
MEAN = (214, 39, 40)
# The envelope's first two marker colours (gcs/src/plot/envelope_figure.rs).
MARKERS = [(31, 119, 180), (255, 127, 14)]


@pytest.fixture(scope="module")
def flights(tmp_path_factory):
    """A Split-S log, a circle log and a log of the vehicle standing on the ground, all from one
    SITL that answers every ground station it hears."""
    tmp = tmp_path_factory.mktemp("plot")
    port = free_udp_port()
    sitl = Sitl("--link", f"udpin:127.0.0.1:{port}")
    try:
        sitl.wait_line("cyb-sitl: vehicle")
        link = f"udpout:127.0.0.1:{port}"
        wait_status(link, lambda s: s["system_status"] == "standby", 20, "estimator ready")
        logs = {"ground": tmp / "ground.mcap", "splits": tmp / "indoor_splits_mid.mcap",
                "circle": tmp / "indoor_circle_mid.mcap"}
        with recording(link, logs["ground"]):
            time.sleep(3.0)
        with recording(link, logs["splits"]):
            cyb(link, "arm", check=0)
            cyb(link, "takeoff", "1.0", "--wait", check=0)
            cyb(link, "traj", "upload", str(SPLIT_S), "--frame", "relative", check=0)
            cyb(link, "fly", "--wait", timeout=90, check=0)
        with recording(link, logs["circle"]):
            cyb(link, "traj", "upload", str(CIRCLE), "--frame", "relative", check=0)
            cyb(link, "fly", "--wait", timeout=90, check=0)
            cyb(link, "land", "--wait", timeout=60, check=0)
        yield logs
    finally:
        sitl.stop()


class recording:
    """`cyb record -o PATH` for the body of a `with`, stopped with SIGINT."""

    def __init__(self, link, path):
        self.link, self.path = link, path

    def __enter__(self):
        self.proc = subprocess.Popen([str(CYB), "--link", self.link, "--json", "record", "-o", str(self.path)],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.time() + 10
        while time.time() < deadline and (not self.path.exists() or self.path.stat().st_size < 1000):
            time.sleep(0.1)
        assert self.path.exists(), f"{self.path} was not written to"

    def __exit__(self, *exc):
        self.proc.send_signal(signal.SIGINT)
        out, err = self.proc.communicate(timeout=20)
        assert self.proc.returncode == 0, (out, err)


def panel(report, name):
    return next(p for p in report["figure"]["panels"] if p["name"] == name)


def pixels_in(img, p):
    x0, x1 = p["x_px"]
    y0, y1 = p["y_px"]
    return [img.getpixel((x, y)) for y in range(y0, y1) for x in range(x0, x1)]


def row_of(p, value):
    """The pixel row of `value` on the panel's y axis."""
    lo, hi = p["y_range"]
    y0, y1 = p["y_px"]
    return y1 - (value - lo) / (hi - lo) * (y1 - y0)


def column_of(p, value):
    lo, hi = p["x_range"]
    x0, x1 = p["x_px"]
    return x0 + (value - lo) / (hi - lo) * (x1 - x0)


def pose_extent(log):
    """min/max of the executed ENU x and y from the `/vehicle/pose` channel, while the trajectory
    was active (the `/trajectory/progress` JSON channel's state)."""
    xs, ys, active, decode = [], [], False, None
    with open(log, "rb") as f:
        for schema, channel, message in make_reader(f).iter_messages(topics=["/vehicle/pose", "/trajectory/progress"]):
            if channel.topic == "/trajectory/progress":
                state = json.loads(message.data)["state"]
                active = "ACTIVE" in str(state).upper() or state == 2
            elif active:
                decode = decode or DecoderFactory().decoder_for(channel.message_encoding, schema)
                pose = decode(message.data).pose
                xs.append(pose.position.x)
                ys.append(pose.position.y)
    assert len(xs) > 100, f"{len(xs)} poses while active"
    return (min(xs), max(xs)), (min(ys), max(ys))


def test_the_split_s_figure_shows_plan_speeds_and_the_summarys_mean(flights, tmp_path):
    log = flights["splits"]
    out = tmp_path / "fig4.png"
    report = cyb(None, "--json", "log", "plot", str(log), "-o", str(out), check=0).json()
    summary = cyb(None, "--json", "log", "summary", str(log), check=0).json()

    # The same error samples as the summary: its mean, RMS and count.
    t = report["logs"][0]
    assert t["error_samples"] == summary["tracking_m"]["samples"] > 200, (t, summary["tracking_m"])
    assert t["mean_error_m"] == pytest.approx(summary["tracking_m"]["mean"], rel=1e-12)
    assert t["rms_error_m"] == pytest.approx(summary["tracking_m"]["rms"], rel=1e-12)
    assert t["max_speed_mps"] <= summary["max_speed_mps"] + 1e-9 and t["max_speed_mps"] > 5.0, t
    assert 14.0 < t["trajectory_s"] < 18.0, t

    img = Image.open(out)
    assert img.format == "PNG" and img.size == (report["figure"]["width_px"], report["figure"]["height_px"])
    assert img.size == (1400, 1100)
    img = img.convert("RGB")

    # The top view holds the executed path as the poses give it, at one scale across and up.
    xy = panel(report, "xy")
    (x_lo, x_hi), (y_lo, y_hi) = pose_extent(log)
    assert xy["x_range"][0] < x_lo and x_hi < xy["x_range"][1], (xy, x_lo, x_hi)
    assert xy["y_range"][0] < y_lo and y_hi < xy["y_range"][1], (xy, y_lo, y_hi)
    sx = (xy["x_range"][1] - xy["x_range"][0]) / (xy["x_px"][1] - xy["x_px"][0])
    sy = (xy["y_range"][1] - xy["y_range"][0]) / (xy["y_px"][1] - xy["y_px"][0])
    assert sx == pytest.approx(sy, rel=0.01), "equal aspect"

    # The dashed plan is there, and the path's colours run from the slow (blue) to the fast
    # (yellow-green) end of the map.
    px = pixels_in(img, xy)
    assert sum(p == PLAN for p in px) > 300, "the plan's grey dashes"
    blue = sum(1 for r, g, b in px if b > 120 and g < 150 and r < 90)
    yellow = sum(1 for r, g, b in px if g > 170 and b < 110 and r > 90)
    assert blue > 200 and yellow > 50, (blue, yellow)

    # The mean's dashed line lies on the summary's mean, across the error panel.
    err = panel(report, "error")
    expected = row_of(err, summary["tracking_m"]["mean"])
    width = err["x_px"][1] - err["x_px"][0]
    counts = {y: sum(img.getpixel((x, y)) == MEAN for x in range(*err["x_px"])) for y in range(*err["y_px"])}
    best = max(counts, key=counts.get)
    assert abs(best - expected) <= 2.0, (best, expected)
    assert counts[best] > width / 2, counts[best]

    # SVG: the same figure as vectors, its text as text.
    svg = tmp_path / "fig4.svg"
    r = cyb(None, "--json", "log", "plot", str(log), "-o", str(svg), check=0).json()
    assert r["format"] == "svg"
    text = svg.read_text()
    assert text.startswith("<svg") and "speed [m/s]" in text and log.name in text


def test_the_envelope_has_one_marker_per_log_where_its_values_are(flights, tmp_path):
    out = tmp_path / "envelope.png"
    logs = [flights["splits"], flights["circle"]]
    report = cyb(None, "--json", "log", "plot", "--envelope", *map(str, logs), "-o", str(out), check=0).json()
    assert [l["label"] for l in report["logs"]] == ["indoor_splits_mid", "indoor_circle_mid"]
    img = Image.open(out).convert("RGB")
    assert img.size == (1100, 800)
    p = panel(report, "envelope")
    for l, colour in zip(report["logs"], MARKERS):
        summary = cyb(None, "--json", "log", "summary", l["file"], check=0).json()
        assert l["rms_error_m"] == pytest.approx(summary["tracking_m"]["rms"], rel=1e-12)
        assert tuple(l["colour_rgb"]) == colour
        # The marker's centre is at its (speed, RMS in cm) and in its colour.
        x, y = round(column_of(p, l["mean_speed_mps"])), round(row_of(p, l["rms_error_m"] * 100.0))
        assert img.getpixel((x, y)) == colour, (l, x, y, img.getpixel((x, y)))
        assert sum(q == colour for q in pixels_in(img, p)) > 150, "a filled marker (and its legend entry)"
    assert report["logs"][0]["mean_speed_mps"] != report["logs"][1]["mean_speed_mps"]


def test_logs_without_a_flight_and_bad_outputs_are_refused_naming_the_file(flights, tmp_path):
    out = tmp_path / "ground.png"
    r = cyb(None, "log", "plot", str(flights["ground"]), "-o", str(out), check=2)
    assert "ground.mcap" in r.err and "no trajectory was flown" in r.err, r
    assert not out.exists(), "no figure of a log without a flight"
    r = cyb(None, "log", "plot", "--envelope", str(flights["splits"]), str(flights["ground"]), "-o", str(out), check=2)
    assert "ground.mcap" in r.err and not out.exists(), r
    r = cyb(None, "log", "plot", "--envelope", "-o", str(out), check=2)
    assert "at least one log" in r.err, r
    r = cyb(None, "log", "plot", str(flights["splits"]), "-o", str(tmp_path / "fig.jpg"), check=2)
    assert "fig.jpg" in r.err and ".png or .svg" in r.err, r
    missing = tmp_path / "no-such-dir" / "fig.png"
    r = cyb(None, "log", "plot", str(flights["splits"]), "-o", str(missing), check=2)
    assert str(missing) in r.err, r
    r = cyb(None, "log", "plot", str(tmp_path / "absent.mcap"), "-o", str(out), check=2)
    assert "absent.mcap" in r.err, r
