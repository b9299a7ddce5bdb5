"""pymavlink's full parameter download, timed: param_fetch_all(), then pymavlink's own receive loop
until every index of param_count is in. Prints {"ms": [...]} for cyb-bench-link."""

import argparse
import json
import os
import sys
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
        sys.exit("no heartbeat")
    times = []
    for _ in range(a.runs + 1):
        seen, count = set(), None
        # param_fetch_all sends at most one request per 2 s; every run here is a fresh fetch.
        m.param_fetch_start = 0
        t0 = time.perf_counter()
        m.param_fetch_all()
        while count is None or len(seen) < count:
            p = m.recv_match(type="PARAM_VALUE", blocking=True, timeout=2)
            if p is None:
                sys.exit(f"stalled at {len(seen)} of {count}")
            count = p.param_count
            seen.add(p.param_index)
        times.append((time.perf_counter() - t0) * 1e3)
        time.sleep(0.05)
    print(json.dumps({"ms": times[1:]}))  # the first run is a warm-up, as for cyb


if __name__ == "__main__":
    main()
