#!/usr/bin/env bash
# Installs the Debian 12 packages whirlbench needs, when they are missing. This is the project's
# only network use (apt-get); nothing is fetched at build or run time.
# Usage: scripts/setup.sh   (as root, or through sudo)
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libboost-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libtomlplusplus-dev libfmt-dev libtbb-dev
  libbullet-dev libode-dev libmujoco-dev
  libdart-dev libsimbody-dev libsiconos-kernel-dev libsiconos-numerics-dev libbox2d-dev
  gnuplot-nox libpng-dev
  pybind11-dev python3-pybind11 python3-numpy python3-matplotlib python3-pytest python3-dev
  chromium
  clang libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup: run as root or install sudo" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
