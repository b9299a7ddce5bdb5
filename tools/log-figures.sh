#!/usr/bin/env bash
# The flight-log figures of docs/logs.md, made again: each indoor reference mission (circle,
# figure of eight, slalom, Split-S; slow, mid, time-optimal) flown by MPCTC + INDI + ESKF through
# the ground station, as a user flies one: `cyb-sitl run`, `cyb record`, then `cyb ctrl set
# --outer mpctc`, `arm`, `takeoff 1.0 --wait`, `traj upload … --frame relative`, `fly --wait`,
# `land --wait`. Then `cyb log plot` draws Fig. 4 of the time-optimal Split-S and Fig. 5a of all
# twelve, and `cyb log summary` prints each flight's columns.
#
#   tools/log-figures.sh OUTDIR      # about 25 s a flight in real time; the logs stay in OUTDIR
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: tools/log-figures.sh OUTDIR" >&2; exit 2; }
mkdir -p "$1"
out=$(realpath "$1")
cd "$(dirname "$0")/.."
# As the README's first command builds them, so this does not replace its `cyb`.
cargo build --quiet --release -p cyb-sitl -p cyb-gcs --features cyb-gcs/rerun
cyb=target/release/cyb
port=$((20000 + RANDOM % 20000))
link="--link udpout:127.0.0.1:$port"

# Whatever way this ends, no SITL or recorder is left running.
trap 'kill $(jobs -p) 2>/dev/null || true' EXIT

fly() { # MISSION LOG
    target/release/cyb-sitl run --link "udpin:127.0.0.1:$port" >"$out/sitl.txt" 2>&1 &
    local sitl=$!
    local ready=
    for _ in $(seq 1 60); do
        if $cyb $link --json status 2>/dev/null | grep '"standby"' >/dev/null; then ready=1; break; fi
        sleep 0.5
    done
    [ -n "$ready" ] || { kill $sitl; echo "the SITL did not become ready (see $out/sitl.txt)" >&2; exit 1; }
    $cyb $link --quiet record -o "$2" &
    local rec=$!
    sleep 1
    $cyb $link --quiet ctrl set --outer mpctc
    $cyb $link --quiet arm
    $cyb $link --quiet takeoff 1.0 --wait
    $cyb $link --quiet traj upload "$1" --frame relative
    $cyb $link --quiet fly --wait
    $cyb $link --quiet land --wait
    kill -INT $rec; wait $rec
    kill $sitl; wait $sitl 2>/dev/null || true
}

logs=()
for geometry in circle figure8 slalom splits; do
    for level in slow mid timeopt; do
        log="$out/${geometry}_$level.mcap"
        fly "missions/data/indoor_${geometry}_$level.toml" "$log"
        $cyb log summary "$log"
        logs+=("$log")
    done
done
$cyb log plot "$out/splits_timeopt.mcap" -o "$out/splits-fig4.png"
$cyb log plot --envelope "${logs[@]}" -o "$out/envelope.png"
