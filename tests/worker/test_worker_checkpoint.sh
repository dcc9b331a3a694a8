#!/usr/bin/env bash
# Checkpoints and resume.
# - uninterrupted run: the reference; its progress lines come at least every 2 s of wall
#   time (the heartbeat);
# - kill -9 in the middle, start again on the same job: it resumes from the checkpoint
#   and the final state and result are bit-identical to the reference;
# - SIGTERM mid-job: a checkpoint is written and the worker exits 75; the rerun resumes
#   and ends bit-identical.
# (EOF on stdin and run.max_wall: test_worker_stop.sh.)
. "$(dirname "$0")/common.sh"
ck_job full > "$T/full.json"
"$W" run "$T/full.json" 2> "$T/err_full" | while IFS= read -r l; do printf '%s %s\n' "$(date +%s.%N)" "$l"; done > "$T/ts"
cut -d' ' -f2- "$T/ts" > "$T/out_full"
check "reference run gives a result" [ "$("$J" count "$T/out_full" result)" = 1 ]
gap=$(awk 'NR > 1 { g = $1 - p; if (g > m) m = g } { p = $1 } END { printf "%.2f", m }' "$T/ts")
check "heartbeat: largest gap between lines ${gap} s <= 2 s" awk -v g="$gap" 'BEGIN { exit !(g <= 2.0) }'
check "checkpoints removed after a finished job" [ ! -e "$T/runs/full/checkpoint.h5" ]

# kill -9 after the second checkpoint (so the state has moved on from the start)
ck_job killed > "$T/killed.json"
"$W" run "$T/killed.json" > "$T/out_k1" 2> "$T/err_k1" &
pid=$!
wait_for "$T/runs/killed/checkpoint.h5.prev" 20
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
check "killed mid-run: a checkpoint is on disk and no result yet" bash -c "[ -e '$T/runs/killed/checkpoint.h5' ] && ! grep -q result '$T/out_k1'"
"$W" run "$T/killed.json" > "$T/out_k2" 2> "$T/err_k2"
check "restart: exit 0" [ $? -eq 0 ]
check "restart: resumed from the checkpoint (stderr says so)" grep -q "resuming from" "$T/err_k2"
check "restart: result says resumed_from_step > 0" [ "$("$J" get "$T/out_k2" result settings.resumed_from_step)" -gt 0 ]
check "kill -9 + resume: result bit-identical to the uninterrupted run" same_result "$T/out_full" "$T/out_k2"
check "kill -9 + resume: final snapshot datasets identical" cmp -s <(final_dump "$T/runs/full") <(final_dump "$T/runs/killed")

# SIGTERM through the protocol
ck_job termed > "$T/termed.json"
mkfifo "$T/fifo"
"$W" < "$T/fifo" > "$T/out_t1" 2> "$T/err_t1" &
pid=$!
exec 3> "$T/fifo"
cat "$T/termed.json" >&3
wait_for "$T/runs/termed/checkpoint.h5" 20
kill -TERM $pid
wait $pid
rc=$?
exec 3>&-
check "SIGTERM: exit 75" [ $rc -eq 75 ]
check "SIGTERM: checkpoint written, stderr says so" bash -c "[ -e '$T/runs/termed/checkpoint.h5' ] && grep -q 'stopped by a signal; checkpointed' '$T/err_t1'"
"$W" run "$T/termed.json" > "$T/out_t2" 2> "$T/err_t2"
check "SIGTERM + resume: result bit-identical" same_result "$T/out_full" "$T/out_t2"

done_tests
