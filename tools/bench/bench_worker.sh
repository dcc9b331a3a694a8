#!/usr/bin/env bash
# tools/bench.sh worker: the worker's own overhead, not physics.
#  job_overhead_ms: one trivial-physics job end to end -- spawn rubble-worker, parse and
#    validate the job, pile-cache hit, a few steps, initial + final snapshots, series row,
#    result.json, result line, exit -- median of 11 runs (the first run, which builds and
#    caches the pile, is not counted).
#  snapshot_mb_per_s: snap_NNNN.h5 writing at N = 1e4 (particle payload MB / median s).
# usage: tools/bench/bench_worker.sh BUILD_DIR
set -euo pipefail
B=${1:?usage: bench_worker.sh BUILD_DIR}
W=$B/worker/rubble-worker
T=$(mktemp -d /tmp/rubble-bench-worker-XXXXXX)
trap 'rm -rf "$T"' EXIT
export RUBBLE_PACKINGS=$T/packings
job() { # 57 HCP particles, starting just outside periapse, ending at periapse: ~10 steps
  echo "{\"id\":\"bench$1\",\"encounter\":{\"q\":1.6,\"v_inf\":6,\"start_distance\":1.6000001},\"body\":{\"packing\":\"hcp\",\"particle_radius\":200,\"radius\":1000},\"run\":{\"end_after_periapse\":0},\"output\":{\"dir\":\"$T/runs\"}}"
}
job warm > "$T/warm.json"
"$W" run "$T/warm.json" > "$T/warm.out" 2>/dev/null
grep -q '"pile_cache":"miss"' "$T/warm.out"
times=() cpus=()
for i in $(seq 1 11); do
  job "$i" > "$T/j$i.json"
  t0=$(date +%s%N)
  c0=$(awk '{ print $14 + $15 + $16 + $17 }' /proc/$$/stat)  # children's user + system ticks
  "$W" run "$T/j$i.json" > "$T/o$i" 2>/dev/null
  t1=$(date +%s%N)
  c1=$(awk '{ print $14 + $15 + $16 + $17 }' /proc/$$/stat)
  cpus+=($(( (c1 - c0) * 1000 / $(getconf CLK_TCK) )))
  grep -q '"pile_cache":"hit"' "$T/o$i" || { echo "bench worker: run $i was not a cache hit" >&2; exit 1; }
  times+=($(( (t1 - t0) / 1000 )))
done
steps=$(grep -o '"steps":[0-9]*' "$T/o1" | cut -d: -f2)
med_us=$(printf '%s\n' "${times[@]}" | sort -n | sed -n 6p)
min_us=$(printf '%s\n' "${times[@]}" | sort -n | head -1)
job_ms=$(awk -v u="$med_us" 'BEGIN { printf "%.1f", u / 1000 }')
printf '%-44s %s\n' "trivial job end to end (median of 11), ms" "$job_ms"
printf '%-44s %s\n' "  fastest, ms" "$(awk -v u="$min_us" 'BEGIN { printf "%.1f", u / 1000 }')"
printf '%-44s %s\n' "  CPU (user + system, median), ms" "$(printf '%s\n' "${cpus[@]}" | sort -n | sed -n 6p)"
printf '%-44s %s\n' "  engine steps in the job" "$steps"
printf '%-44s %s\n' "  machine load average (1 min)" "$(cut -d' ' -f1 /proc/loadavg)"
snap=$("$B/worker/bench_worker_snapshot" "$T" 10000 15)
echo "$snap"
mbs=$(sed -n 's/.*mb_per_s=\([0-9.]*\).*/\1/p' <<< "$snap")
echo "bench worker job_overhead_ms=$job_ms snapshot_mb_per_s=$mbs"
