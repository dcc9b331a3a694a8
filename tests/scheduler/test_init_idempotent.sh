#!/usr/bin/env bash
# `rubble init` twice adds nothing, an extended spec adds only the new
# points (done jobs stay done and are not rerun), and numbers that are equal (1.3, 1.30,
# "1.3 R_p"; 3 km/s and 3000 m/s) give the same job ids; body.carve at its packing's own
# rule (HCP "inside", RCP "centre") is the job without it, the other rule a new job; the
# same for body.spin_about "axis" and "principal".
. "$(dirname "$0")/lib.sh"
export FAKE_LOG=$T/computed.log
spec idem "1.3, 1.7" "1, 3" > a.json
"$RUBBLE" init a.json --db i.db --json > first.json
eq "first init: new jobs" "$(grep -o '"new_jobs":[^,]*' first.json | tr -d ' \t')" '"new_jobs":4'
q1 i.db "select id, params from jobs order by id" > jobs1.txt
"$RUBBLE" init a.json --db i.db --json > second.json
eq "second init: new jobs" "$(grep -o '"new_jobs":[^,]*' second.json | tr -d ' \t')" '"new_jobs":0'
q1 i.db "select id, params from jobs order by id" > jobs2.txt
check "jobs unchanged by the second init" cmp -s jobs1.txt jobs2.txt
eq "campaign links" "$(q1 i.db "select count(*) from campaign_jobs")" 4
spec idem '1.30, "1.7 R_p"' '"1000 m/s", "3 km/s"' | sed 's/, "unit": "km\/s"//' > same.json
"$RUBBLE" init same.json --db i.db --json > same_out.json
eq "1.30 / \"1.7 R_p\" / \"1000 m/s\": same ids, nothing new" "$(grep -o '"new_jobs":[^,]*' same_out.json | tr -d ' \t')" '"new_jobs":0'
ids() { "$RUBBLE" init "$1" --db i.db --dry-run 2>/dev/null | awk '{print $1}' | sort | tr '\n' ' '; }
spec idem "1.3, 1.7" "1, 3" | sed 's/"seed": 1}/"seed": 1, "carve": "inside"}/' > cin.json
spec idem "1.3, 1.7" "1, 3" | sed 's/"seed": 1}/"seed": 1, "carve": "centre"}/' > cce.json
spec idem "1.3, 1.7" "1, 3" | sed 's/"hcp"/"rcp"/' > rcp.json
sed 's/"seed": 1}/"seed": 1, "carve": "centre"}/' rcp.json > rce.json
eq "dry runs list the 4 jobs of each spec" "$(ids a.json | wc -w) $(ids rcp.json | wc -w)" "4 4"
eq "HCP carve \"inside\" (the default): the same ids" "$(ids cin.json)" "$(ids a.json)"
check "HCP carve \"centre\": other ids" [ "$(ids cce.json)" != "$(ids a.json)" ]
eq "RCP carve \"centre\" (its only rule): the same ids" "$(ids rce.json)" "$(ids rcp.json)"
sed 's/"seed": 1}/"seed": 1, "spin_about": "axis"}/' a.json > sax.json
sed 's/"seed": 1}/"seed": 1, "spin_about": "principal"}/' a.json > spr.json
eq "spin_about \"axis\" (the default): the same ids" "$(ids sax.json)" "$(ids a.json)"
check "spin_about \"principal\": other ids" [ "$(ids spr.json)" != "$(ids a.json)" ]
"$RUBBLE" run --db i.db --workers 2 --worker "$FAKE_WORKER" > /dev/null 2>&1
eq "first run computes 4" "$(wc -l < computed.log)" 4
spec idem "1.3, 1.7, 2.1" "1, 3" > b.json
"$RUBBLE" init b.json --db i.db --json > ext.json
eq "extended spec: only the 2 new points" "$(grep -o '"new_jobs":[^,]*' ext.json | tr -d ' \t')" '"new_jobs":2'
eq "jobs now" "$(q1 i.db "select count(*) from jobs")" 6
eq "old jobs still done" "$(q1 i.db "select count(*) from jobs where state = 'done'")" 4
q1 i.db "select id, params from jobs order by id" | grep -Ff <(cut -d'|' -f1 jobs1.txt) > jobs3.txt
check "old jobs' ids and parameters unchanged" cmp -s jobs1.txt jobs3.txt
"$RUBBLE" run --db i.db --workers 2 --worker "$FAKE_WORKER" > /dev/null 2>&1
eq "second run computes only the 2 new" "$(wc -l < computed.log)" 6
eq "all done" "$(q1 i.db "select count(*) from jobs where state = 'done'")" 6
finish
