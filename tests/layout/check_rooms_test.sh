#!/bin/bash
# check_rooms.sh passes on the tree and on a copy of it, and fails, naming
# the breach, on each breach planted in the copy: a proto include in a use
# case, a v1:: type in the motion core, a use-case call in the conversion
# layer, an include of a room above, a file outside the rooms, a "Where to add" row naming a file the
# tree no longer has.
set -u
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
"$here/check_rooms.sh" "$root" || { echo "FAIL: the tree breaks its rooms"; exit 1; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fresh_copy() {
  rm -rf "$work/copy" && mkdir -p "$work/copy"
  (cd "$root" && cp -r --parents server proto README.md hal/src hal/include hal/CMakeLists.txt \
      planner/CMakeLists.txt client/cli client/python/shuttle_client tests/layout tests/server \
      tests/integration tests/security tests/fuzz tests/client "$work/copy/" &&
      mkdir -p "$work/copy/client/node")
}
fresh_copy
"$here/check_rooms.sh" "$work/copy" > /dev/null || { echo "FAIL: the copy breaks its rooms"; exit 1; }
failures=0
plant() {  # plant NAME EXPECTED COMMAND...: COMMAND in a fresh copy must fail the check with EXPECTED
  local name="$1" expected="$2"; shift 2
  fresh_copy
  (cd "$work/copy" && "$@")
  if "$here/check_rooms.sh" "$work/copy" > "$work/out" 2>&1; then
    echo "FAIL: the check missed: $name"; failures=$((failures + 1))
  elif ! grep -q -- "$expected" "$work/out"; then
    echo "FAIL: $name: the check failed without saying '$expected':"; cat "$work/out"
    failures=$((failures + 1))
  else
    echo "caught: $name: $(grep -m1 -- "$expected" "$work/out")"
  fi
}
plant "a proto include in plan/" 'plan.h: the core includes' \
  sed -i '1i #include "shuttle/v1/plan.pb.h"' server/plan/plan.h
plant "a v1:: type in motion/" 'motion/: names a v1::' \
  sed -i '$a // v1::ExecuteRequest' server/motion/execution.cc
plant "RunPlan in wire/" 'wire/ calls a use case' \
  sed -i '$a void F() { RunPlan(a, b, c); }' server/wire/plan_wire.cc
plant "an upward include, motion/ -> plan/" 'motion/ includes plan/plan.h (not below it)' \
  sed -i '1i #include "shuttle/server/plan/plan.h"' server/motion/execution.cc
plant "an upward include, config/ -> service/" 'config/ includes service/auth.h (not below it)' \
  sed -i '1i #include "shuttle/server/service/auth.h"' server/config/config.h
plant "a file in no room" 'server/loose.cc is in no room' touch server/loose.cc
plant "a where-to-add row naming a file that moved" 'names server/service/request_bytes.h' \
  rm server/service/request_bytes.h
[ "$failures" -eq 0 ] && echo "check_rooms_test: all planted breaches caught"
exit "$failures"
