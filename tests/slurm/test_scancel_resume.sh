#!/usr/bin/env bash
# Issue 14 test: Ctrl-C of the scheduler leaves the Slurm task running and a rerun picks
# it up without resubmitting it; scancel of the running task (SIGTERM: the worker
# checkpoints) gets the job requeued, without a failure, and the next run resubmits it;
# it resumes from its checkpoint and ends bit-identical (final_state_hash) to an
# uninterrupted run on the local backend.
. "$(dirname "$0")/lib.sh"
real_worker_ok || { echo "skipped: needs the real rubble-worker (its checkpoints)"; exit 77; }
W=$REAL_WORKER
# full SSDEM all the way, no skips, long enough (~8 s) to be caught mid-run
END_H=100 spec sc "1.2" "1" | sed 's/"run": {/"numerics": {"approach_f": 0, "departure_f": 0, "gravity_every": 1}, "run": {"end": "fixed", /' > sc.json
mkdir ref s
(cd ref && "$RUBBLE" init ../sc.json --db r.db > /dev/null && "$RUBBLE" run --db r.db --workers 1 --worker "$W" > /dev/null 2>&1)
eq "reference done" "$(q1 ref/r.db "select count(*) from jobs where state = 'done'")" 1
cd s
"$RUBBLE" init ../sc.json --db s.db > /dev/null
id=$(q1 s.db "select id from jobs")
slurm_bg s.db --worker "$W" > run1.out 2> run1.err
check "a checkpoint written on the node" until_ok test -f "runs/$id/checkpoint.h5"
kill -INT "$pid"; wait "$pid"; rc=$?
eq "Ctrl-C: rubble run exits 130" "$rc" 130
task=$(q1 s.db "select substr(worker, 7) from jobs")
check "the Slurm task keeps running after Ctrl-C" sh -c "squeue -h -r -o %i -t RUNNING | grep -qx '$task'"
check "status: running under slurm" sh -c "'$RUBBLE' status --db s.db | grep -q 'slurm .*1 running'"
# a rerun finds the task, submits nothing
slurm_bg s.db --worker "$W" > run2.out 2> run2.err
sleep 2; kill -INT "$pid"; wait "$pid"
eq "rerun while it runs: still one submission" "$(ls slurm/sub-*.json | wc -l)" 1
eq "still running under its task" "$(q1 s.db "select state || ' ' || worker from jobs")" "running slurm:$task"
scancel "$task"
check "scancel: the task leaves the queue" until_ok sh -c "[ -z \"\$(squeue -h -r -o %i | grep -x '$task')\" ]"
check "the task published the job as interrupted" grep -q '"type":"interrupted"' "results/$id.json"
check "rerun to the end" slurm_run s.db --worker "$W"
eq "done" "$(q1 s.db "select state from jobs")" done
eq "resubmitted once (two submissions)" "$(ls slurm/sub-*.json | wc -l)" 2
eq "two attempts, no failure" "$(q1 s.db "select attempts || ' ' || failures from jobs")" "2 0"
eq "the interruption is an event" "$(q1 s.db "select count(*) from events where kind = 'interrupted' and message like 'Slurm task $task:%'")" 1
check "resumed from its checkpoint" [ "$(q1 s.db "select json_extract(settings, '$.resumed_from_step') > 0 from results")" = 1 ]
cd ..
cols="final_state_hash, steps, t_end_s, m_lr_over_m0, eps_lr, p_lr_h, n_fragments, outcome_class"
eq "bit-identical to the uninterrupted run" "$(q1 s/s.db "select $cols from results")" "$(q1 ref/r.db "select $cols from results")"
finish
