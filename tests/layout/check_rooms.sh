#!/bin/bash
# The server's rooms keep their rules (README, "Layout"): the use cases
# (plan/) and the motion core (motion/) include no proto, no gRPC and no
# wire conversion (the proto-free field paths, wire/wire_paths.h, aside),
# and nothing of the service but its thread pool; wire/ calls no use case
# and no planner solver; every file of server/ sits in a room. Prints each
# breach and exits 1 if there is one. Usage: check_rooms.sh [SOURCE_DIR]
set -u
root="${1:-$(cd "$(dirname "$0")/../.." && pwd)}"
server="$root/server"
breaches=0
breach() { echo "check_rooms: $*"; breaches=$((breaches + 1)); }

for room in plan motion; do
  while IFS= read -r line; do
    file="${line%%:*}"
    include="${line#*:}"
    case "$include" in
      *'shuttle/server/wire/wire_paths.h"'*) ;;
      *'shuttle/server/service/request_pool.h"'*) ;;
      *'.pb.h"'* | *'grpcpp/'* | *'shuttle/server/wire/'* | *'shuttle/server/service/'* | *'google/protobuf'*)
        breach "${file#"$root"/}: the core includes ${include#*#include }" ;;
    esac
  done < <(grep -H '^#include' "$server/$room"/*.h "$server/$room"/*.cc)
  if grep -Hn 'v1::' "$server/$room"/*.h "$server/$room"/*.cc; then
    breach "$room/: names a v1:: (wire) type"
  fi
done

# The conversion layer converts: no plan, no sweep, no execution.
if grep -Hn -E '\b(RunPlan|PreparePlan|RunSweep|RunExecution|RunCalibrate|RunIdentify|PlannedMotion)\(' \
    "$server/wire"/*.cc; then
  breach "wire/ calls a use case"
fi

for f in "$server"/*; do
  case "$(basename "$f")" in
    CMakeLists.txt | main.cc | service_context.h | config | motion | plan | records | service | wire) ;;
    *) breach "server/$(basename "$f") is in no room" ;;
  esac
done

# The README's "Where to add" table names files that exist (new ones are
# written with a <placeholder> and left out).
readme="$root/README.md"
if [ -f "$readme" ]; then
  table="$(sed -n '/^### Where to add/,/^## /p' "$readme")"
  [ -n "$table" ] || breach "README.md has no \"Where to add\" section"
  while IFS= read -r path; do
    case "$path" in *'<'* | *'{'*) continue ;; esac
    [ -e "$root/$path" ] || breach "README.md \"Where to add\" names $path, which is not in the tree"
  done < <(grep -o '`[a-z_./-]*/[a-z_./-]*`' <<< "$table" | tr -d '`' | sort -u)
fi

if [ "$breaches" -ne 0 ]; then
  echo "check_rooms: $breaches breach(es)"
  exit 1
fi
echo "check_rooms: the rooms keep their rules"
