#!/usr/bin/env bash
# The container test's fast part, run by the test command: the image's
# health probe and the smoke client (its stubs made by make-stubs.sh) against
# a shuttled built on the host. The image build itself is test.sh.
#   deploy/container/smoke-host.sh SHUTTLED
set -euo pipefail
shuttled=${1:?usage: $0 SHUTTLED}
here=$(cd "$(dirname "$0")" && pwd)
PY=/usr/bin/python3
stubs=$(mktemp -d)
trap 'rm -rf "$stubs"' EXIT
"$here/make-stubs.sh" "$stubs"
SHUTTLE_PY_STUBS=$stubs "$here/../../tests/integration/with_server.sh" "$shuttled" \
  --clock accelerated -- bash -c \
  '"$0" "$1/health.py" "$SHUTTLE_TARGET" && "$0" "$1/smoke.py" "$SHUTTLE_TARGET"' "$PY" "$here"
echo "container smoke (host-built shuttled): PASS"
