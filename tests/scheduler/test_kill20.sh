#!/usr/bin/env bash
# Issue 16: kill -9 the scheduler at 20 seeded random moments over a 12-job campaign (the
# fake worker, whose jobs checkpoint when told to stop and log each computed result).
# Then one run to the end: nothing lost (12 done, one result each), nothing run twice
# (each result computed once), every failure explained (each attempt that did not end
# in a result has an event saying why).
. "$(dirname "$0")/lib.sh"
export FAKE_STEPS=40 FAKE_STEP_MS=25
RANDOM=16 # the seed: the same 20 moments on every run of this test
spec k20 "1.2, 1.4, 1.6, 1.8" "1, 3, 5" > k20.json
"$RUBBLE" init k20.json --db k.db > /dev/null
kills=0 moments=""
for i in $(seq 20); do
  ms=$((RANDOM % 400 + 20))
  moments="$moments $ms"
  FAKE_LOG=$T/computed.log "$RUBBLE" run --db k.db --workers 2 --worker "$FAKE_WORKER" > /dev/null 2>> run.err &
  pid=$!
  sleep "$(printf '0.%03d' "$ms")"
  if kill -9 "$pid" 2> /dev/null; then kills=$((kills + 1)); fi
  wait "$pid" 2> /dev/null
done
echo "# kill moments (ms):$moments"
echo "# $kills kills landed; $(q1 k.db "select count(*) from jobs where state = 'done'") of 12 done before the last run"
check "at least 15 of the 20 kills landed mid-run" [ "$kills" -ge 15 ]
check "the kills fell mid-campaign (jobs were left)" [ "$(q1 k.db "select count(*) from jobs where state = 'done'")" -lt 12 ]
FAKE_LOG=$T/computed.log "$RUBBLE" run --db k.db --workers 2 --worker "$FAKE_WORKER" > last.out 2>> run.err
eq "the last run ends well" "$?" 0
eq "nothing lost: all 12 done" "$(q1 k.db "select count(*) from jobs where state = 'done'")" 12
eq "one result row per job" "$(q1 k.db "select count(*) from results")" 12
eq "no job failed" "$(q1 k.db "select count(*) from jobs where failures > 0")" 0
eq "nothing run twice: each result computed once" "$(sort computed.log | uniq -c | awk '$1 != 1' | wc -l)" 0
eq "computations" "$(sort -u computed.log | wc -l)" 12
eq "every unfinished attempt explained by an event" "$(q1 k.db "select count(*) from jobs j where attempts != 1 + (select count(*) from events e where e.job_id = j.id and e.kind in ('interrupted', 'failure', 'recovered'))")" 0
echo "# recovered after kill -9: $(q1 k.db "select count(*) from events where kind = 'recovered'") job runs"
finish
