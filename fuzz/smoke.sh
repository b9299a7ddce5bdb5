#!/usr/bin/env bash
# The fuzzing smoke pass of CI (docs/fuzzing.md): installs cargo-fuzz and the nightly toolchain when
# missing, builds every target (nightly, into fuzz/target; without AddressSanitizer, which our
# `forbid(unsafe_code)` crates gain little from and which doubles the build: the long runs of
# long-run.sh keep it), replays the committed
# corpus and fuzzes each target for SECONDS (default 15) on a scratch copy of it. Fails on a crash,
# a leak, a timeout or an out-of-memory; the input that did it is left in fuzz/artifacts/TARGET/.
set -euo pipefail
cd "$(dirname "$0")"
seconds=${1:-15}
rustup toolchain list | grep -q '^nightly' || rustup toolchain install nightly --profile minimal >/dev/null
command -v cargo-fuzz >/dev/null 2>&1 || cargo install cargo-fuzz --locked --quiet
targets=$(cargo +nightly fuzz list)
cargo +nightly fuzz build -s none >/dev/null 2>&1 || cargo +nightly fuzz build -s none
work=target/smoke-corpus
for t in $targets; do
    rm -rf "$work/$t"
    mkdir -p "$work/$t"
    cp corpus/"$t"/* "$work/$t/"
    # The scratch directory first: what the run finds goes there, the committed corpus stays as it is.
    if ! cargo +nightly fuzz run -s none "$t" "$work/$t" -- -max_total_time="$seconds" -timeout=10 \
        -rss_limit_mb=2048 -print_final_stats=1 >"$work/$t.log" 2>&1; then
        tail -n 40 "$work/$t.log"
        echo "fuzz: $t failed (fuzz/$work/$t.log; the input is in fuzz/artifacts/$t/)" >&2
        exit 1
    fi
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/$t.log" | grep -o '[0-9]*$' || true)
    cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$work/$t.log" | tail -n 1 || true)
    echo "fuzz: $t: ${seconds} s, ${execs:-?} runs, $cov"
done
