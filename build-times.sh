#!/usr/bin/env bash
# Measures the build from a clean clone of HEAD, as docs/building.md reports
# it: the `proxima` target alone (what ./run.sh builds), then everything
# else of the normal build (tests and benchmarks), with `-j $(nproc)`. Prints
# each phase's wall time, the CPU-seconds of all compile and link steps
# (from .ninja_log: each step's elapsed time, so a quiet machine is needed
# for a fair figure) and the slowest units.
#   ./build-times.sh [COUNT]   COUNT slowest units (10)
set -euo pipefail
cd "$(dirname "$0")"
./install-deps.sh
count=${1:-10}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
git clone -q . "$work/src"
cmake -S "$work/src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
phase() {
  local start=$SECONDS
  cmake --build "$work/build" -j "$(nproc)" "$@" >/dev/null
  echo $((SECONDS - start))
}
cli=$(phase --target proxima)
rest=$(phase)
python3 - "$work/build/.ninja_log" "$count" "$cli" "$rest" "$(nproc)" <<'EOF'
import sys
log, count, cli, rest, cores = sys.argv[1], int(sys.argv[2]), *map(float, sys.argv[3:5]), sys.argv[5]
steps = {}
for line in open(log):
    if line.startswith('#'):
        continue
    start, end, _, output, _ = line.rstrip('\n').split('\t')
    steps[output] = (int(end) - int(start)) / 1000
print(f"{cores} cores: proxima target {cli:.0f} s wall, the rest {rest:.0f} s, "
      f"{cli + rest:.0f} s in all; {sum(steps.values()):.0f} CPU-seconds over {len(steps)} steps")
for output, seconds in sorted(steps.items(), key=lambda kv: -kv[1])[:count]:
    print(f"{seconds:7.1f} s  {output}")
EOF
