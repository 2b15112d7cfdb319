#!/bin/sh
# Seeds the fuzz corpora: DATA_DIR CORPUS_DIR. The ULog seeds are the first
# 64 kB of each real file; the CSV seeds small valid and broken logs.
set -eu
data=$1
corpus=$2
mkdir -p "$corpus/ulog" "$corpus/csv"
for f in "$data"/px4_ulog/*.ulg; do
  head -c 65536 "$f" > "$corpus/ulog/$(basename "$f")"
done
printf 't,x,y,z,vx,vy,vz,roll,pitch,yaw,thrust\n0,0,0,1,0,0,0,0,0,0,13.7\n0.01,0,0,1,0,0,0,0,0,0,13.8\n' \
  > "$corpus/csv/valid.csv"
printf '# mass_kg: 1.4\nt,x,y,z,vx,vy,vz,roll,pitch,yaw,throttle,voltage\r\n0,0,0,1,0,0,0,0,0,0,0.5,\r\n' \
  > "$corpus/csv/throttle.csv"
printf 't,x,y\n0,1\n' > "$corpus/csv/ragged.csv"
