#!/usr/bin/env bash
# The quick tier (`scripts/test.sh --quick`): for a change that touches a
# crate or two, a few minutes warm. Format; lints and native unit tests
# (each crate's own tests in `src/`) of the crates the change touches; and
# one browser smoke test (the app shell's wasm-bindgen tests in headless
# Chromium). The change is what differs from QUICK_BASE (default HEAD: the
# uncommitted work; QUICK_BASE=main for a branch). With no crate touched,
# every crate's unit tests run. The full run (`scripts/test.sh`) stays what
# CI runs.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh

step() { printf '\n\033[1m== %s\033[0m\n' "$*"; }
base=${QUICK_BASE:-HEAD}
changed=$( { git diff --name-only "$base"; git ls-files --others --exclude-standard; } | sort -u)

# The package each changed path belongs to.
packages=()
for path in $changed; do
  case "$path" in
    crates/protocol/fuzz/*) ;;
    crates/*/*) packages+=("jointlab-${path#crates/}") ;;
    src/* | tests/*.rs | index.html | style/* | Cargo.toml) packages+=(jointlab-app) ;;
  esac
done
packages=($(printf '%s\n' "${packages[@]%%/*}" | sort -u))
if [ ${#packages[@]} -eq 0 ]; then
  packages=(jointlab-protocol jointlab-fusion jointlab-sim jointlab-study jointlab-score jointlab-cli jointlab-app)
fi
flags=()
for p in "${packages[@]}"; do flags+=(-p "$p"); done
echo "quick tier for: ${packages[*]} (changes against $base)"

step "format"
cargo fmt --all -- --check

step "lints of ${packages[*]}"
cargo clippy "${flags[@]}" --all-targets --locked -- -D warnings
if printf '%s\n' "${packages[@]}" | grep -qx jointlab-app; then
  cargo clippy -p jointlab-app --target wasm32-unknown-unknown --all-targets --locked -- -D warnings
fi

step "unit tests of ${packages[*]}"
cargo test "${flags[@]}" --lib --bins --locked

step "browser smoke test (tests/shell.rs in headless Chromium)"
cargo test -p jointlab-app --target wasm32-unknown-unknown --test shell --locked
