#!/usr/bin/env bash
# Builds (installing what is missing) and runs the benchmarks: per-step
# times of the NMPC real-time iteration and of the estimators (median and
# spread over repetitions; p99 and max over a simulated flight), a joint
# calibration fit of three 2-minute logs, and tuning the noise model of a
# 10-minute log.
set -euo pipefail
cd "$(dirname "$0")"
./build.sh
./build/test/benchmarks/nmpc_benchmark "$@"
./build/test/benchmarks/estimator_benchmark "$@"
./build/test/benchmarks/calibration_benchmark "$@"
./build/test/benchmarks/tuning_benchmark "$@"
