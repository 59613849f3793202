#!/usr/bin/env bash
# The project's speed and accuracy benchmarks (not part of scripts/test.sh).
#   scripts/bench.sh            all of them
#   scripts/bench.sh peers      the accuracy table with the open peers (VQF,
#                               qmt), and the VQF golden vectors regenerated
#   scripts/bench.sh live [DIST...]
#                               the live view's main-thread busy share with
#                               four sensors, for each build in turns, beside
#                               the harness's floor (goal: under 15 %)
#   scripts/bench.sh first-load [DIST...]
#                               each build's wasm size and first render time
#                               with the CPU slowed 4 times, in turns
#   scripts/bench.sh memory     the bytes `angles` and `summary` hold per
#                               two-sensor sample (goal: at most 100)
# Figures go to standard output; docs/performance.md and docs/accuracy.md
# quote them with the command that gave each.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh

if [ "${1:-}" = peers ]; then
  python=.venv-peers/bin/python
  echo "== VQF golden vectors (crates/fusion/tests/golden), from the reference"
  golden=crates/fusion/tests/golden
  work=$(mktemp -d)
  "$python" bench/peers/golden.py ../shared/data/real/song-pitch_slow.rec.csv.gz "$golden/vqf-song-pitch.csv" 1500
  cargo run --release --quiet -p jointlab-cli -- simulate --scenario pan-tilt-250ms --seed 1 -o "$work" >/dev/null
  # The simulated units' gyroscope offsets (2.6 deg/s) exceed VQF's default 2 deg/s clip.
  "$python" bench/peers/golden.py "$work/pan-tilt-250ms.rec.csv" "$golden/vqf-pan-tilt.csv" 1500 biasClip=10
  gzip -9 -f "$golden"/vqf-*.csv
  rm -rf "$work"
  echo "== accuracy with the peers (jointlab bench accuracy --peers)"
  cargo run --release --quiet -p jointlab-cli -- bench accuracy --peers "$python"
  exit 0
fi

if [ "${1:-}" = live ]; then
  shift
  cargo build --release --quiet -p jointlab-cli --locked
  [ $# -gt 0 ] || trunk build --release
  echo "== the live view's main thread, four sensors at 100 Hz (scripts/dev/profile-live.mjs)"
  node scripts/dev/profile-live.mjs "$@"
  exit 0
fi

if [ "${1:-}" = first-load ]; then
  shift
  [ $# -gt 0 ] || trunk build --release
  echo "== the first visit: wasm size and first render (scripts/dev/first-load.mjs)"
  node scripts/dev/first-load.mjs "$@"
  exit 0
fi

if [ "${1:-}" = memory ]; then
  # The peak resident memory of each command on the simulator's session cut
  # at 10 and at 30 minutes: the difference over the difference in hand
  # samples is what one more two-sensor sample costs, free of the fixed
  # part (the program, the libraries, buffers).
  cargo build --release --quiet --locked -p jointlab-cli
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
  declare -A hands
  for minutes in 10 30; do
    target/release/jointlab simulate --scenario session-60min --duration $((minutes * 60)) -o "$work/$minutes" >/dev/null 2>&1
    hands[$minutes]=$(awk -F, '$2 == "11"' "$work/$minutes/session-60min.rec.csv" | wc -l)
    rm "$work/$minutes/session-60min.truth.csv"
  done
  echo "== memory per two-sensor sample (peak RSS, /usr/bin/time; ${hands[10]} and ${hands[30]} hand samples)"
  for command in angles summary; do
    declare -A rss
    for minutes in 10 30; do
      case $command in
        angles) run=(target/release/jointlab angles "$work/$minutes/session-60min.rec.csv" -o "$work/out.csv") ;;
        summary) run=(target/release/jointlab summary "$work/$minutes" --jobs 1 -o "$work/out.csv") ;;
      esac
      rss[$minutes]=$(/usr/bin/time -f %M "${run[@]}" 2>&1 >/dev/null | tail -1)
    done
    per=$(( (rss[30] - rss[10]) * 1024 / (hands[30] - hands[10]) ))
    echo "$command: ${rss[10]} KiB at 10 min, ${rss[30]} KiB at 30 min: $per bytes per two-sensor sample"
  done
  exit 0
fi

echo "== accuracy (jointlab bench accuracy)"
cargo run --release --quiet -p jointlab-cli -- bench accuracy

echo "== jointlab angles on a 10-minute two-sensor recording (wall time, 5 runs)"
work=$(mktemp -d)
cargo run --release --quiet -p jointlab-cli -- simulate --scenario session-60min --duration 600 -o "$work"
for method in thesis best; do
  for _ in 1 2 3 4 5; do
    /usr/bin/time -f "$method: %e s, %M KiB max RSS" target/release/jointlab angles "$work/session-60min.rec.csv" --method "$method" -o "$work/out.csv"
  done
done
rm -rf "$work"

echo "== jointlab summary: a folder of 100 simulated 2-minute trials (trials per second)"
work=$(mktemp -d)
for seed in $(seq 1 25); do
  for scenario in free-wrist butterfly-slow pan-tilt-250ms fixed-angle-60; do
    target/release/jointlab simulate --scenario "$scenario" --seed "$seed" -o "$work/$seed" 2>/dev/null
  done
done
for jobs in 1 2; do
  target/release/jointlab summary "$work" --jobs "$jobs" -o "$work/summary-$jobs.out"
done
rm -rf "$work"

echo "== criterion: decode throughput, fusion core"
cargo bench -p jointlab-protocol --bench decode -- --warm-up-time 1 --measurement-time 5
cargo bench -p jointlab-fusion --bench thesis -- --warm-up-time 1 --measurement-time 5
cargo bench -p jointlab-fusion --bench wrist -- --warm-up-time 1 --measurement-time 5

echo "== decode throughput in headless Chromium (wasm)"
cargo bench -p jointlab-protocol --target wasm32-unknown-unknown --bench decode_wasm

echo "== the wrist method in headless Chromium (wasm)"
# Building the 10-minute input blocks the page for longer than the runner's default 20 s.
WASM_BINDGEN_TEST_TIMEOUT=300 cargo bench -p jointlab-fusion --target wasm32-unknown-unknown --bench wrist_wasm
