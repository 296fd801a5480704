#!/usr/bin/env bash
# Installs every Debian 12 package that building, running and testing FaceMap Studio needs.
# Idempotent and non-interactive: safe to run on a machine that has nothing, or everything.
set -euo pipefail

packages=(
  # toolchain
  cmake ninja-build g++ pkg-config git ca-certificates ccache
  # libraries (one per job, see DESIGN.md)
  libeigen3-dev libopenmesh-dev libassimp-dev nlohmann-json3-dev libcli11-dev libtbb-dev
  # Qt 6 (widgets, OpenGL widget for the VTK bridge, print support for QCustomPlot, serial port)
  qt6-base-dev qt6-base-dev-tools libqt6opengl6-dev qt6-serialport-dev qt6-svg-dev
  libqcustomplot-dev
  # VTK 9.1 (rendering only; its Qt 5 module is never linked)
  libvtk9-dev
  # headless OpenGL and a virtual display for GUI tests and offscreen renders
  libegl-dev libgl1-mesa-dri libegl-mesa0 xvfb xauth
  # tests, benchmarks, image checks, packaging
  libgtest-dev libgmock-dev libbenchmark-dev imagemagick dpkg-dev file
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
