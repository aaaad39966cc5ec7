#!/usr/bin/env bash
# Checks deploy/systemd/: the unit with `systemd-analyze verify` and its
# exposure with `systemd-analyze security --offline`, the sysusers file with
# `systemd-sysusers --dry-run`, and that shuttled parses the example config
# (a build without Teknic's SDK then stops at the clearpath axis, with
# UNIMPLEMENTED, and not at a config error).
#
#   deploy/systemd/check.sh [SHUTTLED]     (default build/server/shuttled)
set -euo pipefail
cd "$(dirname "$0")/../.."
shuttled=$(realpath "${1:-build/server/shuttled}")
[[ -x $shuttled ]] || { echo "systemd-check: no $shuttled (build it first)" >&2; exit 1; }
command -v systemd-analyze > /dev/null || { echo "systemd-check: no systemd-analyze (apt-get install systemd)" >&2; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# verify needs ExecStart's binary to exist: point it at this build.
sed "s#/usr/local/bin/shuttled#$shuttled#" deploy/systemd/shuttled.service > "$tmp/shuttled.service"
systemd-analyze verify "$tmp/shuttled.service"
echo "systemd-check: systemd-analyze verify: ok ($(systemd-analyze --version | head -n1))"
systemd-analyze security --offline=yes --threshold=30 "$tmp/shuttled.service" | tail -n1

if command -v systemd-sysusers > /dev/null; then
  systemd-sysusers --dry-run "$PWD/deploy/systemd/shuttle.sysusers.conf" 2>&1 | sed 's/^/systemd-check: sysusers: /'
fi

out=$(cd "$tmp" && "$shuttled" --config "$OLDPWD/deploy/systemd/shuttled.yaml" --run-db "$tmp/runs.db" 2>&1) && {
  echo "systemd-check: shuttled started with the example config?" >&2; exit 1; }
if grep -q "config:" <<< "$out"; then
  echo "systemd-check: shuttled.yaml: $out" >&2; exit 1
elif grep -q "UNIMPLEMENTED: clearpath axis" <<< "$out"; then
  echo "systemd-check: shuttled.yaml parses (this build has no sFoundation, as expected)"
else
  echo "systemd-check: shuttled.yaml: unexpected: $out" >&2; exit 1
fi
echo "systemd-check: PASS"
