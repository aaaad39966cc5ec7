#!/bin/sh
# The container's entrypoint: shuttled from the environment, then any extra
# shuttled flags given as the container's command. A command that is not a
# flag (e.g. /bin/sh) is run instead.
#
#   SHUTTLE_LISTEN                 --listen (default 0.0.0.0:50051, inside the container)
#   SHUTTLE_CONFIG                 --config, when that file exists (default /etc/shuttle/shuttled.yaml;
#                                  without it: one real-time virtual axis0 on the reference stage)
#   SHUTTLE_RUN_DB                 --run-db (default /var/lib/shuttle/runs.db, in the volume)
#   SHUTTLE_CLOCK                  --clock realtime|accelerated for virtual axes (default: the config's)
#   SHUTTLE_TLS_DIR                TLS when it holds tls.crt and tls.key (a Kubernetes TLS Secret's
#                                  layout; client-ca.crt there too: mutual TLS). Default /etc/shuttle/tls
#   SHUTTLE_TOKENS_DIR             a bearer token per role from the files observe and operate there
#                                  (default /etc/shuttle/tokens)
#   SHUTTLE_BINARY                 the shuttled to run (default /usr/local/bin/shuttled; tests)
#   SHUTTLE_METRICS_LISTEN         --metrics-listen HOST:PORT: Prometheus metrics (default: none)
#   SHUTTLE_ALLOW_INSECURE_REMOTE  1: plaintext on a non-loopback address (--allow-insecure-remote).
#                                  Default 0: without TLS the server listens on the container's own
#                                  loopback only, for a proxy beside it (README, "Container")
set -eu

case "${1:-}" in
  "" | -*) ;;
  *) exec "$@" ;;
esac

listen="${SHUTTLE_LISTEN:-0.0.0.0:50051}"
tls_dir="${SHUTTLE_TLS_DIR:-/etc/shuttle/tls}"
tokens_dir="${SHUTTLE_TOKENS_DIR:-/etc/shuttle/tokens}"
tls=0
if [ -f "$tls_dir/tls.crt" ] && [ -f "$tls_dir/tls.key" ]; then
  tls=1
  set -- --tls-cert "$tls_dir/tls.crt" --tls-key "$tls_dir/tls.key" "$@"
  if [ -f "$tls_dir/client-ca.crt" ]; then set -- --tls-client-ca "$tls_dir/client-ca.crt" "$@"; fi
fi
for role in observe operate; do
  if [ -f "$tokens_dir/$role" ]; then set -- --token-file "$role=$tokens_dir/$role" "$@"; fi
done
host="${listen%:*}"
case "$host" in
  127.* | localhost | "[::1]") ;;
  *)
    if [ "$tls" = 0 ] && [ "${SHUTTLE_ALLOW_INSECURE_REMOTE:-0}" != 1 ]; then
      listen="127.0.0.1:${listen##*:}"
      echo "shuttled-entrypoint: no TLS in $tls_dir: listening on the container's loopback" \
           "($listen) only; mount a certificate there, or set SHUTTLE_ALLOW_INSECURE_REMOTE=1" >&2
    fi
    ;;
esac
if [ "${SHUTTLE_ALLOW_INSECURE_REMOTE:-0}" = 1 ]; then set -- --allow-insecure-remote "$@"; fi

set -- --listen "$listen" --run-db "${SHUTTLE_RUN_DB:-/var/lib/shuttle/runs.db}" "$@"
config="${SHUTTLE_CONFIG:-/etc/shuttle/shuttled.yaml}"
if [ -f "$config" ]; then
  set -- --config "$config" "$@"
else
  echo "shuttled-entrypoint: no $config, using the built-in default (one virtual axis)" >&2
fi
if [ -n "${SHUTTLE_METRICS_LISTEN:-}" ]; then
  set -- --metrics-listen "$SHUTTLE_METRICS_LISTEN" "$@"
fi
if [ -n "${SHUTTLE_CLOCK:-}" ]; then
  set -- --clock "$SHUTTLE_CLOCK" "$@"
fi
exec "${SHUTTLE_BINARY:-/usr/local/bin/shuttled}" "$@"
