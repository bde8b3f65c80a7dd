#!/usr/bin/env bash
# Engine-foundation benchmark: the global scheme on the dam break at ~30K and ~100K
# fluid particles, three runs each (quote the median), 2 threads. Appends the JSON
# records to bench/results/foundation.jsonl with a machine line first.
#   bash bench/foundation.sh            (itsph-bench from the active environment)
set -euo pipefail
cd "$(dirname "$0")/.."
out=bench/results/foundation.jsonl
exe="${ITSPH_BENCH:-itsph-bench}"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-2}"
cpu=$(grep -m1 "model name" /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
echo "{\"machine\": \"$(hostname)\", \"cpu\": \"$cpu\", \"cores\": $(nproc), \"date\": \"$(date -u +%FT%TZ)\", \"commit\": \"$(git rev-parse --short HEAD)\"}" >> "$out"
for run in 1 2 3; do
  "$exe" --scene dam-break --particles 30000 --scheme global --until 0.05 --quiet | tail -n 1 >> "$out"
  "$exe" --scene dam-break --particles 100000 --scheme global --until 0.02 --quiet | tail -n 1 >> "$out"
done
tail -n 7 "$out"
