#!/usr/bin/env bash
# The container test's fast part, run by the test command against a
# shuttled built on the host (the image build itself is test.sh):
#   1. the image's health probe and the smoke client (stubs of every proto by
#      make-stubs.sh) against a plain loopback server;
#   2. the image's entrypoint without a certificate on 0.0.0.0: it binds the
#      container's loopback only;
#   3. the entrypoint with the certificate and tokens make-secrets.sh makes:
#      TLS, health from the probe's defaults, the smoke client with the
#      operate token; plaintext and a missing token are refused.
#   deploy/container/smoke-host.sh SHUTTLED
set -euo pipefail
shuttled=$(realpath "${1:?usage: $0 SHUTTLED}")
here=$(cd "$(dirname "$0")" && pwd)
PY=/usr/bin/python3
tmp=$(mktemp -d)
pid=""
cleanup() {
  [[ -n $pid ]] && kill "$pid" 2> /dev/null && wait "$pid" 2> /dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
"$here/make-stubs.sh" "$tmp/stubs"
export SHUTTLE_PY_STUBS=$tmp/stubs

# 1.
"$here/../../tests/integration/with_server.sh" "$shuttled" --clock accelerated -- bash -c \
  '"$0" "$1/health.py" "$SHUTTLE_TARGET" && "$0" "$1/smoke.py" "$SHUTTLE_TARGET"' "$PY" "$here"

# Starts the entrypoint with `$@` as environment; waits for its address.
start() {
  env SHUTTLE_BINARY="$shuttled" SHUTTLE_CONFIG=/nonexistent SHUTTLE_RUN_DB="$tmp/runs-$1.db" \
    SHUTTLE_CLOCK=accelerated "${@:2}" "$here/entrypoint.sh" > "$tmp/out" 2> "$tmp/err" &
  pid=$!
  for _ in $(seq 100); do grep -q "listening on" "$tmp/out" && break; sleep 0.05; done
  address=$(sed -n 's/^shuttled listening on //p' "$tmp/out")
  [[ -n $address ]] || { cat "$tmp/err" >&2; echo "smoke-host: FAILED: no server ($1)" >&2; exit 1; }
}
stop() { kill "$pid"; wait "$pid" || true; pid=""; }

# 2.
start plain SHUTTLE_LISTEN=0.0.0.0:0 SHUTTLE_TLS_DIR="$tmp/none" SHUTTLE_TOKENS_DIR="$tmp/none"
[[ $address == 127.0.0.1:* ]] || { echo "smoke-host: FAILED: without TLS it listens on $address" >&2; exit 1; }
grep -q "listening on the container's loopback" "$tmp/err"
stop
echo "smoke-host: without a certificate the entrypoint binds $address only"

# 3.
"$here/../k8s/make-secrets.sh" "$tmp/secrets" > /dev/null
start tls SHUTTLE_LISTEN=127.0.0.1:0 SHUTTLE_TLS_DIR="$tmp/secrets" SHUTTLE_TOKENS_DIR="$tmp/secrets" \
  SHUTTLE_METRICS_LISTEN=127.0.0.1:0
SHUTTLE_TLS_DIR="$tmp/secrets" SHUTTLE_LISTEN="$address" "$PY" "$here/health.py"
SHUTTLE_SMOKE_CA="$tmp/secrets/ca.crt" SHUTTLE_SMOKE_TOKEN_FILE="$tmp/secrets/operate" \
  "$PY" "$here/smoke.py" "$address" > "$tmp/smoke-tls"
if "$PY" "$here/smoke.py" "$address" > /dev/null 2>&1; then
  echo "smoke-host: FAILED: plaintext reached the TLS server" >&2; exit 1
fi
if SHUTTLE_SMOKE_CA="$tmp/secrets/ca.crt" "$PY" "$here/smoke.py" "$address" > /dev/null 2>&1; then
  echo "smoke-host: FAILED: a call without a token was served" >&2; exit 1
fi
# SHUTTLE_METRICS_LISTEN: the metrics, counting the smoke's Execute.
metrics_url=$(sed -n 's/^shuttled metrics on //p' "$tmp/out")
[[ -n $metrics_url ]] || { echo "smoke-host: FAILED: SHUTTLE_METRICS_LISTEN served no metrics" >&2; exit 1; }
"$PY" -c '
import sys, urllib.request
text = urllib.request.urlopen(sys.argv[1], timeout=5).read().decode()
line = next(l for l in text.splitlines() if l.startswith("shuttle_axis_cycles_total{axis=\"axis0\"}"))
assert float(line.split()[-1]) > 0, line
print("smoke-host: metrics at " + sys.argv[1] + ": " + line)' "$metrics_url"
stop
echo "smoke-host: TLS with tokens from make-secrets.sh: health, smoke with the operate token; plaintext and no token refused"
echo "container smoke (host-built shuttled): PASS"
