#!/usr/bin/env bash
# The main job: install what is missing, build, and run the reference case.
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/install-deps.sh
cmake --preset default >/dev/null
cmake --build --preset default --target shuttle-reference-report
./build/server/shuttle-reference-report
