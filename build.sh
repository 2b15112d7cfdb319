#!/usr/bin/env bash
# Installs what is missing, then configures and builds proxima in build/
# (Release). Extra arguments go to the CMake configure step.
set -euo pipefail
cd "$(dirname "$0")"
./install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j "$(nproc)"
