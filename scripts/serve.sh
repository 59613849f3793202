#!/usr/bin/env bash
# Set up what is missing, build the app (release), and serve it on
# http://127.0.0.1:8080. Extra arguments go to `trunk serve`.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
source scripts/env.sh
echo "JointLab: building, then serving on http://127.0.0.1:8080"
exec trunk serve --release "$@"
