#!/usr/bin/env bash
# A worker that crashes (abort in jobs with q = 1.6) and one that hangs
# (silent in jobs with q = 2.0). Each such job is retried (--retries 1: two attempts),
# then marked failed with the reason; the other jobs of the campaign are done.
. "$(dirname "$0")/lib.sh"
export FAKE_STEPS=3 FAKE_STEP_MS=20 FAKE_CRASH_Q=1.6 FAKE_HANG_Q=2.0
spec faults "1.2, 1.6, 2.0" "1, 3" > f.json
"$RUBBLE" init f.json --db f.db > /dev/null
start=$(date +%s)
check "run finishes" timeout 40 "$RUBBLE" run --db f.db --workers 2 --worker "$FAKE_WORKER" --retries 1 --heartbeat 1
echo "# run took $(( $(date +%s) - start )) s"
eq "healthy jobs done" "$(q1 f.db "select count(*) from outcomes where q = 1.2 and state = 'done'")" 2
eq "crashing jobs failed" "$(q1 f.db "select count(*) from outcomes where q = 1.6 and state = 'failed'")" 2
eq "hanging jobs failed" "$(q1 f.db "select count(*) from outcomes where q = 2.0 and state = 'failed'")" 2
eq "attempts of failed jobs (1 + 1 retry)" "$(q1 f.db "select group_concat(distinct attempts) from jobs where state = 'failed'")" 2
eq "crash reason names the signal" "$(q1 f.db "select count(*) from outcomes where q = 1.6 and last_error like '%signal 6%injected crash%'")" 2
eq "hang reason names the heartbeat" "$(q1 f.db "select count(*) from outcomes where q = 2.0 and last_error like '%heartbeat timeout%'")" 2
eq "one failure event per attempt" "$(q1 f.db "select count(*) from events where kind = 'failure'")" 8
check "status lists the failed jobs" sh -c "'$RUBBLE' status --db f.db | grep -q 'injected crash'"
finish
