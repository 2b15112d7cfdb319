#!/usr/bin/env bash
# README command 1: installs what is missing, builds, and flies the paper's
# ceiling experiment at 1 cm below the ceiling with the PID baseline, the
# nominal NMPC and the Force-NMPC (plus PID at 16 cm), then estimates the
# external force on the PID flight offline. Logs, estimates and figures go
# to out/.
set -euo pipefail
cd "$(dirname "$0")"
./build.sh
mkdir -p out
fly() {  # controller, distance [m], name
  ./build/apps/cli/proxima simulate --controller "$1" --ceiling-distance "$2" \
    --switch-time 1 --seed 1 -o "out/$3.csv"
  /usr/bin/python3 apps/plot/plot_flight.py "out/$3.csv" -o "out/$3.png"
}
fly pid 0.16 ceiling_pid_16cm
fly pid 0.01 ceiling_pid_1cm
fly nmpc 0.01 ceiling_nmpc_1cm
fly force-nmpc 0.01 ceiling_force_nmpc_1cm
./build/apps/cli/proxima estimate out/ceiling_pid_1cm.csv -o out/estimate_pid_1cm.csv
/usr/bin/python3 apps/plot/plot_estimate.py out/estimate_pid_1cm.csv \
  --log out/ceiling_pid_1cm.csv -o out/estimate_pid_1cm.png
