#!/usr/bin/env bash
# Builds (installing what is missing) and runs the benchmarks: per-step
# times of the NMPC real-time iteration and of the estimators (median and
# spread over repetitions; p99 and max over a simulated flight), and a joint
# calibration fit of three 2-minute logs.
set -euo pipefail
cd "$(dirname "$0")"
./build.sh
./build/test/benchmarks/nmpc_benchmark "$@"
./build/test/benchmarks/estimator_benchmark "$@"
./build/test/benchmarks/calibration_benchmark "$@"
