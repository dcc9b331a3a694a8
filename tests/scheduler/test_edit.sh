#!/usr/bin/env bash
# Issue 16: rubble retry / rubble remove (recorded as events, all or nothing), the run
# lock through a symlink, no success line with jobs left, readers of a read-only
# database, --where errors that name the filter, bare NaN and bad campaign names, the
# 64 MiB cap on a worker's line, and the worker finishing its job when shutdown comes
# before EOF.
. "$(dirname "$0")/lib.sh"
refused() { # refused DESCRIPTION EXPECTED_TEXT COMMAND...
  local d=$1 want=$2; shift 2
  if "$@" > out.txt 2> err.txt; then not_ok "$d: accepted"; return; fi
  if grep -qF -- "$want" err.txt; then ok "$d: $(head -1 err.txt)"; else not_ok "$d: '$(cat err.txt)' lacks '$want'"; fi
}
spec a "1.2, 1.5, 1.8" "1" '"retries": 0' > a.json
spec b "1.5, 2.0" "1" > b.json
"$RUBBLE" init a.json --db e.db > /dev/null && "$RUBBLE" init b.json --db e.db > /dev/null
FAKE_STEPS=2 FAKE_CRASH_Q=1.2 "$RUBBLE" run --db e.db --worker "$FAKE_WORKER" --workers 2 > /dev/null 2>&1
failed=$(q1 e.db "select id from jobs where state = 'failed'")
eq "one job failed for good" "$(echo "$failed" | grep -c .)" 1
# retry
refused "retry without a selection" "give --failed" "$RUBBLE" retry --db e.db
done1=$(q1 e.db "select id from jobs where state = 'done' limit 1")
refused "retry of a done job" "is done, not failed" "$RUBBLE" retry --db e.db "$failed" "$done1"
eq "a refused retry changes nothing" "$(q1 e.db "select state from jobs where id = '$failed'")" failed
"$RUBBLE" retry --db e.db --campaign a --failed > out.txt
eq "retry --failed" "$(cat out.txt)" "1 job(s) reset"
eq "the job is pending, failures reset" "$(q1 e.db "select state, failures from jobs where id = '$failed'")" "pending|0"
eq "retry event" "$(q1 e.db "select count(*) from events where kind = 'retry' and job_id = '$failed'")" 1
FAKE_STEPS=2 "$RUBBLE" run --db e.db --worker "$FAKE_WORKER" > /dev/null 2>&1
eq "the retried job runs to the end" "$(q1 e.db "select state from jobs where id = '$failed'")" done
# remove a campaign: the job it shares with b (q = 1.5) stays
shared=$(q1 e.db "select j.id from jobs j where json_extract(params, '$.encounter.q') = 1.5")
"$RUBBLE" remove --db e.db --campaign a > out.txt
eq "remove --campaign" "$(cat out.txt)" "2 job(s) removed, 1 kept (held by other campaigns)"
eq "campaign gone" "$(q1 e.db "select count(*) from campaigns where name = 'a'")" 0
eq "its own jobs gone with their results" "$(q1 e.db "select count(*) from jobs") $(q1 e.db "select count(*) from results")" "2 2"
eq "the shared job stays in b" "$(q1 e.db "select c.name from campaign_jobs cj join campaigns c on c.id = cj.campaign_id where cj.job_id = '$shared'")" b
eq "removed and unlinked events" "$(q1 e.db "select group_concat(kind || '=' || n) from (select kind, count(*) n from events where kind in ('removed', 'unlinked') group by kind order by kind)")" "removed=2,unlinked=1"
refused "remove of an unknown job" "no such job" "$RUBBLE" remove --db e.db "$shared" ffffffff
eq "a refused remove changes nothing" "$(q1 e.db "select count(*) from jobs")" 2
"$RUBBLE" remove --db e.db "${shared:0:8}" > out.txt
eq "remove JOB by prefix" "$(cat out.txt) $(q1 e.db "select count(*) from jobs")" "1 job(s) removed 1"
# the lock through a symlink; no success line with jobs left
spec slow "1.2, 1.4, 1.6, 1.8" "1" > slow.json
"$RUBBLE" init slow.json --db s.db > /dev/null
ln -s s.db link.db
FAKE_STEPS=40 FAKE_STEP_MS=50 "$RUBBLE" run --db s.db --worker "$FAKE_WORKER" --workers 1 > first.out 2>&1 &
pid=$!
for _ in $(seq 100); do [ "$(q1 s.db "select count(*) from jobs where state = 'running'")" = 1 ] && break; sleep 0.05; done
refused "a second run through a symlink" "a \`rubble run\` is using" "$RUBBLE" run --db link.db --worker "$FAKE_WORKER"
refused "retry while a run holds the lock" "is using" "$RUBBLE" retry --db link.db --failed
spec slow "1.2, 1.4, 1.6, 1.8, 2.0" "1" > slow2.json
"$RUBBLE" init slow2.json --db s.db > /dev/null # a job added while the run goes on
wait "$pid"; rc=$?
eq "a run that leaves jobs pending exits 3" "$rc" 3
check "and says so: $(grep still first.out)" grep -q "still pending or running" first.out
check "no success line" bash -c "! grep -q 'jobs done' first.out"
# readers of a database this user cannot write
if [ "$(id -u)" -eq 0 ] && command -v setpriv > /dev/null; then
  as_other=(setpriv --reuid 65534 --regid 65534 --clear-groups)
  chmod 755 "$T"; chmod 644 s.db
else
  as_other=(); chmod 555 "$T"; chmod 444 s.db
fi
cp "$RUBBLE" "$T/rubble_copy" 2> /dev/null; chmod 755 "$T/rubble_copy"
out=$("${as_other[@]}" "$T/rubble_copy" status --db s.db 2>&1)
check "status on a read-only database: $(echo "$out" | head -1)" grep -q "5 jobs" <<< "$out"
out=$("${as_other[@]}" "$T/rubble_copy" query --db s.db --where q=1.2 --format csv 2>&1)
eq "query on a read-only database" "$(echo "$out" | tail -n +2 | wc -l)" 1
out=$("${as_other[@]}" "$T/rubble_copy" run --db s.db --worker "$FAKE_WORKER" 2>&1)
check "run refuses it, saying why: $out" grep -q "no write access" <<< "$out"
chmod 755 "$T"; chmod 644 s.db
# --where filters that select nothing are errors naming the filter
for f in "q=1:" "q=a:b" "q=" "q=1,,2"; do
  refused "--where $f" "--where $f:" "$RUBBLE" query --db s.db --where "$f"
done
refused "unknown column hint" "rubble query --list-columns" "$RUBBLE" query --db s.db --where nosuch=1
# spec: a bare NaN in a string field, names of dots, a NUL escape
spec n "1.2" "1" | sed 's/"name": "earth"/"name": NaN/' > nan.json
refused "bare NaN in a string field" "base.planet.name: must be a finite number, got NaN" "$RUBBLE" init nan.json --db x.db
spec . "1.2" "1" > dot.json
refused "campaign name ." 'name: "." is not a name' "$RUBBLE" init dot.json --db x.db
spec .. "1.2" "1" > dotdot.json
refused "campaign name .." 'name: ".." is not a name' "$RUBBLE" init dotdot.json --db x.db
spec 'a\u0000b' "1.2" "1" > nul.json
refused "NUL-cut campaign name" '\u0000 (NUL) in a string' "$RUBBLE" init nul.json --db x.db
check "no database made by refused specs" [ ! -e x.db ]
# a worker line over the protocol's 64 MiB: the worker is killed, its job failed for good
mkdir huge && cd huge # its own runs/: the same jobs ran above
spec huge "1.2, 1.4" "1" > huge.json
"$RUBBLE" init huge.json --db h.db > /dev/null
FAKE_HUGE_Q=1.4 "$RUBBLE" run --db h.db --worker "$FAKE_WORKER" --workers 1 > /dev/null 2>&1
eq "over-long line: one job failed for good, the other done" "$(q1 h.db "select group_concat(state, ',') from (select state from jobs order by state)")" "done,failed"
check "the reason names the limit: $(q1 h.db "select last_error from jobs where state = 'failed'" | cut -c1-90)" \
  grep -q "longer than 64 MiB" <<< "$(q1 h.db "select last_error from jobs where state = 'failed'")"
cd ..
# the worker: a job, then shutdown, then EOF: the job is finished, then it exits 0
if real_worker_ok; then
  mkdir sd && cd sd
  printf '%s\n%s\n' '{"type":"job","id":"probe","encounter":{"q":2.0,"v_inf":10},"body":{"packing":"hcp","particle_radius":250},"run":{"end_after_periapse":0.05}}' \
    '{"type":"shutdown"}' | "$REAL_WORKER" > out.txt 2> /dev/null
  eq "shutdown before EOF: the job finishes, exit 0" "$? $(grep -c '"type":"result"' out.txt)" "0 1"
  cd ..
else
  echo "# the real worker is not built: shutdown-before-EOF not checked"
fi
finish
