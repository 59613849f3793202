#!/usr/bin/env bash
# Idempotent set-up for a fresh machine of this kind (rustup's stable
# toolchain, Node.js and Debian's apt). Installs only what is missing, and
# only from the package registries. Both README commands run it first.
set -euo pipefail
cd "$(dirname "$0")/.."

TRUNK_VERSION=0.21.14
# wasm-bindgen-cli must match the wasm-bindgen crate in Cargo.lock exactly.
WASM_BINDGEN_VERSION=$(awk '/^name = "wasm-bindgen"$/ {getline; gsub(/version = |"/, ""); print; exit}' Cargo.lock)

say() { printf '\033[1msetup:\033[0m %s\n' "$*"; }
as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

# Debian packages: Chromium and its driver for the browser tests; avr-gcc
# and avr-libc to link the firmware (binutils-avr's avr-objdump and avr-size
# inspect it); clang, make, libelf, zlib, libzstd and pkg-config to build
# simavr for the firmware's simulator tests (avr-tester).
missing_debs=()
for deb in chromium chromium-driver gcc-avr avr-libc binutils-avr clang make libelf-dev zlib1g-dev libzstd-dev pkg-config; do
  dpkg-query -W -f='${Status}' "$deb" 2>/dev/null | grep -q 'install ok installed' || missing_debs+=("$deb")
done
if [ ${#missing_debs[@]} -gt 0 ]; then
  say "installing ${missing_debs[*]} from Debian"
  as_root apt-get update -qq
  DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq --no-install-recommends "${missing_debs[@]}"
fi

# The wasm target.
if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  say "adding the wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown
fi

# Trunk, pinned (0.22 needs a newer rustc). LTO off keeps the build ~11 min on 2 cores.
if [ "$(trunk --version 2>/dev/null)" != "trunk $TRUNK_VERSION" ]; then
  say "installing trunk $TRUNK_VERSION (about 11 minutes on 2 cores)"
  CARGO_PROFILE_RELEASE_LTO=off CARGO_PROFILE_RELEASE_CODEGEN_UNITS=16 \
    cargo install trunk --version "$TRUNK_VERSION" --locked
fi

# wasm-bindgen-cli at the lock's version; without --locked (its own lock
# names a crate version the registry lacks).
if [ "$(wasm-bindgen --version 2>/dev/null)" != "wasm-bindgen $WASM_BINDGEN_VERSION" ]; then
  say "installing wasm-bindgen-cli $WASM_BINDGEN_VERSION (about 5 minutes)"
  cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION" --force
fi
if ! grep -q "wasm_bindgen = \"$WASM_BINDGEN_VERSION\"" Trunk.toml; then
  echo "setup: Trunk.toml [tools] wasm_bindgen must be $WASM_BINDGEN_VERSION (the version in Cargo.lock)" >&2
  exit 1
fi

# The pinned nightly (rust-nightly.txt): cargo fuzz, and with rust-src the
# ATmega328P build of the protocol's firmware subset (avr-none, build-std).
NIGHTLY=$(cat rust-nightly.txt)
if ! rustup run "$NIGHTLY" rustc --version >/dev/null 2>&1; then
  say "installing the $NIGHTLY toolchain (for cargo fuzz and the AVR build)"
  rustup toolchain install "$NIGHTLY" --profile minimal --component rust-src
fi
if [ ! -d "$(rustup run "$NIGHTLY" rustc --print sysroot)/lib/rustlib/src/rust/library/core" ]; then
  say "adding rust-src to $NIGHTLY (for the AVR build)"
  rustup component add rust-src --toolchain "$NIGHTLY"
fi
# The firmware's own pin (firmware/rust-toolchain.toml: the same nightly,
# with rust-src, rustfmt and clippy); rustup reads the file in that folder.
if ! grep -q "channel = \"$NIGHTLY\"" firmware/rust-toolchain.toml; then
  echo "setup: firmware/rust-toolchain.toml must name $NIGHTLY (rust-nightly.txt)" >&2
  exit 1
fi
if ! (cd firmware && rustup component list --installed 2>/dev/null | grep -q '^clippy') \
  || [ ! -d "$(rustup run "$NIGHTLY" rustc --print sysroot)/lib/rustlib/src/rust/library/core" ]; then
  say "installing the firmware's toolchain components (rustup toolchain install in firmware/)"
  (cd firmware && rustup toolchain install)
fi
if [ "$(cargo fuzz --version 2>/dev/null)" != "cargo-fuzz 0.13.2" ]; then
  say "installing cargo-fuzz 0.13.2 (about 3 minutes)"
  cargo install cargo-fuzz --version 0.13.2 --locked
fi

# Node packages: playwright-core (drives /usr/bin/chromium) and binaryen's wasm-opt.
if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  say "installing node packages (npm ci)"
  npm ci --no-audit --no-fund --loglevel=error
fi

# The open peers for `scripts/bench.sh peers` (never used by the tests): the
# VQF reference and the qmt toolbox from PyPI, in their own virtualenv.
if [ ! -x .venv-peers/bin/python ] || [ bench/peers/requirements.txt -nt .venv-peers/installed ]; then
  say "installing the benchmark peers (vqf, qmt) into .venv-peers (about a minute)"
  # Only the benchmark needs them: a failure here warns, it does not stop the tests.
  if python3 -m venv .venv-peers \
    && .venv-peers/bin/pip install --quiet --disable-pip-version-check -r bench/peers/requirements.txt; then
    touch .venv-peers/installed
  else
    echo "setup: warning: the benchmark peers did not install; scripts/bench.sh peers needs them" >&2
  fi
fi

# Trunk runs cargo offline, so every crate must already be in the cache.
cargo fetch --locked --quiet
