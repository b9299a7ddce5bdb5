#!/usr/bin/env bash
# The whole test suite, from a fresh machine: installs what it needs (quietly, idempotently), then
# checks formatting and lints, proves the core builds for the Cortex-M7 without std, runs every test,
# flies the reference missions against the acceptance bar and measures the SITL real-time factor.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }
apt_install() {
    local as_root=(); [ "$(id -u)" -eq 0 ] || as_root=(sudo)
    "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq >/dev/null
    "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "$@" >/dev/null
}

step "toolchain set-up"
if ! rustup target list --installed 2>/dev/null | grep -qx thumbv7em-none-eabihf; then
    rustup target add thumbv7em-none-eabihf >/dev/null
fi
rustup component list --installed 2>/dev/null | grep -q '^rustfmt' || rustup component add rustfmt >/dev/null
rustup component list --installed 2>/dev/null | grep -q '^clippy' || rustup component add clippy >/dev/null
# The Cortex-M7 emulator: the PIL flight among the tests (firmware/sitl/tests/pil.rs) and the
# instruction counts at the end.
command -v qemu-system-arm >/dev/null 2>&1 || apt_install qemu-system-arm
if cargo nextest --version >/dev/null 2>&1; then runner=(cargo nextest run --workspace --no-fail-fast)
else runner=(cargo test --workspace --no-fail-fast); fi

step "cargo fmt --check"
cargo fmt --all -- --check

step "clippy (all targets, warnings are errors)"
cargo clippy --workspace --all-targets --quiet -- -D warnings

step "no_std firmware crates for thumbv7em-none-eabihf"
cargo build --quiet -p cyb-core -p cyb-protocol -p cyb-params -p cyb-endpoint -p cyb-pil-protocol --no-default-features \
    --target thumbv7em-none-eabihf --release

step "tests"
"${runner[@]}"
# The parameter table alone builds the core with the geometric outer loop only, so its refusal of a
# controller this build lacks runs (the workspace build above unifies every variant in).
cargo test --quiet -p cyb-params

step "doc tests"
cargo test --workspace --doc --quiet

step "fuzzing smoke pass: every cargo-fuzz target over its committed corpus, then 10 s of fuzzing each (nightly)"
# Installs cargo-fuzz and the nightly toolchain when missing; builds into fuzz/target. The corpus is
# also replayed on stable by the tests above (cyb-fuzz-harness). docs/fuzzing.md.
fuzz/smoke.sh 10

step "reference missions against the acceptance bar (release): ESKF, then truth"
cargo run --quiet --release -p cyb-tools --bin cyb-sweep -- --check
cargo run --quiet --release -p cyb-tools --bin cyb-sweep -- --check --estimator truth

step "INDI: rate step and robustness against PID under plant errors (release)"
cargo run --quiet --release -p cyb-tools --bin cyb-rate-step -- --check
cargo run --quiet --release -p cyb-tools --bin cyb-robust -- --check

step "MAVLink interop and the cyb CLI end to end: against the real cyb-sitl run (UDP, TCP, pseudo-terminal, lossy proxy)"
# A venv of our own under target/, so nothing is installed system-wide; pymavlink's own mavgen
# generates its bindings of our dialect (an implementation independent of ours).
venv=target/py-venv
if [ ! -x "$venv/bin/python" ]; then
    command -v python3 >/dev/null 2>&1 || apt_install python3 python3-venv
    if ! python3 -m venv "$venv" >/dev/null 2>&1; then
        rm -rf "$venv"
        apt_install python3-venv
        python3 -m venv "$venv"
    fi
fi
"$venv/bin/pip" install --quiet --disable-pip-version-check -r tools/interop/requirements.txt
dialects=$("$venv/bin/python" -c 'import os, pymavlink; print(os.path.dirname(pymavlink.__file__))')/dialects/v20
"$venv/bin/python" -m pymavlink.tools.mavgen --lang=Python3 --wire-protocol=2.0 \
    --output="$dialects/cybflight.py" protocol/mavlink/cybflight.xml >/dev/null
command -v tmux >/dev/null 2>&1 || apt_install tmux   # the TUI's end-to-end test drives it
cargo build --quiet --release -p cyb-sitl -p cyb-params -p cyb-gcs -p cyb-tools --features cyb-params/std
# The Rerun SDK, once (`cyb log rerun`, `cyb tui --rerun`; heavy, so a feature: docs/dependencies.md).
# A build of its own, so its features do not spread to the SITL's and the tools' dependencies; the
# `cyb` it makes replaces the one above, and every test after this uses it.
cargo build --quiet --release -p cyb-gcs --features rerun
# Its unit tests (the converter, the path strip, the .rrd version the tests' reader is pinned to).
cargo test --quiet --release -p cyb-gcs --features rerun --lib rerun::
# The PIL firmware for test_pil_mavlink.py (pymavlink against `cyb-sitl run --pil`; about 50 s).
# The tests step built it already (tests/pil.rs), so this is a no-op there; the test skips without it.
cargo build --quiet --release -p cyb-pil-fw --target thumbv7em-none-eabihf
(cd tools/interop && "../../$venv/bin/python" -m pytest -q -s -p no:cacheprovider)

step "ground station link benchmark (release): parameter download and 60-segment upload, against pymavlink"
cargo run --quiet --release -p cyb-tools --bin cyb-bench-link -- --runs 10 --python "$venv/bin/python"

step "TUI: a frame with 10 minutes of history, and 2000 telemetry messages/s (release)"
cargo run --quiet --release -p cyb-tools --bin cyb-bench-tui

step "SITL real-time factor (release)"
cargo run --quiet --release -p cyb-tools --bin cyb-bench-rtf -- --runs 3

step "ESKF cost on the host (release)"
cargo run --quiet --release -p cyb-tools --bin cyb-bench-eskf -- --batches 5

step "inner loop and allocation cost on the host (release)"
cargo run --quiet --release -p cyb-tools --bin cyb-bench-inner -- --batches 5

step "MPCTC + INDI + ESKF: the indoor reference missions over 5 seeds against geometric, the ablation, the outdoor Split-S (release)"
cargo run --quiet --release -p cyb-tools --bin cyb-mpc-sweep -- --check
cargo run --quiet --release -p cyb-tools --bin cyb-mpc-sweep -- --ablation
cargo run --quiet --release -p cyb-tools --bin cyb-mpc-sweep -- --check --seeds 1 --min-vmax-mps 30 \
    missions/data/outdoor_splits-super_fast.toml

step "Learned outer controller: nn beside MPCTC and geometric on the indoor slow and mid missions, and a short training run (release)"
# Fails when an nn flight does not complete or crashes (docs/nn.md).
cargo run --quiet --release -p cyb-tools --bin cyb-nn -- eval --check --seeds 3
"$venv/bin/pip" install --quiet --disable-pip-version-check -r tools/nn/requirements.txt
# The whole pipeline on a few flights and epochs (the baked policy is `cyb-nn train` with its defaults).
cargo run --quiet --release -p cyb-tools --bin cyb-nn -- train --flights 5 --rounds 1 --epochs 5 \
    --round-epochs 3 --python "$venv/bin/python" --out target/nn-train/ci-smoke.cybnn --work-dir target/nn-train/ci
cargo run --quiet --release -p cyb-tools --bin cyb-bench-nn -- --batches 5

step "MPC solve time on the host, side by side with CasADi (IPOPT, one-iteration SQP) on the same instances"
"$venv/bin/pip" install --quiet --disable-pip-version-check -r tools/casadi/requirements.txt
cargo run --quiet --release -p cyb-tools --bin cyb-bench-mpc -- --check --python "$venv/bin/python"

step "MAVLink endpoint flash and RAM on thumbv7em (ELF sections of two linked images)"
cargo run --quiet --release -p cyb-tools --bin cyb-footprint

step "MATEK H743 flight firmware: lint for thumbv7em, link, flash and RAM against the budget (1 MiB, 512 KiB)"
cargo clippy --quiet --release -p cyb-board-matek-h743 --target thumbv7em-none-eabihf -- -D warnings
cargo run --quiet --release -p cyb-tools --bin cyb-footprint -- --board

step "Cortex-M7 instruction counts (QEMU mps2-an500) and the per-control-cycle budget at 480 MHz"
# Host clippy sees only the firmwares' stub `main`s; lint the firmwares themselves for their target.
cargo clippy --quiet --release -p cyb-m7-bench --target thumbv7em-none-eabihf -- -D warnings
cargo clippy --quiet --release -p cyb-pil-fw --target thumbv7em-none-eabihf -- -D warnings
# Every horizon N = 2 … 20 (about 10 s under QEMU); fails when a baselined row grew by more than 10 %.
cargo run --quiet --release -p cyb-tools --bin cyb-m7-count -- --check-baseline tools/m7-baseline.json
