#!/usr/bin/env bash
# Installs the Debian 12 packages TopoVol needs (only the missing ones), then configures and builds
# a Release tree in build/. With --tests it also installs the independent checking tools.
# Idempotent: a second run installs nothing and rebuilds only what changed.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake ninja-build ccache g++ pkgconf
          libopenvdb-dev libnanovdb-dev libboost-iostreams-dev libtbb-dev
          libembree-dev libopenimageio-dev libglfw3-dev libimgui-dev libgl-dev
          catch2 nlohmann-json3-dev libcli11-dev)
if [[ "${1:-}" == "--tests" ]]; then
  packages+=(python3 python3-numpy python3-gudhi python3-openvdb libopenvdb-tools openimageio-tools blender
             xvfb xauth libgl1-mesa-dri)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if (( ${#missing[@]} )); then
  echo "installing: ${missing[*]}"
  sudo=""
  [[ "$(id -u)" -ne 0 ]] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build
