"""pymavlink's full parameter download, timed: param_fetch_all(), then pymavlink's own receive loop
until every index of param_count is in. pymavlink does not ask again for what the list stream
lost, so on a lossy link a run ends when nothing has come for a second, incomplete. Prints
{"ms": [...], "got": [...], "count": N} for cyb-bench-link (ms of complete runs only)."""

import argparse
import json
import os
import time

os.environ["MAVLINK20"] = "1"
from pymavlink import mavutil  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--link", required=True)
    ap.add_argument("--runs", type=int, default=10)
    a = ap.parse_args()
    m = mavutil.mavlink_connection(a.link, dialect="cybflight", source_system=255, source_component=190)
    if m.wait_heartbeat(timeout=10) is None:
        raise SystemExit("no heartbeat")
    times, got, total = [], [], None
    for run in range(a.runs + 1):
        seen, count = set(), None
        # param_fetch_all sends at most one request per 2 s; every run here is a fresh fetch.
        m.param_fetch_start = 0
        t0 = time.perf_counter()
        m.param_fetch_all()
        while count is None or len(seen) < count:
            p = m.recv_match(type="PARAM_VALUE", blocking=True, timeout=1)
            if p is None:
                break
            count = total = p.param_count
            seen.add(p.param_index)
        if run > 0:  # the first run is a warm-up, as for cyb
            got.append(len(seen))
            if count is not None and len(seen) == count:
                times.append((time.perf_counter() - t0) * 1e3)
        time.sleep(0.05)
    print(json.dumps({"ms": times, "got": got, "count": total}))


if __name__ == "__main__":
    main()
