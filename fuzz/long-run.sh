#!/usr/bin/env bash
# usage: long-run.sh TARGET [SECONDS]: the long runs of docs/fuzzing.md (default 600 s), one at a time,
# niced, in fork mode going on past crashes; the corpus grows in corpus-work/TARGET (not committed),
# the log is corpus-work/TARGET.job.log, crashes land in artifacts/TARGET/.
set -euo pipefail
cd "$(dirname "$0")"
t=$1; s=${2:-600}
mkdir -p corpus-work/$t
cp -n corpus/$t/* corpus-work/$t/ 2>/dev/null || true
nice -n 10 cargo +nightly fuzz run "$t" corpus-work/$t -- -max_total_time="$s" -jobs=1 -workers=1 \
    -fork=1 -ignore_crashes=1 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 >corpus-work/$t.log 2>&1 || true
mv fuzz-0.log corpus-work/$t.job.log 2>/dev/null || true
