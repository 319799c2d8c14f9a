#!/usr/bin/env bash
# Installs every Debian 12 package that the build, the demo and the tests need.
# Run as root (or through sudo). Safe to run again.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev libsuitesparse-dev libopenblas0-pthread libtbb-dev libboost-dev
  libopenmesh-dev nlohmann-json3-dev zlib1g-dev libx11-dev libgl-dev liblbfgspp-dev
  libvtk9-dev libvtk9-qt-dev python3-vtk9 python3-dev python3-numpy python3-distributed
  libinsighttoolkit5-dev libgdcm-dev libgdcm-tools
  qtbase5-dev libqt5opengl5-dev
  libgtest-dev libgmock-dev
  xvfb xauth mesa-utils libgl1-mesa-dri
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-dependencies: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-dependencies: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q "${missing[@]}"
