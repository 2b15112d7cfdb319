#!/usr/bin/env bash
# README command 1: installs what is missing, builds, flies the paper's
# ceiling hover with the PID baseline at 16 cm and 1 cm below the ceiling,
# estimates the external force on the 1 cm flight with the MHE, and writes
# logs, estimates and figures to out/.
set -euo pipefail
cd "$(dirname "$0")"
./build.sh
mkdir -p out
for run in 0.16:16 0.01:1; do
  d=${run%%:*} cm=${run##*:}
  ./build/apps/cli/proxima simulate --controller pid --ceiling-distance "$d" \
    --seed 1 -o "out/ceiling_pid_${cm}cm.csv"
  /usr/bin/python3 apps/plot/plot_flight.py "out/ceiling_pid_${cm}cm.csv" \
    -o "out/ceiling_pid_${cm}cm.png"
done
./build/apps/cli/proxima estimate out/ceiling_pid_1cm.csv -o out/estimate_pid_1cm.csv
/usr/bin/python3 apps/plot/plot_estimate.py out/estimate_pid_1cm.csv \
  --log out/ceiling_pid_1cm.csv -o out/estimate_pid_1cm.png
