#!/usr/bin/env bash
# Issue 14 test: failing jobs through Slurm (the fake worker: abort in jobs with q = 1.6,
# silence in jobs with q = 2.0, whose tasks this test kills with SIGKILL, so they leave
# the queue without publishing anything). Each is retried up to the campaign's `retries`
# (1: two attempts, two submissions of it), then failed with the reason: the crash's
# signal and stderr line, or the vanished task with its stderr file's last line; the
# healthy job is done, and `rubble status` lists the failures. --retries and --heartbeat
# apply as in the local backend.
. "$(dirname "$0")/lib.sh"
export FAKE_STEPS=3 FAKE_STEP_MS=50 FAKE_CRASH_Q=1.6 FAKE_HANG_Q=2.0
spec fr "1.2, 1.6, 2.0" "1" '"retries": 1' > fr.json
"$RUBBLE" init fr.json --db f.db > /dev/null
hid=$(q1 f.db "select id from jobs where json_extract(params, '$.encounter.q') = 2.0")
slurm_bg f.db --worker "$FAKE_WORKER" > run.out 2> run.err
kills=0 last=
for _ in $(seq 900); do # at most 90 s
  kill -0 "$pid" 2> /dev/null || break
  task=$(q1 f.db "select substr(worker, 7) from jobs where id = '$hid' and state = 'running' and worker_start = 'running'")
  if [ -n "$task" ] && [ "$task" != "$last" ]; then
    sleep 0.5 # the hanging worker has started (its task is running)
    scancel --signal=KILL --full "$task" && kills=$((kills + 1))
    last=$task
  fi
  sleep 0.1
done
wait "$pid"; rc=$?
eq "rubble run finishes normally" "$rc" 0
eq "tasks of the hanging job killed" "$kills" 2
eq "healthy job done" "$(q1 f.db "select state || ' ' || attempts from outcomes where q = 1.2")" "done 1"
eq "crashing job: failed after two attempts" "$(q1 f.db "select state || ' ' || attempts || ' ' || failures from outcomes where q = 1.6")" "failed 2 2"
eq "killed job: failed after two attempts" "$(q1 f.db "select state || ' ' || attempts || ' ' || failures from outcomes where q = 2.0")" "failed 2 2"
eq "crash reason: the signal and the worker's stderr" "$(q1 f.db "select count(*) from outcomes where q = 1.6 and last_error like 'Slurm task %worker error (crash)%signal 6%injected crash%'")" 1
eq "vanished task's reason" "$(q1 f.db "select count(*) from outcomes where q = 2.0 and last_error like 'Slurm task %left the queue without a result%'")" 1
eq "one failure event per attempt" "$(q1 f.db "select count(*) from events where kind = 'failure'")" 4
n=0; for f in slurm/sub-*.json; do n=$((n + $(sqlite3 :memory: "select json_array_length(readfile('$f'), '$.jobs')"))); done
eq "jobs submitted: three, then the two retries" "$n" 5
check "status lists the failed jobs" sh -c "'$RUBBLE' status --db f.db | grep -q 'injected crash'"
check "status: slurm 2 failed" sh -c "'$RUBBLE' status --db f.db | grep -q 'slurm .*2 failed'"
# --retries overrides the campaign's: a fresh start of the same campaign, no retry
spec fr2 "1.6" "1" '"retries": 3' > fr2.json
"$RUBBLE" init fr2.json --db g.db > /dev/null
check "run with --retries 0" slurm_run g.db --worker "$FAKE_WORKER" --retries 0
eq "--retries 0: failed at the first attempt" "$(q1 g.db "select state || ' ' || attempts from jobs")" "failed 1"
# the heartbeat holds in a task as in the local pool: a silent worker is killed
spec fr3 "2.0" "1" '"retries": 0' > fr3.json
"$RUBBLE" init fr3.json --db h.db > /dev/null
check "run with --heartbeat 1" slurm_run h.db --worker "$FAKE_WORKER" --heartbeat 1
eq "the silent worker's job failed" "$(q1 h.db "select state from jobs")" failed
eq "its reason names the heartbeat" "$(q1 h.db "select count(*) from jobs where last_error like 'Slurm task %no message from the worker for %heartbeat timeout 1 s%'")" 1
finish
