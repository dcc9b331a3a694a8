#!/usr/bin/env bash
# Issue 14 test: --jobs-per-task 3 packs a 6-job campaign into 2 array tasks, each running
# its 3 jobs one after another; --sbatch-arg reaches sbatch (--hold: the tasks wait, shown
# as queued by `rubble status`, until released); a rerun collects them without
# resubmitting, even when the database lost the submission (a scheduler killed between
# sbatch and its commit: the jobs pending again), by the manifest that squeue's comment
# names. Bad options are refused with the reason, and a failed sbatch (no such
# partition) leaves every job pending.
. "$(dirname "$0")/lib.sh"
export FAKE_STEPS=2 FAKE_STEP_MS=20 FAKE_LOG=$T/computed.log
spec pk "1.2, 1.6" "1, 3, 5" > pk.json
"$RUBBLE" init pk.json --db p.db > /dev/null
bad() { # bad DESCRIPTION WANT_EXIT PATTERN options...
  local d=$1 want=$2 pat=$3; shift 3
  "$RUBBLE" run --db p.db --worker "$FAKE_WORKER" "$@" > bad.out 2> bad.err; local rc=$?
  if [ "$rc" = "$want" ] && grep -q -- "$pat" bad.err; then ok "$d"; else not_ok "$d: exit $rc, $(cat bad.err)"; fi
}
bad "--jobs-per-task 0 refused" 2 "jobs-per-task 0: expected an integer >= 1" --backend slurm --jobs-per-task 0
bad "--time 1h refused" 2 "time 1h: expected a Slurm time limit" --backend slurm --time 1h
bad "Slurm options need the backend" 2 "need --backend slurm" --partition debug
bad "unknown backend" 2 "backend pbs: expected local or slurm" --backend pbs
bad "sbatch's error reported (no such partition)" 1 "sbatch failed.*[Pp]artition" --backend slurm --partition nosuch
eq "after the failed sbatch every job is pending, none attempted" "$(q1 p.db "select count(*) from jobs where state = 'pending' and attempts = 0")" 6
slurm_bg p.db --worker "$FAKE_WORKER" --jobs-per-task 3 --array-limit 1 --sbatch-arg=--hold > run1.out 2> run1.err
held6() { [ "$(q1 p.db "select count(*) from jobs where state = 'running' and worker_start = 'queued'")" = 6 ]; }
check "submitted, held" until_ok held6
check "status: 6 queued under slurm" sh -c "'$RUBBLE' status --db p.db | grep -q 'slurm .*6 queued'"
kill -INT "$pid"; wait "$pid"
eq "two array tasks of three jobs" "$(q1 p.db "select group_concat(n) from (select count(*) as n from jobs group by worker)")" "3,3"
eq "the manifest says 3 jobs per task" "$(sqlite3 :memory: "select json_extract(readfile('slurm/sub-000001.json'), '$.jobs_per_task')")" 3
array=$(q1 p.db "select substr(worker, 7, instr(worker, '_') - 7) from jobs limit 1")
check "the array limit reached sbatch" sh -c "scontrol show job $array | grep -q 'ArrayTaskThrottle=1'"
q1 p.db "update jobs set state = 'pending', worker = NULL, worker_start = NULL" # the lost commit
check "release the held tasks" scontrol release "$array"
check "rerun collects them" slurm_run p.db --worker "$FAKE_WORKER" --jobs-per-task 3 2> run2.err
eq "jobs found in their tasks by the manifest" "$(grep -c 'found in Slurm task' run2.err)" 6
eq "all done" "$(q1 p.db "select count(*) from jobs where state = 'done'")" 6
eq "one submission" "$(ls slurm/sub-*.json | wc -l)" 1
eq "two tasks ran (their stderr files)" "$(ls slurm/logs/*.err | wc -l)" 2
eq "each job computed once" "$(sort computed.log | uniq | wc -l) $(wc -l < computed.log)" "6 6"
finish
