#!/usr/bin/env bash
# Runs the README's two commands on a bare Debian 12, as a new user would: a fresh clone of this
# checkout and a copy of ../shared in a `debootstrap --variant=minbase bookworm` chroot, then
# `bash .ci/demo.sh` and `bash .ci/test.sh` inside it. Then installs the .deb that `cpack -G DEB`
# made there into a second bare chroot with `apt-get install ./topovol_*.deb` and runs the main
# job with the installed tool alone. Needs root, debootstrap and the network to Debian's mirror.
# Too slow for every CI run (about 30 minutes on 2 cores; the README gives the last times).
#
# Usage: sudo bash .ci/bare_check.sh [WORK_DIR]   (default /tmp/topovol-bare; reuses WORK_DIR/base.tgz)
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
work=${1:-/tmp/topovol-bare}
mirror=$(sed -n 's/^URIs: *//p' /etc/apt/sources.list.d/debian.sources 2>/dev/null | head -n 1)
mirror=${mirror:-http://deb.debian.org/debian}
mkdir -p "$work"

# A pristine minbase chroot, made once and unpacked afresh for each check.
if [[ ! -f "$work/base.tgz" ]]; then
  rm -rf "$work/base"
  debootstrap --variant=minbase bookworm "$work/base" "$mirror"
  tar -C "$work/base" -czf "$work/base.tgz" .
  rm -rf "$work/base"
fi

mounted=()
cleanup() {
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do umount -l "${mounted[i]}" 2>/dev/null || true; done
}
trap cleanup EXIT

# Unpacks a fresh chroot at $1 with /proc, /sys, /dev and name resolution.
fresh_root() {
  local root=$1
  rm -rf "$root"
  mkdir -p "$root"
  tar -C "$root" -xzf "$work/base.tgz"
  cp /etc/resolv.conf "$root/etc/resolv.conf"
  mount -t proc proc "$root/proc" && mounted+=("$root/proc")
  mount -t sysfs sys "$root/sys" && mounted+=("$root/sys")
  mount --bind /dev "$root/dev" && mounted+=("$root/dev")
  mount --bind /dev/pts "$root/dev/pts" && mounted+=("$root/dev/pts")
  mount -t tmpfs tmpfs "$root/dev/shm" && mounted+=("$root/dev/shm")
}

# Runs $2 as a login-less root shell inside chroot $1, with a plain environment.
in_root() {
  chroot "$1" /usr/bin/env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    LANG=C.UTF-8 TERM=dumb bash -c "$2"
}

seconds() { echo $((SECONDS - $1)); }

# 1. The two commands from a fresh clone, ../shared beside it.
root="$work/build-root"
fresh_root "$root"
mkdir -p "$root/work"
git clone -q "$src" "$root/work/topovol"
cp -a "$src/../shared" "$root/work/shared"
start=$SECONDS
in_root "$root" "cd /work/topovol && bash .ci/demo.sh"
demo=$(seconds $start)
test -s "$root/work/topovol/out/default.png"
start=$SECONDS
in_root "$root" "cd /work/topovol && bash .ci/test.sh"
tests=$(seconds $start)

# 2. The Debian package, made in that chroot, installed into a second bare one.
in_root "$root" "cd /work/topovol/build && cpack -G DEB >/dev/null && ls topovol_*.deb"
deb=$(ls "$root"/work/topovol/build/topovol_*.deb | head -n 1)
plain="$work/install-root"
fresh_root "$plain"
cp "$deb" "$plain/root/"
start=$SECONDS
in_root "$plain" "apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
  /root/$(basename "$deb") >/dev/null && cd /tmp && topovol generate phantom --size 64 -o phantom_64x64x64_uint8.raw &&
  topovol analyze phantom_64x64x64_uint8.raw --persistence 0.1 --relative --segments s.raw &&
  topovol render /usr/share/topovol/scenes/default.json -o default.png --passes 2 && test -s default.png &&
  test -f /usr/share/topovol/blender/render_vdb.py"
package=$(seconds $start)
if in_root "$plain" "dpkg -l | grep -E '^ii +[^ ]+-dev(:[a-z0-9]+)? '"; then
  echo "bare check: the package pulled in -dev packages" >&2
  exit 1
fi

echo "bare check passed: demo ${demo} s, tests ${tests} s, .deb install and main job ${package} s"
