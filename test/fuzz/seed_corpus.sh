#!/bin/sh
# Seeds the fuzz corpora: DATA_DIR CORPUS_DIR. The ULog seeds are the first
# 64 kB of each real file; the CSV seeds small valid and broken logs; the
# config seeds a vehicle file, an estimator config and command configs; the
# CLI seeds command lines (one argument per line).
set -eu
data=$1
corpus=$2
mkdir -p "$corpus/ulog" "$corpus/csv" "$corpus/config" "$corpus/cli"
for f in "$data"/px4_ulog/*.ulg; do
  head -c 65536 "$f" > "$corpus/ulog/$(basename "$f")"
done
printf 't,x,y,z,vx,vy,vz,roll,pitch,yaw,thrust\n0,0,0,1,0,0,0,0,0,0,13.7\n0.01,0,0,1,0,0,0,0,0,0,13.8\n' \
  > "$corpus/csv/valid.csv"
printf '# mass_kg: 1.4\nt,x,y,z,vx,vy,vz,roll,pitch,yaw,throttle,voltage\r\n0,0,0,1,0,0,0,0,0,0,0.5,\r\n' \
  > "$corpus/csv/throttle.csv"
printf 't,x,y\n0,1\n' > "$corpus/csv/ragged.csv"
printf 'mass: 1.4\narm_length: 0.225\ninertia: [0.0157, 0.0157, 0.028]\nthrottle_max_thrust: 32\nthrottle_curve: 0.38\n' \
  > "$corpus/config/vehicle.yaml"
printf 'tune: none\nestimator:\n  force_model: random-walk\n  accelerometer: true\n  window: 40\n  measurement_weight: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n  max_gap: 0.25\n  loss: huber\n' \
  > "$corpus/config/estimator.yaml"
printf 'ceiling-distance: 0.11\nduration: 9\nalpha: 1.6\ncontroller: force-nmpc\nforce-step: [0.1, 0, -1]\n' \
  > "$corpus/config/simulate.yaml"
printf 'distances: [0.16, 0.01]\ncontrollers: pid,nmpc\nseeds: 2\nno-figures: true\n' \
  > "$corpus/config/experiment.yaml"
printf 'simulate\n-d\n0.06\n--controller\nforce-nmpc\n--mocap-drop\n0.05\n-o\nx.csv\n' \
  > "$corpus/cli/simulate"
printf 'estimate\nlog.csv\n-o\nout.csv\n--mass\n1.4\n--rate\n0\n--accelerometer\non\n--max-position\n100\n' \
  > "$corpus/cli/estimate"
printf 'calibrate\na.csv\nb.csv\n--fit\nmax_thrust,thrust_curve\n--prior\nmass=1.4,0.1\n-o\nv.yaml\n' \
  > "$corpus/cli/calibrate"
printf 'experiment\nceiling\n-o\nout\n--distances\n0.16,0.01\n--sensitivity\nall\n' \
  > "$corpus/cli/experiment"
