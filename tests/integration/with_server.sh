#!/usr/bin/env bash
# Runs a command against a fresh shuttled on a free loopback port:
#   with_server.sh SHUTTLED [shuttled args...] -- COMMAND [args...]
# The command sees the address in $SHUTTLE_TARGET (and, when the server
# serves metrics, their URL in $SHUTTLE_METRICS_URL); the server is stopped
# with SIGTERM afterwards (and must exit 0). Exit code: the command's, or
# the server's if the command passed and the server did not stop cleanly.
set -euo pipefail
shuttled="$1"; shift
server_args=()
while [[ $# -gt 0 && "$1" != "--" ]]; do server_args+=("$1"); shift; done
[[ "${1:-}" == "--" ]] && shift
workdir="$(mktemp -d)"
trap 'rm -rf "$workdir"' EXIT
"$shuttled" --listen 127.0.0.1:0 --run-db "$workdir/runs.db" "${server_args[@]}" \
  > "$workdir/stdout" 2> "$workdir/stderr" &
server_pid=$!
for _ in $(seq 1 200); do
  if grep -q "shuttled listening on" "$workdir/stdout" 2>/dev/null; then break; fi
  if ! kill -0 "$server_pid" 2>/dev/null; then cat "$workdir/stderr" >&2; exit 1; fi
  sleep 0.05
done
SHUTTLE_TARGET="$(sed -n 's/^shuttled listening on //p' "$workdir/stdout" | head -n1)"
if [[ -z "$SHUTTLE_TARGET" ]]; then echo "shuttled did not start" >&2; kill "$server_pid"; exit 1; fi
export SHUTTLE_TARGET
for _ in $(seq 1 20); do  # the metrics line follows the first at once, when there is one
  SHUTTLE_METRICS_URL="$(sed -n 's/^shuttled metrics on //p' "$workdir/stdout" | head -n1)"
  [[ -n "$SHUTTLE_METRICS_URL" || ! " ${server_args[*]} " =~ " --metrics-listen " ]] && break
  sleep 0.05
done
export SHUTTLE_METRICS_URL
set +e
"$@"
rc=$?
kill -TERM "$server_pid"
wait "$server_pid"
server_rc=$?
set -e
if [[ $rc -eq 0 && $server_rc -ne 0 ]]; then
  echo "shuttled exited with $server_rc after SIGTERM" >&2
  cat "$workdir/stderr" >&2
  exit "$server_rc"
fi
exit "$rc"
