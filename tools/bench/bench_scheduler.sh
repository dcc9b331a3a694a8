#!/usr/bin/env bash
# tools/bench.sh scheduler [N_JOBS]: scheduler overhead. N_JOBS (10,000) trivial jobs
# (the fake worker of tests/scheduler in trivial mode: it answers each job at once with
# a full result line, 2 fragments) dispatched to 2 workers and recorded in SQLite, with
# one durable (synchronous = FULL) commit per finished job.
# jobs_per_s = jobs / wall time of `rubble run`; latency_ms = median over jobs of the
# time from dispatch to the recorded result (jobs.run_s), i.e. pipe round trip + parse.
# Then large grids (issue 16; BENCH_GRID="100000 1000000", the point counts): the wall
# time of `rubble init` (enumerate, hash, insert), the database size after it, and the
# median of 3 wall times of `rubble query --where q=1.5 --where v_inf=3` (one row) and
# of `rubble status`.
set -euo pipefail
build=${1:?usage: bench_scheduler.sh BUILD_DIR [N_JOBS]}
n=${2:-10000}
rubble=$build/scheduler/rubble
fake=$build/tests/scheduler/fake_worker
[ -x "$rubble" ] && [ -x "$fake" ] || { echo "bench_scheduler: build $rubble and $fake first" >&2; exit 2; }
dir=$(mktemp -d "${TMPDIR:-/tmp}/rubble-bench.XXXXXX")
trap 'rm -rf "$dir"' EXIT
stop=$(awk -v n="$n" 'BEGIN { printf "%.3f", 1.1 + (n - 1) * 0.001 }')
cat > "$dir/bench.json" <<JSON
{"name": "bench", "order": "nested",
 "base": {"body": {"packing": "rcp", "N": 300}, "encounter": {"v_inf": 1}},
 "axes": [{"field": "encounter.q", "range": {"start": 1.1, "stop": $stop, "step": 0.001}}]}
JSON
t0=$(date +%s.%N)
"$rubble" init "$dir/bench.json" --db "$dir/b.db" > /dev/null
t1=$(date +%s.%N)
FAKE_STEPS=0 NO_COLOR=1 RUBBLE_PROGRESS_EVERY=1000 \
  "$rubble" run --db "$dir/b.db" --workers 2 --worker "$fake" --json > "$dir/summary.json" 2> /dev/null
done_n=$(sqlite3 "$dir/b.db" "select count(*) from jobs where state = 'done'")
wall=$(sed -n 's/.*"wall_s":\([0-9.]*\).*/\1/p' "$dir/summary.json")
lat=$(sqlite3 "$dir/b.db" "select run_s from jobs where state = 'done' order by run_s limit 1 offset (select count(*) / 2 from jobs where state = 'done')")
p90=$(sqlite3 "$dir/b.db" "select run_s from jobs where state = 'done' order by run_s limit 1 offset (select count(*) * 9 / 10 from jobs where state = 'done')")
# large grids: q (1000 values) x v_inf (P / 1000 values in (0, 100] km/s)
median3() { # median3 COMMAND...: median wall seconds of three runs
  local a=() m0 m1
  for _ in 1 2 3; do
    m0=$(date +%s.%N); "$@" > /dev/null; m1=$(date +%s.%N)
    a+=("$(awk -v a="$m0" -v b="$m1" 'BEGIN { print b - a }')")
  done
  printf '%s\n' "${a[@]}" | sort -g | sed -n 2p
}
grid_rows="" grid_keys=""
for p in ${BENCH_GRID:-100000 1000000}; do
  vs=$(awk -v p="$p" 'BEGIN { print 100000 / p }') # v_inf step: P / 1000 values up to 100 km/s
  cat > "$dir/grid.json" <<JSON
{"name": "grid", "order": "nested",
 "base": {"body": {"packing": "rcp", "N": 300, "period": 4.3}, "material": {"mu_s": 0.2}},
 "axes": [{"field": "encounter.q", "range": {"start": 1.1, "stop": 2.099, "step": 0.001}},
          {"field": "encounter.v_inf", "range": {"start": $vs, "stop": 100, "step": $vs}, "unit": "km/s"}]}
JSON
  rm -f "$dir"/g.db*
  g0=$(date +%s.%N)
  "$rubble" init "$dir/grid.json" --db "$dir/g.db" > /dev/null
  g1=$(date +%s.%N)
  gi=$(awk -v a="$g0" -v b="$g1" 'BEGIN { printf "%.2f", b - a }')
  mb=$(du -cm "$dir"/g.db* | tail -1 | cut -f1)
  rows=$("$rubble" query --db "$dir/g.db" --where q=1.5 --where v_inf=3 --format csv | tail -n +2 | wc -l)
  [ "$rows" -eq 1 ] || { echo "bench_scheduler: the query found $rows rows, not 1" >&2; exit 1; }
  tq=$(median3 "$rubble" query --db "$dir/g.db" --where q=1.5 --where v_inf=3 --format csv)
  ts=$(median3 "$rubble" status --db "$dir/g.db")
  tag=$(awk -v p="$p" 'BEGIN { e = int(log(p) / log(10) + 0.5); printf (p == 10 ^ e ? "1e%d" : "%d"), (p == 10 ^ e ? e : p) }')
  grid_rows="$grid_rows$(printf '%-9s %10s %8s MB %12.0f %12.0f' "$tag" "$gi s" "$mb" "$(awk -v x="$tq" 'BEGIN { print x * 1000 }')" "$(awk -v x="$ts" 'BEGIN { print x * 1000 }')")
"
  grid_keys="$grid_keys init_${tag}_s=$gi db_${tag}_mb=$mb query_${tag}_ms=$(awk -v x="$tq" 'BEGIN { printf "%.0f", x * 1000 }')"
  rm -f "$dir"/g.db*
done
printf '%-9s %10s %11s %12s %12s\n' points init database "query ms" "status ms"
printf '%s' "$grid_rows"
awk -v n="$n" -v d="$done_n" -v ti="$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')" -v w="$wall" -v l="$lat" -v p="$p90" -v gk="$grid_keys" 'BEGIN {
  printf "jobs            %d (done %d)\n", n, d
  printf "init            %.2f s (%.0f jobs/s enumerated and inserted)\n", ti, n / ti
  printf "run, 2 workers  %.2f s\n", w
  printf "latency median  %.3f ms, p90 %.3f ms (dispatch to recorded result)\n", l * 1000, p * 1000
  printf "bench scheduler jobs_per_s=%.0f latency_ms=%.3f%s\n", d / w, l * 1000, gk }'
[ "$done_n" -eq "$n" ]
