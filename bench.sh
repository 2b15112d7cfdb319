#!/usr/bin/env bash
# Builds (installing what is missing) and runs the benchmarks: per-step
# times of the NMPC real-time iteration and of the estimators (median and
# spread over repetitions; p99 and max over a simulated flight), a joint
# calibration fit of three 2-minute logs, tuning the noise model of a
# 10-minute log, the MHE over a 1-hour log (memory and step time), and the
# front ends over many logs (batch on 1 and 2 workers, two Python threads,
# the Python call's overhead: test/benchmarks/python_benchmark.py), then
# one table of the Google Benchmark figures (median and p99 per call, the
# core count, the commit: test/benchmarks/bench_table.py).
# `./bench.sh --fuzz` instead runs every fuzz target for five minutes in the
# sanitizer build (after ./test.sh has built it); `./bench.sh --monte-carlo`
# flies the Monte Carlo of docs/reliability.md (100 draws on seeds 11 to 13,
# the NMPCs with the delay compensation and a 5 mm clearance) and prints
# each seed's outcomes per controller.
set -euo pipefail
cd "$(dirname "$0")"
if [ "${1:-}" = "--monte-carlo" ]; then
  ./build.sh
  out=$(mktemp -d)
  for seed in 11 12 13; do
    ./build/apps/cli/proxima experiment monte-carlo --draws 100 --seed "$seed" \
      --controllers pid,force-nmpc,force-nmpc-proximity --delay-compensation \
      --nmpc-clearance 0.005 --no-figures -o "$out/seed-$seed" >/dev/null
    sed -n '1,7p' "$out/seed-$seed/summary.md"
  done
  echo "tables and flights: $out"
  exit 0
fi
if [ "${1:-}" = "--fuzz" ]; then
  corpus=$(mktemp -d)
  sh test/fuzz/seed_corpus.sh test/data "$corpus"
  for target in ulog csv config cli; do
    build-sanitize/test/fuzz/${target}_fuzzer -max_total_time=300 -max_len=65536 \
      -rss_limit_mb=2048 -print_final_stats=1 "$corpus/$target" 2>&1 | tail -12
  done
  exit 0
fi
./build.sh --all
reports=build/benchmark-reports
mkdir -p "$reports"
for bench in nmpc estimator calibration tuning; do
  ./build/test/benchmarks/${bench}_benchmark --benchmark_out="$reports/$bench.json" \
    --benchmark_out_format=json "$@"
done
PROXIMA_LONG_RUN_MINUTES=60 ./build/test/long_run_test
PYTHONPATH=build/python /usr/bin/python3 test/benchmarks/python_benchmark.py \
  --cli build/apps/cli/proxima --repeats 2
# Every figure above in one table, with the core count and the commit.
python3 test/benchmarks/bench_table.py "$reports"/*.json
