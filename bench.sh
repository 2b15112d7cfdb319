#!/usr/bin/env bash
# Builds (installing what is missing) and runs the benchmarks: per-step
# solve times of the estimators (median, p99, max over a simulated flight).
set -euo pipefail
cd "$(dirname "$0")"
./build.sh
./build/test/benchmarks/estimator_benchmark "$@"
