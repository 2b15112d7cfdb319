#!/usr/bin/env bash
# Installs what is missing, then configures and builds proxima in build/
# (Release): the `proxima` command line and its libraries, or with --all
# every target (tests and benchmarks too). Other arguments go to the CMake
# configure step.
set -euo pipefail
cd "$(dirname "$0")"
target=(--target proxima)
if [ "${1:-}" = "--all" ]; then
  target=()
  shift
fi
./install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j "$(nproc)" "${target[@]}"
