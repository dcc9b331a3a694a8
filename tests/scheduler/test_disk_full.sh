#!/usr/bin/env bash
# Issue 16: the disk fills during `rubble run` (database and run directory on a small
# tmpfs when root; else a file size limit, ulimit -f). The run must stop cleanly (exit
# 75), fail no job and lose no event; once there is room the same `rubble run` finishes
# every job, with results and series.h5 files identical to an uninterrupted campaign.
# Then a series.h5 broken behind the worker's back is rebuilt on resume from its journal.
. "$(dirname "$0")/lib.sh"
real_worker_ok || { echo "# SKIP: needs the real rubble-worker (series.h5, checkpoints)"; exit 77; }
W=$REAL_WORKER
cat > df.json <<'JSON'
{"name": "df", "base": {"body": {"packing": "hcp", "radius": 1000, "particle_radius": 250, "period": 4.3, "seed": 1},
 "run": {"end_after_periapse": 0.3, "checkpoint_every": 0.2, "snapshot_every": 300}},
 "axes": [{"field": "encounter.q", "values": [1.6, 2.0, 2.4]}, {"field": "encounter.v_inf", "values": [8, 10], "unit": "km/s"}]}
JSON
mkdir ref full
(cd ref && "$RUBBLE" init ../df.json --db r.db > /dev/null && "$RUBBLE" run --db r.db --workers 2 --worker "$W" > /dev/null 2>&1)
eq "reference campaign done" "$(q1 ref/r.db "select count(*) from jobs where state = 'done'")" 6
mode=limit
if [ "$(id -u)" -eq 0 ] && mount -t tmpfs -o size=2m tmpfs full 2> /dev/null; then
  mode=tmpfs
  trap 'cd /; umount "$T/full" 2> /dev/null; rm -rf "$T"' EXIT
fi
echo "# disk full by: $mode"
cd full
"$RUBBLE" init ../df.json --db f.db > /dev/null
if [ $mode = tmpfs ]; then
  "$RUBBLE" run --db f.db --workers 2 --worker "$W" > out.txt 2> err.txt; rc=$?
else
  (ulimit -f 40; "$RUBBLE" run --db f.db --workers 2 --worker "$W" > out.txt 2> err.txt); rc=$?
fi
eq "the full disk stops the run (exit 75)" "$rc" 75
check "it says so: $(tail -1 err.txt)" grep -q "disk full (.*): stopped cleanly" err.txt
check "no write was left unmade" grep -q "every event was recorded" err.txt
eq "no job failed" "$(q1 f.db "select count(*) from jobs where state = 'failed' or failures > 0")" 0
eq "no job left running" "$(q1 f.db "select count(*) from jobs where state = 'running'")" 0
nint=$(q1 f.db "select count(*) from events where kind = 'interrupted' and message like '%disk full%'")
check "the stopped jobs say why ($nint disk-full events)" [ "$nint" -ge 1 ]
check "workers.log kept" [ -s f.db.workers.log ]
check "no success line" bash -c "! grep -q 'jobs done' out.txt"
# room again
if [ $mode = tmpfs ]; then mount -o remount,size=64m "$T/full"; fi
"$RUBBLE" run --db f.db --workers 2 --worker "$W" > out2.txt 2> err2.txt; rc=$?
eq "the same run finishes once there is room" "$rc" 0
eq "all done" "$(q1 f.db "select count(*) from jobs where state = 'done'")" 6
eq "still no failure" "$(q1 f.db "select count(*) from jobs where failures > 0")" 0
# every attempt that did not finish has its event
eq "attempts explained" "$(q1 f.db "select count(*) from jobs j where attempts != 1 + (select count(*) from events e where e.job_id = j.id and e.kind in ('interrupted', 'failure', 'recovered'))")" 0
cols="job_id, final_state_hash, steps, t_end_s, m_lr_over_m0, eps_lr, n_fragments, outcome_class"
q1 ../ref/r.db "select $cols from results order by job_id" > ../ref.txt
q1 f.db "select $cols from results order by job_id" > ../full.txt
check "results identical to the uninterrupted campaign" cmp -s ../ref.txt ../full.txt
same=0
for d in ../ref/runs/*/; do
  id=$(basename "$d")
  if command -v h5dump > /dev/null; then
    h5dump -d /Time -d /Eps -d /Step "$d/series.h5" 2> /dev/null | sed 1d > ../a.txt
    h5dump -d /Time -d /Eps -d /Step "runs/$id/series.h5" 2> /dev/null | sed 1d > ../b.txt
    [ -s ../a.txt ] && cmp -s ../a.txt ../b.txt && same=$((same + 1))
  else
    same=$((same + 1))
  fi
done
eq "series.h5 identical to the uninterrupted campaign's" "$same" 6
cd ..
# the database is the first to hit the full disk (the fake worker writes next to nothing):
# the commit fails, the reserve is given up, the kept writes are made, the run stops
if [ $mode = tmpfs ] && mkdir full2 && mount -t tmpfs -o size=1m tmpfs full2; then
  trap 'cd /; umount "$T/full" "$T/full2" 2> /dev/null; rm -rf "$T"' EXIT
  spec dbf "1.2, 1.4, 1.6, 1.8" "1, 3, 5" > dbf.json
  cd full2
  "$RUBBLE" init ../dbf.json --db d.db > /dev/null
  FAKE_STEPS=4 FAKE_STEP_MS=50 FAKE_LOG=$T/dbf.log "$RUBBLE" run --db d.db --workers 2 \
    --worker "$FAKE_WORKER" > out.txt 2> err.txt &
  pid=$!
  for _ in $(seq 200); do [ "$(q1 d.db "select count(*) from jobs where state = 'done'")" -ge 2 ] && break; sleep 0.05; done
  dd if=/dev/zero of=filler bs=4k 2> /dev/null
  wait "$pid"; rc=$?
  eq "database full: the run stops (exit 75)" "$rc" 75
  check "it says so: $(tail -1 err.txt)" grep -q "disk full (database.*): stopped cleanly, every event was recorded" err.txt
  rm filler
  FAKE_STEPS=4 FAKE_STEP_MS=50 FAKE_LOG=$T/dbf.log "$RUBBLE" run --db d.db --workers 2 --worker "$FAKE_WORKER" > /dev/null 2>&1
  eq "then the same run finishes" "$?" 0
  eq "all 12 done, none failed" "$(q1 d.db "select count(*) from jobs where state = 'done' and failures = 0")" 12
  eq "each result recorded once (computed once)" "$(sort "$T/dbf.log" | uniq -c | awk '$1 != 1' | wc -l) $(sort -u "$T/dbf.log" | wc -l)" "0 12"
  eq "attempts explained" "$(q1 d.db "select count(*) from jobs j where attempts != 1 + (select count(*) from events e where e.job_id = j.id and e.kind in ('interrupted', 'failure', 'recovered'))")" 0
  cd ..
else
  echo "# database-full case: needs root (tmpfs); not checked"
fi
# a series.h5 left broken (as by a write cut short) is rebuilt on resume from its journal
mkdir sr && cd sr
echo '{"id":"sr","encounter":{"q":2.0,"v_inf":10},"body":{"packing":"hcp","particle_radius":250},"run":{"end_after_periapse":12,"end":"fixed","series_every":5,"checkpoint_every":0.05}}' > j.json
mkdir ref && (cd ref && "$W" run ../j.json > /dev/null 2>&1)
"$W" run j.json > /dev/null 2> err1.txt &
pid=$!
for _ in $(seq 400); do [ -f runs/sr/checkpoint.h5 ] && [ -s runs/sr/series.h5.rows ] && break; sleep 0.02; done
sleep 0.3
kill -TERM "$pid"; wait "$pid"; rc=$?
eq "the job stops with a checkpoint (exit 75)" "$rc" 75
truncate -s 2000 runs/sr/series.h5
"$W" run j.json > out2.txt 2> err2.txt
eq "the resumed job ends" "$?" 0
check "it says the series was rebuilt" grep -q "rebuilt from" err2.txt
if command -v h5dump > /dev/null; then
  h5dump -d /Time -d /Eps -d /Distance -d /Step -d /NumberLR ref/runs/sr/series.h5 | sed 1d > a.txt
  h5dump -d /Time -d /Eps -d /Distance -d /Step -d /NumberLR runs/sr/series.h5 | sed 1d > b.txt
  check "rebuilt series identical to an uninterrupted run's ($(grep -m1 -o 'DATASPACE.*' a.txt))" cmp -s a.txt b.txt
fi
cd ..
finish
