#!/bin/bash
# check_rooms.sh passes on the tree and fails on each breach planted in a
# copy of it: a proto include in a use case, a v1:: type in the motion
# core, a use-case call in the conversion layer, a file outside the rooms.
set -u
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
"$here/check_rooms.sh" "$root" || { echo "FAIL: the tree breaks its rooms"; exit 1; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
plant() {  # plant NAME COMMAND...: in a fresh copy, COMMAND must make the check fail
  local name="$1"; shift
  rm -rf "$work/server" && cp -r "$root/server" "$work/server"
  (cd "$work" && "$@")
  if "$here/check_rooms.sh" "$work" > "$work/out" 2>&1; then
    echo "FAIL: the check missed: $name"; failures=$((failures + 1))
  else
    echo "caught: $name: $(grep -m1 check_rooms: "$work/out")"
  fi
}
plant "a proto include in plan/" sed -i '1i #include "shuttle/v1/plan.pb.h"' server/plan/plan.h
plant "a v1:: type in motion/" sed -i '$a // v1::ExecuteRequest' server/motion/execution.cc
plant "RunPlan in wire/" sed -i '$a void F() { RunPlan(a, b, c); }' server/wire/plan_wire.cc
plant "a file in no room" touch server/loose.cc
[ "$failures" -eq 0 ] && echo "check_rooms_test: all planted breaches caught"
exit "$failures"
