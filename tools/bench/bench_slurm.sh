#!/usr/bin/env bash
# tools/bench.sh slurm [N_JOBS] [JOBS_PER_TASK]: the Slurm backend's overhead. N_JOBS (200)
# trivial jobs (the fake worker of tests/scheduler answering at once) through a private
# single-node Slurm (tests/slurm/cluster.sh; needs root and slurm-wlm + munge, installed
# when missing), one job per array task, then JOBS_PER_TASK (10) per task; the same
# campaign on the local backend (one worker per core) beside them.
# jobs_per_s = jobs / wall time of `rubble run`; overhead_ms = (Slurm wall - local wall)
# / jobs, what the backend adds per job on this node (sbatch, Slurm's scheduling and task
# launch, the files, polling at 0.5 s); rubble CPU = the scheduler's own user + system
# time per job (writing jobs/manifests, sbatch, squeue, ingesting results).
set -euo pipefail
build=${1:?usage: bench_slurm.sh BUILD_DIR [N_JOBS] [JOBS_PER_TASK]}
n=${2:-200}
per=${3:-10}
root=$(cd "$(dirname "$0")/../.." && pwd)
. "$root/tools/setup.sh"
rubble_install_slurm
rubble=$(cd "$build" && pwd)/scheduler/rubble
fake=$(cd "$build" && pwd)/tests/scheduler/fake_worker
[ -x "$rubble" ] && [ -x "$fake" ] || { echo "bench_slurm: build $rubble and $fake first" >&2; exit 2; }
dir=$(mktemp -d "${TMPDIR:-/tmp}/rubble-bench-slurm.XXXXXX")
trap '"$root/tests/slurm/cluster.sh" down "$dir/cluster"; rm -rf "$dir"' EXIT
trap 'exit 143' TERM INT
"$root/tests/slurm/cluster.sh" up "$dir/cluster" || { echo "bench_slurm: no Slurm here (see above)" >&2; exit 77; }
export SLURM_CONF=$dir/cluster/slurm.conf FAKE_STEPS=0 NO_COLOR=1 RUBBLE_PROGRESS_EVERY=1000
stop=$(awk -v n="$n" 'BEGIN { printf "%.3f", 1 + (n - 1) * 0.001 }')
cat > "$dir/bench.json" <<JSON
{"name": "bench", "order": "nested",
 "base": {"body": {"packing": "rcp", "N": 300}, "encounter": {"v_inf": 1}},
 "axes": [{"field": "encounter.q", "range": {"start": 1, "stop": $stop, "step": 0.001}}]}
JSON
# one_run NAME rubble-run-options...: wall and CPU seconds ("WALL CPU") of a fresh campaign
one_run() {
  local d=$dir/$1; shift
  mkdir "$d"
  (cd "$d" && "$rubble" init ../bench.json --db b.db > /dev/null)
  local t=$d/time.txt
  /usr/bin/time -f "%e %U %S" -o "$t" "$rubble" run --db "$d/b.db" --worker "$fake" "$@" > /dev/null 2> "$d/err.txt" ||
    { cat "$d/err.txt" >&2; exit 1; }
  local done_n
  done_n=$(sqlite3 "$d/b.db" "select count(*) from jobs where state = 'done'")
  [ "$done_n" -eq "$n" ] || { echo "bench_slurm: $1: $done_n of $n done" >&2; exit 1; }
  awk '{ print $1, $2 + $3 }' "$t"
}
read -r lw lc <<< "$(one_run local --workers "$(nproc)")"
read -r sw sc <<< "$(one_run slurm1 --backend slurm --poll 0.5)"
read -r pw pc <<< "$(one_run slurmM --backend slurm --poll 0.5 --jobs-per-task "$per")"
awk -v n="$n" -v per="$per" -v cpus="$(nproc)" -v lw="$lw" -v lc="$lc" -v sw="$sw" -v sc="$sc" -v pw="$pw" -v pc="$pc" 'BEGIN {
  printf "%d trivial jobs, single-node Slurm with %d CPUs\n", n, cpus
  printf "%-26s %9s %9s %14s %16s\n", "backend", "wall s", "jobs/s", "overhead ms/job", "rubble CPU ms/job"
  printf "%-26s %9.2f %9.1f %14s %16.2f\n", "local (" cpus " workers)", lw, n / lw, "-", 1000 * lc / n
  printf "%-26s %9.2f %9.1f %14.1f %16.2f\n", "slurm, 1 job per task", sw, n / sw, 1000 * (sw - lw) / n, 1000 * sc / n
  printf "%-26s %9.2f %9.1f %14.1f %16.2f\n", "slurm, " per " jobs per task", pw, n / pw, 1000 * (pw - lw) / n, 1000 * pc / n
  printf "bench slurm jobs_per_s=%.2f overhead_ms=%.1f local_jobs_per_s=%.1f\n", n / sw, 1000 * (sw - lw) / n, n / lw }'
