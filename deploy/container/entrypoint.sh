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
#   SHUTTLE_ALLOW_INSECURE_REMOTE  1: plaintext on a non-loopback address (--allow-insecure-remote,
#                                  when this shuttled has it); 0: a non-loopback address needs tls
set -eu

case "${1:-}" in
  "" | -*) ;;
  *) exec "$@" ;;
esac

set -- --listen "${SHUTTLE_LISTEN:-0.0.0.0:50051}" --run-db "${SHUTTLE_RUN_DB:-/var/lib/shuttle/runs.db}" "$@"
config="${SHUTTLE_CONFIG:-/etc/shuttle/shuttled.yaml}"
if [ -f "$config" ]; then
  set -- --config "$config" "$@"
else
  echo "shuttled-entrypoint: no $config, using the built-in default (one virtual axis)" >&2
fi
if [ -n "${SHUTTLE_CLOCK:-}" ]; then
  set -- --clock "$SHUTTLE_CLOCK" "$@"
fi
if [ "${SHUTTLE_ALLOW_INSECURE_REMOTE:-0}" = 1 ] &&
   /usr/local/bin/shuttled --help 2>/dev/null | grep -q -- --allow-insecure-remote; then
  set -- --allow-insecure-remote "$@"
fi
exec /usr/local/bin/shuttled "$@"
