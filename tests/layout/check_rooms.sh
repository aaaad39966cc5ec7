#!/bin/bash
# The server's rooms keep their rules (README, "Layout"): the use cases
# (plan/) and the motion core (motion/) include no proto, no gRPC and no
# wire conversion (the proto-free field paths, wire/wire_paths.h, aside),
# and nothing of the service but its thread pool (direct includes: the
# composition root, service_context.h, still carries RunStore's header and
# its wire-typed reads into them, README "Layout"); rooms include only the
# rooms below them; wire/ calls no use case; every file of server/ but
# main.cc and service_context.h sits in a room. Prints each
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

# Which room may include which (README, "Layout": dependencies point down,
# service > wire > plan > motion > records > config; the two marked edges
# are the declared exceptions). A room's own headers and the top level's
# service_context.h (the composition root) are always allowed.
allowed_rooms() {
  case "$1" in
    service) echo "wire plan motion records config" ;;
    # beside service/: what Prometheus reads of the core (the core counts
    # through service_context.h, as it writes through RunStore)
    metrics) echo "motion records config" ;;
    wire) echo "plan motion records config" ;;
    plan) echo "motion records config wire/wire_paths.h service/request_pool.h" ;;
    motion) echo "records config wire/wire_paths.h" ;;
    # declared: the record keeps the motion's core types in the wire's form
    records) echo "motion/execution_types.h wire/conversion.h wire/calibrate_wire.h" ;;
    config) echo "wire/wire_paths.h" ;;
  esac
}
for room in service metrics wire plan motion records config; do
  allowed="$(allowed_rooms "$room")"
  while IFS= read -r line; do
    file="${line%%:*}"
    target="$(sed -n 's|.*#include "shuttle/server/\([a-z_]*/[a-z_]*\.h\)".*|\1|p' <<< "$line")"
    [ -n "$target" ] || continue
    target_room="${target%%/*}"
    [ "$target_room" = "$room" ] && continue
    ok=0
    for a in $allowed; do
      if [ "$a" = "$target_room" ] || [ "$a" = "$target" ]; then ok=1; fi
    done
    [ "$ok" -eq 1 ] || breach "${file#"$root"/}: $room/ includes $target (not below it)"
  done < <(grep -H '^#include "shuttle/server/' "$server/$room"/*.h "$server/$room"/*.cc)
done

# The conversion layer converts: no plan, no sweep, no execution.
if grep -Hn -E '\b(RunPlan|PreparePlan|RunSweep|RunExecution|RunCalibrate|RunIdentify|PlannedMotion)\(' \
    "$server/wire"/*.cc; then
  breach "wire/ calls a use case"
fi

for f in "$server"/*; do
  case "$(basename "$f")" in
    CMakeLists.txt | main.cc | service_context.h | config | metrics | motion | plan | records | service | wire) ;;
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
