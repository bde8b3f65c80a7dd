#!/usr/bin/env bash
# Table I of the paper, as itsph measures it: ~30K particles to 2 s and ~150K to 0.5 s,
# 2 threads. Writes bench/results/table1-<N>.txt (JSON lines and the table).
set -euo pipefail
cd "$(dirname "$0")/.."
exe="${ITSPH_BENCH:-itsph-bench}"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-2}"
cpu=$(grep -m1 "model name" /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
for spec in "30000 2.0" "150000 0.5"; do
  set -- $spec
  out="bench/results/table1-$1.txt"
  echo "# machine: $(hostname), $cpu, $(nproc) cores; $(date -u +%FT%TZ); commit $(git rev-parse --short HEAD)" > "$out"
  echo "# itsph-bench --table1 --particles $1 --until $2 (OMP_NUM_THREADS=$OMP_NUM_THREADS)" >> "$out"
  "$exe" --table1 --particles "$1" --until "$2" --quiet >> "$out"
  tail -n 7 "$out"
done
