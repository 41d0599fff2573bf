#!/usr/bin/env bash
# Builds clogsim in Release into build/ and runs the default test suite (label "unit").
# The Release build includes MPI (mpirun -np 2 sweeps are part of the suite). With --sanitize:
# the same suite built with AddressSanitizer + UBSan into build-asan/ (without MPI, whose own
# allocations the leak checker would report).
set -euo pipefail
cd "$(dirname "$0")/.."
dir=build type=Release extra=(-DCLOGSIM_MPI=ON) timeout=900
if [ "${1:-}" = "--sanitize" ]; then
  # validate mode is on there (events/edmd_settings.hpp): the longest tests take 300-400 s on
  # 2 cores, so each gets twice the Release build's limit
  dir=build-asan type=RelWithDebInfo extra=(-DCLOGSIM_SANITIZE=ON -DCLOGSIM_BENCHMARKS=OFF)
  timeout=1800
fi
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE="$type" "${extra[@]}" >/dev/null
cmake --build "$dir" -j"$(nproc)"
ctest --test-dir "$dir" -L unit --output-on-failure -j"$(nproc)" --timeout "$timeout"
