#!/usr/bin/env bash
# The Verlet skin (neighbor_skin) by measurement: SPHERIC Test 2 (dam-break-obstacle) at
# N fluid particles to T s, each skin with the global and the individual scheme, rounds
# interleaved (skin after skin, then again) so that the shared machine's drift does not
# hit one skin only. Appends the JSON records to bench/results/skin-<N>.jsonl after a
# machine line; quote the per-skin medians.
#   bash bench/skin.sh [N] [T] [ROUNDS] [SKINS...]     (defaults 30000 0.3 2 0 1 2 3)
set -euo pipefail
cd "$(dirname "$0")/.."
n="${1:-30000}"; t="${2:-0.3}"; rounds="${3:-2}"; shift $(( $# < 3 ? $# : 3 ))
skins=("$@"); [ ${#skins[@]} -gt 0 ] || skins=(0 1 2 3)
exe="${ITSPH_BENCH:-itsph-bench}"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-2}" OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
out="bench/results/skin-$n.jsonl"
cpu=$(grep -m1 "model name" /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
echo "{\"machine\": \"$(hostname)\", \"cpu\": \"$cpu\", \"cores\": $(nproc), \"threads\": $OMP_NUM_THREADS, \"load_avg\": \"$(cut -d' ' -f1-3 /proc/loadavg)\", \"date\": \"$(date -u +%FT%TZ)\", \"commit\": \"$(git describe --always --dirty)\"}" >> "$out"
for round in $(seq "$rounds"); do
  for skin in "${skins[@]}"; do
    for scheme in global individual; do
      "$exe" --scene dam-break-obstacle --particles "$n" --scheme "$scheme" --until "$t" --skin "$skin" --quiet | tail -n 1 >> "$out"
    done
  done
done
python3 - "$out" <<'PY'
import json, statistics, sys
lines = open(sys.argv[1]).read().splitlines()
start = max(k for k, l in enumerate(lines) if '"machine"' in l)  # this invocation's records
last = {}
for r in map(json.loads, lines[start + 1:]):
    last.setdefault((r["scheme"], r["neighbor_skin"]), []).append(r)
print("scheme skin runs median_wall_s median_cpu_s median_ns_per_particle_step list_builds steps bytes_per_fluid_particle")
for (scheme, skin), rs in sorted(last.items()):
    print(scheme, skin, len(rs), round(statistics.median(r["wall_s"] for r in rs), 2),
          round(statistics.median(r["cpu_s"] for r in rs), 2),
          round(statistics.median(r["ns_per_particle_step"] for r in rs)), rs[-1]["list_builds"], rs[-1]["steps"],
          round(rs[-1]["neighbor_bytes_per_fluid_particle"]))
PY
