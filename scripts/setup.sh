#!/usr/bin/env bash
# Installs every Debian package the project needs (skips what is installed),
# configures and builds in ./build (Release). Idempotent; run as root on Debian 12.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
pkgs=(g++ cmake ninja-build ccache pkg-config
      libdeal.ii-dev libeigen3-dev libhdf5-openmpi-dev
      libgtest-dev libbenchmark-dev gnuplot-nox openmpi-bin
      python3-matplotlib python3-h5py python3-numpy)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "[setup] installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "[setup] all Debian packages present"
fi
cd "$here"
if [ ! -f build/build.ninja ]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build build -j "$(nproc)"
