#!/usr/bin/env bash
# Installs the Debian packages the framework needs (idempotent; as root or through sudo) and
# builds it in Release mode into build/. Usage: scripts/setup.sh [--no-build]
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config
  libtorch-dev libopenblas0-pthread libgloo-dev
  libeigen3-dev libopencv-dev libhdf5-dev hdf5-tools libyaml-cpp-dev libspdlog-dev catch2
  libmujoco-dev libosmesa6-dev gnuplot-nox libprotobuf-dev protobuf-compiler zlib1g-dev nlohmann-json3-dev
  # Independent cross-checks used by tests only (they skip where these are absent).
  python3-h5py python3-torch python3-protobuf
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present"
fi

if [ "${1:-}" != "--no-build" ]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  # Two parallel jobs: LibTorch translation units need ~1.5 GB each and the machine has 2 cores.
  cmake --build build -j "${CEC_BUILD_JOBS:-2}"
fi
