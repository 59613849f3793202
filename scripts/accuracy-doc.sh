#!/usr/bin/env bash
# Writes docs/accuracy.md from the accuracy benchmark (seed 1, the real
# recordings of ../shared/data/real when present). Extra arguments go to
# the benchmark: `--peers .venv-peers/bin/python` adds the open peers' rows.
#
#   scripts/accuracy-doc.sh --check   fails when the committed file's rows
#                                     (the peers' aside, which the test run
#                                     does not compute) differ from what the
#                                     code gives now
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked -q -p jointlab-cli
real=../shared/data/real

if [ "${1:-}" = --check ]; then
  if [ ! -d "$real" ]; then
    echo "accuracy-doc: $real is not here; docs/accuracy.md not checked"
    exit 0
  fi
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
  target/release/jointlab bench accuracy --real "$real" 2>/dev/null | grep '^| ' > "$work/now"
  grep '^| ' docs/accuracy.md | grep -v '^| [^|]* | peer ' > "$work/committed"
  if ! diff -u "$work/committed" "$work/now" > "$work/diff"; then
    cat "$work/diff"
    echo "docs/accuracy.md is stale against the code (above: - committed, + now);"
    echo "rewrite it with scripts/accuracy-doc.sh --peers .venv-peers/bin/python"
    exit 1
  fi
  echo "docs/accuracy.md: $(wc -l < "$work/now") rows, as the code gives them"
  exit 0
fi

mkdir -p docs
{
  echo "# Accuracy"
  echo
  echo "Written by \`scripts/accuracy-doc.sh $*\` (\`jointlab bench accuracy --real ../shared/data/real $*\`, seed 1); degrees."
  echo
  target/release/jointlab bench accuracy --real "$real" "$@" 2>/dev/null
} > docs/accuracy.md
echo "wrote docs/accuracy.md"
