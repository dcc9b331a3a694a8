#!/usr/bin/env bash
# Issue 14 test: a 2 x 3 campaign through the Slurm backend gives the same results as the
# local backend, bit for bit (final_state_hash, with the real rubble-worker on a tiny HCP
# pile; the whole result line with the fake one). Each job is one array task, attempted
# once; the task never opens the database (it is not in the task's environment, and the
# results/ files are consumed by the scheduler); status counts the jobs under slurm.
. "$(dirname "$0")/lib.sh"
export FAKE_STEPS=3 FAKE_STEP_MS=20
if real_worker_ok; then W=$REAL_WORKER; echo "# real worker: $W"
  cols="job_id, final_state_hash, steps, t_end_s, m_lr_over_m0, eps_lr, p_lr_h, n_fragments, outcome_class"
else W=$FAKE_WORKER; echo "# fake worker"; cols="job_id, raw"; fi
END_H=0.2 spec id6 "1.2, 1.6" "1, 3, 5" > id6.json
mkdir local slurm
(cd local && "$RUBBLE" init ../id6.json --db l.db > /dev/null && "$RUBBLE" run --db l.db --workers 2 --worker "$W" > /dev/null 2>&1)
eq "local campaign done" "$(q1 local/l.db "select count(*) from jobs where state = 'done'")" 6
cd slurm
"$RUBBLE" init ../id6.json --db s.db > /dev/null
check "rubble run --backend slurm" slurm_run s.db --worker "$W" --time 00:05:00 --cpus-per-task 1
eq "slurm campaign done" "$(q1 s.db "select count(*) from jobs where state = 'done'")" 6
eq "one attempt each" "$(q1 s.db "select sum(attempts) from jobs")" 6
eq "six array tasks, one per job" "$(q1 s.db "select count(distinct worker) from jobs where worker like 'slurm:%'")" 6
eq "one submission (manifest)" "$(ls slurm/sub-*.json | wc -l)" 1
eq "a job file per job" "$(ls jobs/*.json | wc -l)" 6
eq "results/ consumed after ingestion" "$(ls results | wc -l)" 0
check "status shows the jobs done under slurm" sh -c "'$RUBBLE' status --db s.db | grep -q 'slurm .*6 done'"
eq "status --json: slurm done" "$("$RUBBLE" status --db s.db --json | tr -d ' \t\n' | grep -o '"slurm":{"done":6')" '"slurm":{"done":6'
cd ..
q1 local/l.db "select $cols from results order by job_id" > l.txt
q1 slurm/s.db "select $cols from results order by job_id" > s.txt
check "results identical to the local backend's" cmp -s l.txt s.txt
eq "result rows" "$(wc -l < s.txt)" 6
q1 local/l.db "select job_id, idx, mass_kg, n from fragments order by 1, 2" > lf.txt
q1 slurm/s.db "select job_id, idx, mass_kg, n from fragments order by 1, 2" > sf.txt
check "fragments identical" cmp -s lf.txt sf.txt
# a second run has nothing to do: done jobs are never resubmitted
check "rerun with nothing pending" slurm_run slurm/s.db --worker "$W"
eq "still one submission" "$(ls slurm/slurm/sub-*.json | wc -l)" 1
finish
