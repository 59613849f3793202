#!/usr/bin/env bash
# Every test of the project; exits non-zero on the first failure.
# Quick native unit tests first, the browser and slow suites after.
#   scripts/test.sh           the full run (what CI runs)
#   scripts/test.sh --quick   the quick tier for a change to a crate or two
#                             (scripts/test-quick.sh; DEVELOPERS.md says when)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
if [ "${1:-}" = --quick ]; then
  exec scripts/test-quick.sh
fi
source scripts/env.sh

step() { printf '\n\033[1m== %s\033[0m\n' "$*"; }

# Everything printed is also kept, to count the tests at the end.
log=$(mktemp)
trap 'rm -f "$log"' EXIT
exec > >(tee "$log") 2>&1

step "format and lints"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --locked -- -D warnings
cargo clippy -p jointlab-app --target wasm32-unknown-unknown --all-targets --locked -- -D warnings

step "native tests (cargo test --workspace)"
cargo test --workspace --locked

step "the protocol crate builds without std (and without an allocator, as the firmware needs it), and fusion without std"
cargo build -p jointlab-protocol --no-default-features --target wasm32-unknown-unknown --locked --quiet
cargo build -p jointlab-protocol --no-default-features --features alloc --target wasm32-unknown-unknown --locked --quiet
cargo build -p jointlab-fusion --locked --quiet

step "firmware: the ATmega328P binaries (avr-none, build-std core, the pinned nightly in firmware/rust-toolchain.toml)"
firmware_started=$SECONDS
(
  cd firmware/avr
  cargo fmt --all -- --check
  cargo clippy --release --locked --quiet -- -D warnings
  cargo build --release --locked --quiet
  avr-size target/avr-none/release/sensor.elf target/avr-none/release/dongle.elf
)

step "firmware: drivers and logic on the host, then the unmodified ELF files in simavr (avr-tester)"
cargo fmt --manifest-path firmware/Cargo.toml --all -- --check
cargo clippy --manifest-path firmware/Cargo.toml --all-targets --locked -- -D warnings
cargo test --manifest-path firmware/Cargo.toml --locked
echo "firmware steps: $((SECONDS - firmware_started)) s"

step "browser unit tests (wasm-bindgen-test in headless Chromium)"
cargo test -p jointlab-app --target wasm32-unknown-unknown --locked

step "release builds (the app with trunk and wasm-opt; the jointlab command the browser tests compare with)"
trunk build --release
cargo build --release -p jointlab-cli --locked

step "end-to-end tests (Playwright, headless Chromium)"
node --test --test-concurrency=1 tests/e2e/

step "docs/accuracy.md holds what the code gives (scripts/accuracy-doc.sh --check)"
scripts/accuracy-doc.sh --check

step "fuzz the decoder and the Recording CSV reader (${FUZZ_SECONDS:=30} s each)"
scripts/fuzz.sh "$FUZZ_SECONDS"

# One closing line for the whole run: cargo's and node's test counts added up.
passed=$(grep -aoE 'test result: [a-zA-Z]+\. [0-9]+ passed' "$log" | awk '{s += $4} END {print s + 0}')
failed=$(grep -aoE '[0-9]+ failed;' "$log" | awk '{s += $1} END {print s + 0}')
node_passed=$(grep -aoE '^# pass [0-9]+' "$log" | awk '{s += $3} END {print s + 0}')
node_failed=$(grep -aoE '^# fail [0-9]+' "$log" | awk '{s += $3} END {print s + 0}')
echo
echo "summary: $((passed + node_passed)) passed, $((failed + node_failed)) failed"
