"""Running the `cyb` ground station as a user would: a subprocess, its exit code, stdout and stderr."""

import json
import subprocess
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CYB = ROOT / "target" / "release" / "cyb"


class Ran:
    def __init__(self, args, proc):
        self.args, self.code, self.out, self.err = args, proc.returncode, proc.stdout, proc.stderr

    def json(self):
        lines = [l for l in self.out.splitlines() if l.strip()]
        assert lines, f"cyb {' '.join(self.args)}: no JSON on stdout; stderr: {self.err}"
        return json.loads(lines[-1])

    def json_lines(self):
        return [json.loads(l) for l in self.out.splitlines() if l.strip()]

    def __repr__(self):
        return f"cyb {' '.join(self.args)} -> {self.code}\nstdout: {self.out}\nstderr: {self.err}"


def cyb(link, *args, timeout=60, stdin=None, check=None):
    """Runs `cyb --link LINK ARGS`; `check` asserts the exit code."""
    assert CYB.exists(), f"{CYB} is missing: build it with cargo build --release -p cyb-gcs"
    full = ["--link", link, *args] if link else list(args)
    proc = subprocess.run(
        [str(CYB), *full], capture_output=True, text=True, timeout=timeout,
        input=stdin, stdin=None if stdin is not None else subprocess.DEVNULL,
    )
    ran = Ran(full, proc)
    if check is not None:
        assert ran.code == check, repr(ran)
    return ran


def status(link):
    return cyb(link, "status", "--json", check=0).json()


def wait_status(link, cond, timeout, what):
    deadline, s = time.time() + timeout, None
    while time.time() < deadline:
        s = status(link)
        if cond(s):
            return s
        time.sleep(0.3)
    raise AssertionError(f"{what}: not within {timeout} s; last status {s}")
