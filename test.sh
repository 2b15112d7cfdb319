#!/usr/bin/env bash
# README command 2: installs what is missing, builds everything, runs the
# whole suite (ctest labels unit, study, packaging); then builds what meets
# untrusted input or does raw memory work with Clang under AddressSanitizer
# and UBSan, with the fuzz targets, and runs that layer there (label
# sanitize, with short fuzz runs).
#   ./test.sh --quick   the unit layer of the normal build only (development)
set -euo pipefail
cd "$(dirname "$0")"
./build.sh --all
if [ "${1:-}" = "--quick" ]; then
  (cd build && ctest -j "$(nproc)" -L unit --output-on-failure --timeout 600)
  exit 0
fi
(cd build && ctest -j "$(nproc)" --output-on-failure --timeout 600)
# Line tables only (-g1): the sanitizers' reports keep file and line, and
# the template-heavy build is a quarter faster than with full debug info.
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
  -DCMAKE_CXX_COMPILER=clang++ -DPROXIMA_SANITIZE=ON -DPROXIMA_FUZZ=ON \
  -DPROXIMA_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-sanitize -j "$(nproc)"
(cd build-sanitize && ctest -j "$(nproc)" -L sanitize --output-on-failure --timeout 900)
