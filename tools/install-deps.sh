#!/usr/bin/env bash
# Installs clogsim's build and test dependencies from Debian 12's archive (nothing is vendored or
# downloaded at configure time). Run as root, or with sudo available.
set -euo pipefail
packages=(
  build-essential cmake
  libeigen3-dev libboost-dev libboost-program-options-dev libgsl-dev nlohmann-json3-dev
  libglpk-dev  # the sleep groups' equilibrium test (events/group_statics.cpp)
  libbox2d-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-matplotlib python3-numpy python3-scipy
  ffmpeg  # clogsim movie (libx264) and ffprobe for its test
  libopenmpi-dev openmpi-bin  # the MPI build of clogsim sweep, tested in tools/test.sh
)
as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "clogsim: installing ${missing[*]}" >&2
  as_root apt-get update -qq
  DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
