#!/usr/bin/env bash
# Fuzz the protocol crate's decoder and Recording CSV reader with libFuzzer.
#   scripts/fuzz.sh [SECONDS_PER_TARGET]   (default 60)
# Needs the pinned nightly (rust-nightly.txt) and cargo-fuzz; scripts/setup.sh
# installs both. Exits non-zero on the first crash; the log names the input.
set -euo pipefail
cd "$(dirname "$0")/../crates/protocol/fuzz"
seconds=${1:-60}
toolchain=$(cat ../../../rust-nightly.txt)
mkdir -p logs
for target in decoder recording; do
  mkdir -p "corpus/$target"
  log="logs/$target.log"
  echo "fuzz: $target for ${seconds}s (log: crates/protocol/fuzz/$log)"
  if ! cargo "+$toolchain" fuzz run "$target" "corpus/$target" seeds -- \
      -max_total_time="$seconds" -max_len=4096 -print_final_stats=1 >"$log" 2>&1; then
    tail -40 "$log"
    echo "fuzz: $target FAILED" >&2
    exit 1
  fi
  grep -E "^stat::number_of_executed_units|^Done" "$log" || true
done
