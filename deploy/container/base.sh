#!/usr/bin/env bash
# Makes the local Debian 12 base image (default localhost/debian:bookworm) when
# the buildah storage does not have it yet: debootstrap --variant=minbase
# bookworm from the machine's own Debian mirror, with the machine's bookworm,
# bookworm-updates and bookworm-security sources written into it, imported
# with `buildah from scratch` + `buildah add` of the rootfs tarball +
# `buildah commit`. Installs buildah and debootstrap if missing. Run as root.
#
#   deploy/container/base.sh
#
# Environment: SHUTTLE_CONTAINER_ROOT (buildah storage, default
# /var/lib/containers/storage), SHUTTLE_BASE_IMAGE, DEBIAN_MIRROR (default:
# the machine's apt mirror). Storage driver vfs.
set -euo pipefail

base_image=${SHUTTLE_BASE_IMAGE:-localhost/debian:bookworm}
storage_root=${SHUTTLE_CONTAINER_ROOT:-/var/lib/containers/storage}
B=(buildah --storage-driver vfs --root "$storage_root")
t_start=$(date +%s)
step() { printf '[%4ds] %s\n' "$(($(date +%s) - t_start))" "$*"; }
die() { echo "base: FAILED: $*" >&2; exit 1; }
if [[ $(id -u) -ne 0 ]]; then die "run as root (debootstrap and buildah need it)"; fi

need=()
command -v buildah > /dev/null || need+=(buildah)
command -v debootstrap > /dev/null || need+=(debootstrap)
if ((${#need[@]})); then
  step "installing ${need[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${need[@]}" > /dev/null
fi

# The machine's mirror of a suite: the first entry for it in the apt sources
# (one-line sources.list or deb822 *.sources; comments skipped).
machine_mirror() {
  local suite=$1 f
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [[ -f $f ]] || continue
    awk -v suite="$suite" '$1 == "deb" { for (i = 2; i < NF; i++) if ($i ~ /:\/\//) {
           if ($(i + 1) == suite) { print $i; exit } else break } }' "$f"
  done
  for f in /etc/apt/sources.list.d/*.sources; do
    [[ -f $f ]] || continue
    grep -v '^[[:space:]]*#' "$f" | awk -v suite="$suite" 'BEGIN { RS = ""; FS = "\n" }
         { uri = ""; ok = 0; deb = 0
           for (i = 1; i <= NF; i++) {
             if ($i ~ /^URIs:/) { split($i, a, /[ \t]+/); uri = a[2] }
             if ($i ~ /^Suites:/) { n = split($i, b, /[ \t]+/); for (j = 2; j <= n; j++) if (b[j] == suite) ok = 1 }
             if ($i ~ /^Types:/ && $i ~ /[ \t]deb([ \t]|$)/) deb = 1 }
           if (uri != "" && ok && deb) { print uri; exit } }'
  done
}

if "${B[@]}" inspect --type image "$base_image" > /dev/null 2>&1; then
  step "base $base_image: cached"
else
  mirror=${DEBIAN_MIRROR:-$(machine_mirror bookworm | head -n1)}
  [[ -n $mirror ]] || die "no bookworm mirror in /etc/apt/sources.list{,.d/*}; set DEBIAN_MIRROR"
  security=$(machine_mirror bookworm-security | head -n1)
  security=${security:-http://deb.debian.org/debian-security}
  step "base $base_image: debootstrap bookworm from $mirror"
  work=$(mktemp -d /var/tmp/shuttle-debootstrap.XXXXXX)
  trap 'rm -rf "$work"' EXIT
  nice debootstrap --variant=minbase bookworm "$work/rootfs" "$mirror" > "$work/debootstrap.log" 2>&1 ||
    { tail -n 20 "$work/debootstrap.log" >&2; die "debootstrap"; }
  # The same suites as the machine: bookworm, its updates and security.
  rm -f "$work/rootfs/etc/apt/sources.list"
  cat > "$work/rootfs/etc/apt/sources.list.d/debian.sources" << EOF
Types: deb
URIs: $mirror
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: $security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
  rm -rf "$work"/rootfs/var/cache/apt/archives/*.deb "$work"/rootfs/var/lib/apt/lists/*
  tar -C "$work/rootfs" --numeric-owner -cf "$work/rootfs.tar" .
  ctr=$("${B[@]}" from scratch)
  "${B[@]}" add "$ctr" "$work/rootfs.tar" / > /dev/null
  "${B[@]}" config --os linux --arch "$(dpkg --print-architecture)" --cmd /bin/bash \
    --env PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    --label org.opencontainers.image.description="Debian 12 minbase, debootstrap from $mirror" "$ctr"
  "${B[@]}" commit --rm --quiet "$ctr" "$base_image" > /dev/null
  rm -rf "$work"
  trap - EXIT
  step "base $base_image: committed"
fi
