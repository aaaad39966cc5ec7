#!/usr/bin/env bash
# Proves deploy/container/Containerfile: builds the image with buildah (no
# container engine, no registry), starts shuttled inside it, checks health from
# the host and with the image's own probe, runs a Plan and a short Execute from
# the host, and cleans up. Not part of the default test command (its fast
# part, smoke-host.sh, is); run as root:
#
#   deploy/container/test.sh [--git-head | --git-rev=REV] [--clean]
#
#   --git-head     build the committed HEAD's sources (git archive) with this
#                  work tree's deploy/ on top, instead of the whole work tree
#   --git-rev=REV  the same with the sources of commit REV
#   --clean      afterwards also remove the shuttle image and the build cache
#                (the debian:bookworm base stays cached either way)
#
# Environment:
#   SHUTTLE_CONTAINER_ROOT   buildah storage root (default /var/lib/containers/storage)
#   SHUTTLE_BASE_IMAGE       base image name (default localhost/debian:bookworm)
#   SHUTTLE_IMAGE            image to build (default localhost/shuttle:test)
#   DEBIAN_MIRROR            debootstrap mirror (default: the machine's apt mirror)
#   SHUTTLE_CONTAINER_PRUNE_GB  prune the build cache (untagged images) after a run
#                               when the storage holds more than this (default 20)
#
# Storage driver: vfs everywhere (no overlay or fuse here). vfs stores every
# layer as a full copy: a build takes about 5 GB and each rebuild after a
# source change adds about 3 GB; `buildah --storage-driver vfs rmi --prune`
# reclaims it (and drops the cache).
set -euo pipefail

cd "$(dirname "$0")/../.."
repo=$(pwd)

git_head=0
git_rev=HEAD
clean=0
for arg in "$@"; do
  case "$arg" in
    --git-head) git_head=1 ;;
    --git-rev=*) git_head=1; git_rev=${arg#--git-rev=} ;;
    --clean) clean=1 ;;
    *) echo "usage: $0 [--git-head | --git-rev=REV] [--clean]" >&2; exit 2 ;;
  esac
done

base_image=${SHUTTLE_BASE_IMAGE:-localhost/debian:bookworm}
image=${SHUTTLE_IMAGE:-localhost/shuttle:test}
storage_root=${SHUTTLE_CONTAINER_ROOT:-/var/lib/containers/storage}
B=(buildah --storage-driver vfs --root "$storage_root")
PY=/usr/bin/python3   # Debian's: it has grpcio and protobuf (a pyenv python3 may not)

t_start=$(date +%s)
step() { printf '[%4ds] %s\n' "$(($(date +%s) - t_start))" "$*"; }
die() { echo "container-test: FAILED: $*" >&2; exit 1; }

if [[ $(id -u) -ne 0 ]]; then die "run as root (buildah with chroot isolation and debootstrap need it)"; fi

# ------------------------------------------------------------------ packages
need=()
for tool in buildah:buildah debootstrap:debootstrap protoc:protobuf-compiler \
            grpc_python_plugin:protobuf-compiler-grpc; do
  command -v "${tool%%:*}" > /dev/null || need+=("${tool#*:}")
done
"$PY" -c 'import grpc, google.protobuf' 2> /dev/null || need+=(python3-grpcio python3-protobuf)
if ((${#need[@]})); then
  step "installing ${need[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${need[@]}" > /dev/null
fi
step "buildah $("${B[@]}" --version | awk '{print $3}'), storage $storage_root (vfs)"

# ---------------------------------------------------------------- base image
"$repo/deploy/container/base.sh"

# --------------------------------------------------------------------- build
context=$repo
if ((git_head)); then
  context=$(mktemp -d /var/tmp/shuttle-context.XXXXXX)
  trap 'rm -rf "$context"' EXIT
  git -C "$repo" archive "$git_rev" | tar -C "$context" -x
  # The deploy files under test come from the work tree.
  rm -rf "$context/deploy"
  cp -a "$repo/deploy" "$context/deploy"
  step "context: git $git_rev ($(git -C "$repo" rev-parse --short "$git_rev")) + the work tree's deploy/, in $context"
else
  step "context: the work tree $repo"
fi
t_build=$(date +%s)
nice "${B[@]}" bud --isolation chroot --network host --pull=never --format docker --layers --force-rm \
  --build-arg BASE="$base_image" --build-arg JOBS=2 \
  --ignorefile "$repo/deploy/container/containerignore" \
  -f "$repo/deploy/container/Containerfile" -t "$image" "$context" > /var/tmp/shuttle-container-build.log 2>&1 ||
  { tail -n 40 /var/tmp/shuttle-container-build.log >&2; die "buildah bud (log: /var/tmp/shuttle-container-build.log)"; }
build_s=$(($(date +%s) - t_build))
if ((git_head)); then rm -rf "$context"; trap - EXIT; fi
step "image $image built in ${build_s}s ($("${B[@]}" images --format '{{.Size}}' "$image"))"

healthcheck=$("${B[@]}" inspect --type image --format '{{.Docker.Config.Healthcheck.Test}}' "$image")
[[ $healthcheck == *shuttle-health* ]] || die "image has no HEALTHCHECK (got $healthcheck)"
user=$("${B[@]}" inspect --type image --format '{{.Docker.Config.User}}' "$image")
[[ $user != "" && $user != root && $user != 0* ]] || die "image runs as root (User '$user')"
step "image: user $user, healthcheck $healthcheck"

# ----------------------------------------------------------------------- run
ctr=""
server_pid=""
runs=$(mktemp -d /var/tmp/shuttle-runs.XXXXXX)
stubs=$(mktemp -d /var/tmp/shuttle-stubs.XXXXXX)
log=$runs.log

# Every process below a pid (children of every thread), depth first.
descendants() {
  local child
  for child in $(cat /proc/"$1"/task/*/children 2> /dev/null); do
    echo "$child"
    descendants "$child"
  done
}

cleanup() {
  set +e
  if [[ -n $server_pid ]] && kill -0 "$server_pid" 2> /dev/null; then
    # SIGTERM to shuttled itself (buildah would SIGKILL it): it ramps the
    # axes to a stop and shuts down; then buildah run returns.
    for pid in $(descendants "$server_pid"); do
      [[ $(cat /proc/"$pid"/comm 2> /dev/null) == shuttled ]] && kill -TERM "$pid"
    done
    for _ in $(seq 50); do kill -0 "$server_pid" 2> /dev/null || break; sleep 0.2; done
    kill -0 "$server_pid" 2> /dev/null && kill -TERM "$server_pid"
    wait "$server_pid" 2> /dev/null
    if grep -q "shuttled stopped" "$log"; then step "server stopped on SIGTERM"; else
      echo "container-test: shuttled did not log a clean stop:" >&2; tail -n 5 "$log" >&2; fi
  fi
  [[ -n $ctr ]] && "${B[@]}" rm "$ctr" > /dev/null
  rm -rf "$runs" "$stubs" "$log"
  if ((clean)); then
    "${B[@]}" rmi "$image" > /dev/null
    "${B[@]}" rmi --prune > /dev/null
    step "removed $image and the build cache"
  elif (($(du -sm "$storage_root" | cut -f1) > ${SHUTTLE_CONTAINER_PRUNE_GB:-20} * 1024)); then
    "${B[@]}" rmi --prune > /dev/null
    step "storage over ${SHUTTLE_CONTAINER_PRUNE_GB:-20} GB: pruned the build cache"
  fi
}
trap cleanup EXIT

free_port() { "$PY" -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
port=$(free_port)
listen=127.0.0.1:$port
metrics=127.0.0.1:$(free_port)
chown 10001:10001 "$runs"   # the image's shuttle user owns its run records
# TLS and tokens as a deployment gets them (deploy/k8s/make-secrets.sh),
# readable by the shuttle user.
deploy/k8s/make-secrets.sh "$stubs/secrets" > /dev/null
chown -R 10001:10001 "$stubs/secrets"
ctr=$("${B[@]}" from --pull=never --name "shuttle-test-$$" "$image")
# buildah run gives each of the image's VOLUMEs an anonymous volume of its
# own and binds it over the same path as a -v mount, in no fixed order: the
# server then wrote its records to the anonymous one about two runs in
# three, and the volume stayed empty. The test container drops the image's
# VOLUME, so the -v mount below is the only one at /var/lib/shuttle.
"${B[@]}" config --volume /var/lib/shuttle- "$ctr"
# chroot isolation shares the host's network namespace (--network host says
# so), so the server's loopback port is the host's.
"${B[@]}" run --isolation chroot --network host -v "$runs:/var/lib/shuttle" \
  -v "$stubs/secrets:/etc/shuttle/tls:ro" -v "$stubs/secrets:/etc/shuttle/tokens:ro" \
  -e SHUTTLE_LISTEN="$listen" -e SHUTTLE_METRICS_LISTEN="$metrics" "$ctr" -- \
  /usr/local/bin/shuttled-entrypoint > "$log" 2>&1 &
server_pid=$!
for _ in $(seq 150); do
  grep -q "shuttled listening on" "$log" && break
  kill -0 "$server_pid" 2> /dev/null || { cat "$log" >&2; die "shuttled exited"; }
  sleep 0.2
done
grep -q "shuttled listening on $listen" "$log" || { cat "$log" >&2; die "shuttled did not listen on $listen"; }
step "server in container $ctr: $(grep 'listening on' "$log")"

shuttled_pid=""
for pid in $(descendants "$server_pid"); do
  [[ $(cat /proc/"$pid"/comm 2> /dev/null) == shuttled ]] && shuttled_pid=$pid
done
[[ -n $shuttled_pid ]] || die "no shuttled process below buildah run"
uid=$(awk '/^Uid:/ {print $2}' /proc/"$shuttled_pid"/status)
[[ $uid == 10001 ]] || die "shuttled runs as uid $uid, not 10001"
step "shuttled pid $shuttled_pid runs as uid $uid"

SHUTTLE_HEALTH_CA="$stubs/secrets/ca.crt" "$PY" deploy/container/health.py "$listen" ||
  die "health over TLS from the host"
# The image's own HEALTHCHECK command, in the container (its python3-grpcio).
"${B[@]}" run --isolation chroot --network host -v "$stubs/secrets:/etc/shuttle/tls:ro" \
  -e SHUTTLE_LISTEN="$listen" "$ctr" -- /usr/local/bin/shuttle-health ||
  die "HEALTHCHECK command in the container (TLS, the image's default CA path)"
step "health: SERVING over TLS (host and in-container probe)"

deploy/container/make-stubs.sh "$stubs"
SHUTTLE_PY_STUBS=$stubs SHUTTLE_SMOKE_CA="$stubs/secrets/ca.crt" \
  SHUTTLE_SMOKE_TOKEN_FILE="$stubs/secrets/operate" "$PY" deploy/container/smoke.py "$listen" ||
  die "Plan/Execute smoke test over TLS with the operate token"
if SHUTTLE_PY_STUBS=$stubs "$PY" deploy/container/smoke.py "$listen" > /dev/null 2>&1; then
  die "plaintext reached the TLS server"
fi

# The metrics the entrypoint serves from SHUTTLE_METRICS_LISTEN count the
# smoke test's Execute.
cycles=$("$PY" -c '
import sys, urllib.request
text = urllib.request.urlopen("http://" + sys.argv[1] + "/metrics", timeout=5).read().decode()
print(next(l.split()[-1] for l in text.splitlines()
           if l.startswith("shuttle_axis_cycles_total{axis=\"axis0\"}")))' "$metrics") ||
  die "no shuttle_axis_cycles_total at http://$metrics/metrics"
[[ ${cycles%.*} -gt 0 ]] || die "the metrics counted no cycles of the smoke test's Execute ($cycles)"
step "metrics at http://$metrics/metrics: shuttle_axis_cycles_total{axis=\"axis0\"} $cycles"

[[ -s $runs/runs.db ]] || die "no run records in the volume ($runs/runs.db): $(ls -la "$runs");" \
  "the server has open: $(ls -l /proc/"$shuttled_pid"/fd 2> /dev/null | grep -o '/[^ ]*runs[^ ]*' | tr '\n' ' ')"
[[ $(stat -c %u "$runs/runs.db") == 10001 ]] || die "runs.db not owned by the shuttle user"
step "run records in the volume: $(stat -c %s "$runs/runs.db") bytes"

cleanup
trap - EXIT
step "container test: PASS (build ${build_s}s, total $(($(date +%s) - t_start))s)"
