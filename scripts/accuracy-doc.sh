#!/usr/bin/env bash
# Writes docs/accuracy.md from the accuracy benchmark (seed 1, the real
# recordings of ../shared/data/real when present). Extra arguments go to
# the benchmark: `--peers .venv-peers/bin/python` adds the open peers' rows.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked -q -p jointlab-cli
mkdir -p docs
{
  echo "# Accuracy"
  echo
  echo "Written by \`scripts/accuracy-doc.sh $*\` (\`jointlab bench accuracy --real ../shared/data/real $*\`, seed 1); degrees."
  echo
  target/release/jointlab bench accuracy --real ../shared/data/real "$@" 2>/dev/null
} > docs/accuracy.md
echo "wrote docs/accuracy.md"
