#!/usr/bin/env bash
# Installs the Debian 12 packages the build needs (only those missing), then configures and builds
# STORM-SIL in Release under build/. Safe to run again: it only does what is not done yet.
# Usage: bash scripts/setup.sh [TARGET...]   (as root, or with sudo available)
#   TARGET: only these build targets and what they need (scripts/demo.sh: storm); default: all.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config
  libembree-dev libeigen3-dev libfmt-dev libcxxopts-dev catch2 libyaml-cpp-dev libopencv-dev nlohmann-json3-dev
  libtorch-dev libopenblas0-openmp libtcmalloc-minimal4 libpcl-dev nettle-dev
  # ROS 2 recordings without ROS 2: MCAP chunks (zstd, lz4, CRC32) and rosbag2's SQLite storage
  libzstd-dev liblz4-dev zlib1g-dev libsqlite3-dev
  python3 python3-matplotlib
  # ROS 1 (Debian's Noetic-era 1.15): bags in storm replay / simulate / run / score, storm_node, and
  # the real parts its tests start (roscore, rosbag play / record, python3-rosbag)
  librosbag-dev libroscpp-dev libtopic-tools-dev libsensor-msgs-dev libnav-msgs-dev libvisualization-msgs-dev
  libgeometry-msgs-dev libtf2-msgs-dev ros-core python3-rosbag python3-sensor-msgs python3-nav-msgs
  python3-tf2-msgs python3-numpy
  # Slurm 22.05 and munge: storm slurm's test starts a controller and a node on 127.0.0.1
  slurm-wlm munge
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# node and npm: the rosbag2 test writes its MCAP files with npm packages (tests/rosbag2/). Debian's,
# unless a node with its npm is installed already (NodeSource's nodejs bundles npm and conflicts
# with Debian's npm package).
command -v npm >/dev/null || missing+=(nodejs npm)
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
    SUDO=sudo
  fi
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

BUILD_DIR=${STORM_BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build "$BUILD_DIR" -j2 "${targets[@]}"
