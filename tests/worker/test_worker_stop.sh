#!/usr/bin/env bash
# The other ways a job stops early.
# - EOF on stdin mid-job (the scheduler went away): checkpoint, exit 75; the rerun resumes
#   and ends bit-identical to an uninterrupted run;
# - run.max_wall: each attempt stops after max_wall with an error line of kind timeout
#   (checkpointed, exit 75 by hand); sending the job again resumes; bit-identical at the end.
. "$(dirname "$0")/common.sh"
ck_job full > "$T/full.json"
"$W" run "$T/full.json" > "$T/out_full" 2> /dev/null
check "reference run gives a result" [ "$("$J" count "$T/out_full" result)" = 1 ]

# EOF on stdin mid-job
ck_job eof > "$T/eof.json"
mkfifo "$T/fifo"
"$W" < "$T/fifo" > "$T/out_e1" 2> "$T/err_e1" &
pid=$!
exec 3> "$T/fifo"
cat "$T/eof.json" >&3
wait_for "$T/runs/eof/checkpoint.h5" 20
exec 3>&-
wait $pid
rc=$?
check "EOF mid-job: exit 75 with a checkpoint" bash -c "[ $rc -eq 75 ] && [ -e '$T/runs/eof/checkpoint.h5' ] && grep -q 'EOF on stdin; checkpointed' '$T/err_e1'"
"$W" run "$T/eof.json" > "$T/out_e2" 2> "$T/err_e2"
check "EOF + resume: result bit-identical" same_result "$T/out_full" "$T/out_e2"

# max_wall far below the job's run time on any machine (the job takes 0.2-2 s): every
# attempt still advances at least one sync interval, so the loop below ends.
ck_job wall | sed 's/"checkpoint_every":0.1/"checkpoint_every":0.1,"max_wall":0.02/' > "$T/wall.json"
"$W" run "$T/wall.json" > "$T/out_w" 2> /dev/null
rc=$?
check "max_wall: exit 75 and an error line of kind timeout" bash -c "[ $rc -eq 75 ] && grep -q '\"kind\":\"timeout\"' '$T/out_w'"
for i in $(seq 1 300); do
  "$W" run "$T/wall.json" > "$T/out_w" 2> /dev/null && break
done
check "max_wall: resumed attempts finish ($i more)" [ "$("$J" count "$T/out_w" result)" = 1 ]
check "max_wall: result bit-identical after the attempts" same_result "$T/out_full" "$T/out_w"
done_tests
