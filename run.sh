#!/usr/bin/env bash
# README command 1: installs what is missing, builds, and runs the paper's
# Section VI experiment: PID, nominal NMPC and Force-NMPC held 16, 11, 6 and
# 1 cm below a ceiling, then 5 and 3 mm, with the proximity-aware Force-NMPC
# beside them, over 5 seeds, with tables, logs and figures in
# out/ceiling-experiment/. Then estimates the external force offline on the
# PID flight at 1 cm and draws it (out/estimate_pid_1cm.png).
set -euo pipefail
cd "$(dirname "$0")"
./build.sh
mkdir -p out
./build/apps/cli/proxima experiment ceiling -o out/ceiling-experiment "$@"
log=out/ceiling-experiment/logs/baseline_pid_01cm_seed1.csv
./build/apps/cli/proxima estimate "$log" -o out/estimate_pid_1cm.csv
/usr/bin/python3 apps/plot/plot_estimate.py out/estimate_pid_1cm.csv \
  --log "$log" -o out/estimate_pid_1cm.png
