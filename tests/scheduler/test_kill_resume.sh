#!/usr/bin/env bash
# `kill -9` the scheduler several times mid-campaign, restart: every job is
# done exactly once and the results are identical to an uninterrupted campaign.
# Kills are driven by progress, not by the clock (a fast machine finishes a clock-timed
# campaign before the first kill): each run is killed a random 0-90 ms after it made
# progress, so every kill lands mid-campaign. Progress is a checkpoint written in this run
# (real worker) or a job started in this run (the fake worker checkpoints only when told
# to stop). The fake worker logs a job when it computes its result (a rerun of a finished
# job replays runs/ID/result.json), so "computed once" is checkable.
. "$(dirname "$0")/lib.sh"
export FAKE_STEPS=25 FAKE_STEP_MS=40
if real_worker_ok; then W=$REAL_WORKER; echo "# real worker: $W"; mark=(-name checkpoint.h5)
else W=$FAKE_WORKER; echo "# fake worker"; mark=(-mindepth 1 -type d); fi
# full SSDEM all the way (whatever the defaults' skips), so that every job takes a while
END_H=4 spec kr "1.2, 1.6" "1, 3, 5" | sed 's/"run": {/"numerics": {"approach_f": 0, "gravity_every": 1}, "run": {"end": "fixed", /' > kr.json
mkdir ref killed
(cd ref && "$RUBBLE" init ../kr.json --db r.db > /dev/null &&
   FAKE_LOG=$T/ref.log "$RUBBLE" run --db r.db --workers 2 --worker "$W" > /dev/null 2>&1)
eq "reference campaign done" "$(q1 ref/r.db "select count(*) from jobs where state = 'done'")" 6
cd killed
"$RUBBLE" init ../kr.json --db k.db > /dev/null
kills=0
ndone() { q1 k.db "select count(*) from jobs where state = 'done'"; }
for i in 1 2 3 4 5 6 7 8; do
  [ "$(ndone)" -lt 6 ] && [ "$kills" -lt 3 ] || break
  touch "$T/stamp"
  FAKE_LOG=$T/killed.log "$RUBBLE" run --db k.db --workers 2 --worker "$W" > /dev/null 2>&1 &
  pid=$!
  for _ in $(seq 600); do # up to 30 s for progress made in this run
    kill -0 "$pid" 2> /dev/null || break
    [ -z "$(find runs "${mark[@]}" -newer "$T/stamp" 2> /dev/null)" ] || break
    sleep 0.05
  done
  sleep "0.0$((RANDOM % 10))"
  if kill -9 "$pid" 2> /dev/null; then kills=$((kills + 1)); fi
  wait "$pid" 2> /dev/null
done
cd ..
echo "# killed the scheduler $kills times; $(q1 killed/k.db "select count(*) from jobs where state = 'done'") of 6 done before the last run"
check "killed at least twice mid-campaign" [ "$kills" -ge 2 ]
(cd killed && FAKE_LOG=$T/killed.log "$RUBBLE" run --db k.db --workers 2 --worker "$W" > /dev/null 2>&1)
eq "all done after restart" "$(q1 killed/k.db "select count(*) from jobs where state = 'done'")" 6
eq "no job failed" "$(q1 killed/k.db "select count(*) from jobs where failures > 0")" 0
eq "one result row per job" "$(q1 killed/k.db "select count(*) from results")" 6
if [ "$W" = "$FAKE_WORKER" ]; then
  eq "each job computed once" "$(sort killed.log | uniq -c | awk '$1 != 1' | wc -l)" 0
  eq "computations" "$(sort -u killed.log | wc -l)" 6
  cols="job_id, raw"
else
  # the real worker: bit-identical final states (final_state_hash) and outcomes; the
  # wall times and settings.resumed_from_step / pile_cache differ by construction
  cols="job_id, final_state_hash, steps, t_end_s, m_lr_over_m0, eps_lr, p_lr_h, n_fragments, outcome_class"
  echo "# jobs resumed from a checkpoint: $(q1 killed/k.db "select count(*) from results where json_extract(settings, '$.resumed_from_step') >= 0")"
fi
echo "# recovered after kill -9: $(q1 killed/k.db "select count(*) from events where kind = 'recovered'") job runs"
q1 ref/r.db "select $cols from results order by job_id" > ref.txt
q1 killed/k.db "select $cols from results order by job_id" > killed.txt
check "results identical to the uninterrupted campaign" cmp -s ref.txt killed.txt
q1 ref/r.db "select job_id, idx, mass_kg, n from fragments order by 1, 2" > ref_f.txt
q1 killed/k.db "select job_id, idx, mass_kg, n from fragments order by 1, 2" > killed_f.txt
check "fragments identical" cmp -s ref_f.txt killed_f.txt
finish
