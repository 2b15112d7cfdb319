#!/usr/bin/env bash
# README command 2: installs what is missing, builds, runs the whole suite.
set -euo pipefail
cd "$(dirname "$0")"
./build.sh
cd build
ctest -j "$(nproc)" --output-on-failure --timeout 600
