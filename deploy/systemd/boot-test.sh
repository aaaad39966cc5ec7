#!/usr/bin/env bash
# Runs deploy/systemd/shuttled.service under a real systemd 252: boots a
# Debian 12 root (the container base image plus systemd and shuttled's
# libraries) with systemd-nspawn, with the unit and the sysusers file
# installed unchanged, and checks that the hardened service:
#   - starts, and serves grpc.health.v1, Plan and Execute (deploy/container/smoke.py)
#     on the host's loopback (nspawn shares the host's network here);
#   - runs as the user shuttle with the group dialout, no capabilities,
#     no_new_privs and a seccomp filter;
#   - keeps its run DB in /var/lib/shuttle (StateDirectory), owned by shuttle;
#   - is restarted after SIGKILL (Restart=on-failure), and stops cleanly on
#     `systemctl stop` (SIGTERM: result success).
# There is no SDK and no hub here, so /etc/shuttle/shuttled.yaml is a virtual
# axis instead of deploy/systemd/shuttled.yaml (deploy/systemd/check.sh
# checks that one parses). DevicePolicy/DeviceAllow are reported, not
# proved: on a cgroup-v1 host such as this one the container's systemd has no
# device controller, so nothing enforces them (a Pi on bookworm uses cgroup v2
# and BPF).
#
#   deploy/systemd/boot-test.sh [SHUTTLED]     (default build/server/shuttled; root only)
set -euo pipefail
cd "$(dirname "$0")/../.."
repo=$(pwd)
shuttled=$(realpath "${1:-build/server/shuttled}")
storage_root=${SHUTTLE_CONTAINER_ROOT:-/var/lib/containers/storage}
B=(buildah --storage-driver vfs --root "$storage_root")
PY=/usr/bin/python3
root_image=localhost/shuttle-systemd-test:bookworm
t_start=$(date +%s)
step() { printf '[%4ds] %s\n' "$(($(date +%s) - t_start))" "$*"; }
die() { echo "boot-test: FAILED: $*" >&2; exit 1; }

[[ $(id -u) -eq 0 ]] || die "run as root"
[[ -x $shuttled ]] || die "no $shuttled (build it first)"
need=()
command -v systemd-nspawn > /dev/null || need+=(systemd-container)
command -v protoc > /dev/null || need+=(protobuf-compiler)
command -v grpc_python_plugin > /dev/null || need+=(protobuf-compiler-grpc)
if ((${#need[@]})); then
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" > /dev/null
fi
deploy/container/base.sh

# The libraries shuttled links against, as in the Containerfile.
packages=$(ldd "$shuttled" | awk '/=> \//{print $3}' | while read -r lib; do
  real=$(readlink -f "$lib")
  dpkg -S "$real" 2> /dev/null || dpkg -S "${real#/usr}" 2> /dev/null || dpkg -S "$lib"
done | cut -d: -f1 | sort -u | tr '\n' ' ')

# A root with systemd and those libraries, cached as an image (keyed by the list).
key=$(echo "$packages" | sha256sum | cut -c1-12)
if [[ $("${B[@]}" inspect --type image --format '{{index .ImageAnnotations "shuttle.packages"}}' \
        "$root_image" 2> /dev/null || true) != "$key" ]]; then
  step "making $root_image (systemd, $packages)"
  ctr=$("${B[@]}" from --pull=never localhost/debian:bookworm)
  "${B[@]}" run --isolation chroot --network host "$ctr" -- sh -c \
    "apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
       systemd systemd-sysv dbus $packages > /dev/null && rm -rf /var/lib/apt/lists/*"
  "${B[@]}" config --annotation "shuttle.packages=$key" "$ctr"
  "${B[@]}" commit --rm --quiet "$ctr" "$root_image" > /dev/null
fi

ctr=$("${B[@]}" from --pull=never --name "shuttle-boot-test-$$" "$root_image")
nspawn_pid=""
work=$(mktemp -d /var/tmp/shuttle-boot-test.XXXXXX)
cleanup() {
  set +e
  if [[ -n $nspawn_pid ]] && kill -0 "$nspawn_pid" 2> /dev/null; then
    [[ -n ${leader:-} ]] && nsenter -t "$leader" -a systemctl poweroff 2> /dev/null
    for _ in $(seq 50); do kill -0 "$nspawn_pid" 2> /dev/null || break; sleep 0.2; done
    kill -0 "$nspawn_pid" 2> /dev/null && kill -TERM "$nspawn_pid"
    wait "$nspawn_pid" 2> /dev/null
  fi
  "${B[@]}" umount "$ctr" > /dev/null
  "${B[@]}" rm "$ctr" > /dev/null
  rm -rf "$work"
}
trap cleanup EXIT
root=$("${B[@]}" mount "$ctr")

install -m 0755 "$shuttled" "$root/usr/local/bin/shuttled"
install -D -m 0644 deploy/systemd/shuttle.sysusers.conf "$root/etc/sysusers.d/shuttle.conf"
install -m 0644 deploy/systemd/shuttled.service "$root/etc/systemd/system/shuttled.service"
ln -sf /etc/systemd/system/shuttled.service "$root/etc/systemd/system/multi-user.target.wants/shuttled.service"
port=$("$PY" -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
install -d -m 0755 "$root/etc/shuttle"
cat > "$root/etc/shuttle/shuttled.yaml" << EOF
listen: 127.0.0.1:$port
axes:
  - name: axis0
    backend: virtual
    stage: reference
EOF

step "booting systemd in nspawn (root $root)"
systemd-nspawn --quiet --register=no --keep-unit --directory="$root" --boot \
  < /dev/null > "$work/console.log" 2>&1 &
nspawn_pid=$!
leader=""
for _ in $(seq 100); do
  read -r leader _ < <(cat /proc/"$nspawn_pid"/task/*/children 2> /dev/null) || true
  [[ -n $leader ]] && "$PY" deploy/container/health.py "127.0.0.1:$port" > /dev/null 2>&1 && break
  kill -0 "$nspawn_pid" 2> /dev/null || { cat "$work/console.log" >&2; die "nspawn exited"; }
  sleep 0.3
done
E=(nsenter -t "$leader" -a)
"$PY" deploy/container/health.py "127.0.0.1:$port" ||
  { "${E[@]}" journalctl -u shuttled --no-pager | tail -n 20 >&2; die "shuttled under systemd is not healthy"; }
step "$("${E[@]}" systemctl --version | head -n1): shuttled.service $("${E[@]}" systemctl is-active shuttled)"

protoc -I proto --python_out="$work" --grpc_out="$work" \
  --plugin=protoc-gen-grpc="$(command -v grpc_python_plugin)" \
  shuttle/v1/stage.proto shuttle/v1/plan.proto shuttle/v1/execute.proto shuttle/v1/sweep.proto \
  shuttle/v1/runs.proto shuttle/v1/motion.proto google/rpc/error_details.proto
SHUTTLE_PY_STUBS=$work "$PY" deploy/container/smoke.py "127.0.0.1:$port" || die "Plan/Execute under systemd"

show() { "${E[@]}" systemctl show shuttled -p "$1" --value; }
pid=$(show MainPID)
status=$("${E[@]}" cat /proc/"$pid"/status)
uid=$(awk '/^Uid:/ {print $2}' <<< "$status")
groups=$(awk '/^Groups:/ {$1 = ""; print}' <<< "$status")
[[ $("${E[@]}" id -u shuttle) == "$uid" ]] || die "shuttled runs as uid $uid, not shuttle"
[[ " $groups " == *" $("${E[@]}" getent group dialout | cut -d: -f3) "* ]] || die "not in dialout (groups$groups)"
grep -q '^CapEff:[[:space:]]*0000000000000000' <<< "$status" || die "shuttled has capabilities"
grep -q '^NoNewPrivs:[[:space:]]*1' <<< "$status" || die "no_new_privs is off"
grep -q '^Seccomp:[[:space:]]*2' <<< "$status" || die "no seccomp filter"
step "shuttled pid $pid: user shuttle (uid $uid), groups$groups, no capabilities, no_new_privs, seccomp"
[[ $("${E[@]}" stat -c %U /var/lib/shuttle/runs.db) == shuttle ]] || die "run DB not in /var/lib/shuttle"
step "run DB: /var/lib/shuttle/runs.db ($("${E[@]}" stat -c '%U %a %s bytes' /var/lib/shuttle/runs.db))"
step "devices: $(show DevicePolicy) policy, $(show DeviceAllow | tr '\n' ' ')(not enforced here: cgroup v1)"

"${E[@]}" sh -c "kill -KILL $pid"
for _ in $(seq 50); do
  [[ $(show NRestarts) == 1 && $(show SubState) == running ]] &&
    "$PY" deploy/container/health.py "127.0.0.1:$port" > /dev/null 2>&1 && break
  sleep 0.3
done
[[ $(show NRestarts) == 1 ]] || die "not restarted after SIGKILL"
step "SIGKILL: restarted (NRestarts 1, pid $(show MainPID)), healthy again"

"${E[@]}" systemctl stop shuttled
[[ $(show Result) == success && $(show ExecMainStatus) == 0 ]] || die "unclean stop: $(show Result)"
"${E[@]}" journalctl -u shuttled --no-pager | grep -q "shuttled stopped" || die "no 'shuttled stopped' in the journal"
step "systemctl stop: result success, 'shuttled stopped' in the journal"
step "boot test: PASS"
