#!/usr/bin/env bash
# The main job: install what is missing, build, start shuttled with the
# embedded virtual stage (real-time clock), plan the paper's reference case
# (its recommendation: the settings to program), execute them, print predicted
# against measured, and stop the server cleanly.
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/install-deps.sh
cmake --preset default >/dev/null
cmake --build --preset default --target shuttled shuttlectl

workdir="$(mktemp -d)"
trap 'rm -rf "$workdir"' EXIT
./build/server/shuttled --listen 127.0.0.1:0 --run-db "$workdir/runs.db" \
  > "$workdir/stdout" 2> "$workdir/server.log" &
server=$!
for _ in $(seq 1 100); do
  grep -q "listening on" "$workdir/stdout" 2>/dev/null && break
  sleep 0.05
done
target="$(sed -n 's/^shuttled listening on //p' "$workdir/stdout")"
[[ -n "$target" ]] || { cat "$workdir/server.log" >&2; exit 1; }
ctl() { ./build/client/cli/shuttlectl --target "$target" "$@"; }

echo "== shuttled on $target: virtual axis0, the reference stage"
ctl describe | head -8
echo
echo "== Plan: 2 Hz at 4 cm, the reference case: the settings to program"
ctl plan --rate 2hz --stroke 4cm
echo
echo "== Plan: the max cycle rate for a 4 cm stroke: the settings to program"
ctl plan --stroke 4cm
echo
echo "   beside it (plan --details): the paper's method, the time-optimal bound, the followable settings"
ctl plan --stroke 4cm --details \
  | grep -E "^(cycle_hz|paper_method_cycle_hz|time_optimal_cycle_hz|feasible_cycle_hz) "
echo
report() {
  /usr/bin/python3 -c '
import json, sys
s = json.load(sys.stdin)
p, m = s["predicted_cycle_hz"], s["measured_cycle_hz"]
v = s.get("vendor_settings", {})
print("%s: %s counts, %s rpm, %s rpm/s, %s ms dwell" % (sys.argv[1], v.get("distance_counts"),
      v.get("vel_limit_rpm"), v.get("acc_limit_rpm_s"), v.get("dwell_ms")))
print("completed %d of %d cycles (%s), run %s"
      % (s["completed_cycles"], s["requested_cycles"],
         s["stop_reason"].replace("STOP_REASON_", "").lower(), s["run_id"]))
print("predicted %.3f Hz   measured %.3f Hz   error %+.2f %%" % (p, m, 100 * (m - p) / p))
print("  with the drive timing of the axis: %.2f ms per move (RAS delay, Move Done; "
      "the plan above gives the band when it is unknown)" % s.get("per_move_overhead_ms", 0.0))
' "$1"
}
echo "== Execute: 2 Hz at 4 cm, the recommended settings, 6 cycles on the virtual stage (real time)"
ctl execute --stroke 4cm --rate 2hz --cycles 6 --json | report "2 Hz at 4 cm"
echo
echo "== Execute: the max rate for 4 cm, the recommended settings, 10 cycles (real time)"
ctl execute --stroke 4cm --rate max --cycles 10 --json | report "max rate at 4 cm"
kill -TERM "$server"
wait "$server"
echo "shuttled stopped cleanly"
