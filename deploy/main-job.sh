#!/usr/bin/env bash
# The main job: install what is missing, build, start shuttled with the
# embedded virtual stage (real-time clock), plan the paper's reference case,
# execute it, print predicted against measured, and stop the server cleanly.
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
echo "== Plan: the 4 cm / 2 Hz trapezoid, paper mode (keep the time, cap the torque)"
ctl plan --rate 2hz --stroke 4cm --profile trapezoidal --mode paper \
  | grep -E "^(branch|stroke_m|peak_rpm|desired_peak_rpm|end_position_drift_m|binding|periodic_stroke_m) "
echo
echo "== Plan: the max cycle rate for a 4 cm stroke, and the vendor settings"
ctl plan --stroke 4cm --mode paper \
  | grep -E "^(cycle_hz|predicted_cycle_hz|predicted_cycle_hz_low|predicted_cycle_hz_high|per_move_overhead_ms|distance_counts|vel_limit_rpm|acc_limit_rpm_s|dwell_ms|time_optimal_cycle_hz|feasible_cycle_hz|thermal_continuous|thermal_time_allowed_s) "
echo
echo "== Execute: those settings, 10 cycles on the virtual stage (real time)"
summary="$(ctl execute --stroke 4cm --rate max --cycles 10 --json)"
echo "$summary" | /usr/bin/python3 -c '
import json, sys
s = json.load(sys.stdin)
p, m = s["predicted_cycle_hz"], s["measured_cycle_hz"]
print("completed %d of %d cycles (%s), run %s"
      % (s["completed_cycles"], s["requested_cycles"], s["stop_reason"], s["run_id"]))
print("predicted %.3f Hz   measured %.3f Hz   error %+.2f %%" % (p, m, 100 * (m - p) / p))
print("  with the drive timing of the axis: %.2f ms per move (RAS delay, Move Done; "
      "the plan above gives the band when it is unknown)" % s.get("per_move_overhead_ms", 0.0))
'
kill -TERM "$server"
wait "$server"
echo "shuttled stopped cleanly"
