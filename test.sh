#!/usr/bin/env bash
# README command 2: installs what is missing, builds, runs the whole suite;
# then builds it again with Clang under AddressSanitizer and UBSan, with the
# log readers' fuzz targets, and runs it there too (short fuzz runs).
set -euo pipefail
cd "$(dirname "$0")"
./build.sh
(cd build && ctest -j "$(nproc)" --output-on-failure --timeout 600)
# Line tables only (-g1): the sanitizers' reports keep file and line, and
# the template-heavy build is a quarter faster than with full debug info.
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
  -DCMAKE_CXX_COMPILER=clang++ -DPROXIMA_SANITIZE=ON -DPROXIMA_FUZZ=ON \
  -DPROXIMA_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-sanitize -j "$(nproc)"
# The statistical and long studies (the tuner's oracle and family, the
# ceiling fit at every distance, the map in gusty air, the accelerometer's
# studies, the real logs end to end, the long run, the 200-flight Monte
# Carlo, the reduced sweep, the Force-NMPC at every distance, the CLI's
# tuning round trip) run in the normal build only: 10 to 50 times slower
# under the sanitizers, and their code paths are covered there by the
# smaller cases (NoiseTuning.*, MaskedMeasurement.*, CliULog.*,
# MonteCarlo.AFewFlightsOnTwoThreads, CliExperiment.*, Seeds/OneCentimetre.*,
# CliEstimate.EstimatorTuningFromTheConfigSection,
# Calibration.CeilingAlphaFromAThrustLog..., Calibration.PredictionErrorInCalmAir).
(cd build-sanitize && ctest -j "$(nproc)" --output-on-failure --timeout 900 \
  -E 'NoiseTuningOracle|TunerFamily|CeilingAlpha.RecoveredFromAForceNmpcHold|WindAsANuisance|AccelerometerEstimation|RealLogsRunEndToEnd|LongRun|MonteCarlo.TwoHundredFlights|ReducedSweepReproducesThePapersOutcome|ForceNmpcHoldsAtEveryPaperDistance|TunesTheNoiseModelAndWritesItForReuse')
