#!/usr/bin/env bash
# `rubble init SPEC --accuracy reference` adds the same grid as campaign
# NAME-reference at the paper-faithful accuracy; its results record h = t_c/50, theta 0.3,
# gravity every step and no skips; a spec that sweeps a numerics field the reference fixes
# is refused, naming the axis, and writes nothing.
. "$(dirname "$0")/lib.sh"
if real_worker_ok; then W=$REAL_WORKER; else W=$FAKE_WORKER; fi
END_H=0.2 spec rf "1.6" "6" > rf.json
"$RUBBLE" init rf.json --db r.db > /dev/null
"$RUBBLE" init rf.json --db r.db --accuracy reference > init.txt
check "campaign rf-reference added" grep -q "campaign rf-reference: 1 points, 1 new jobs" init.txt
eq "two distinct jobs (default and reference)" "$(q1 r.db "select count(distinct id) from jobs")" 2
eq "the reference job asks for accuracy reference" \
  "$(q1 r.db "select json_extract(j.params, '$.numerics.accuracy') from jobs j join campaign_jobs cj on cj.job_id = j.id join campaigns c on c.id = cj.campaign_id where c.name = 'rf-reference'")" reference
"$RUBBLE" run --db r.db --workers 1 --worker "$W" > /dev/null 2>&1
eq "both done" "$(q1 r.db "select count(*) from jobs where state = 'done'")" 2
if [ "$W" = "$REAL_WORKER" ]; then
  eq "reference result: h = t_c/50, theta 0.3, K 1, no skips" \
    "$(q1 r.db "select round(json_extract(settings, '$.t_contact_s') / json_extract(settings, '$.h_s'), 6), json_extract(settings, '$.theta'), json_extract(settings, '$.gravity_every'), json_extract(settings, '$.skips') from results where json_extract(settings, '$.accuracy') = 'reference'")" "50.0|0.3|1|[]"
fi
spec sw "1.6" "6" | sed 's/"axes": \[/"axes": [{"field": "numerics.theta", "values": [0.3, 0.5]}, /' > sw.json
if "$RUBBLE" init sw.json --db new.db --accuracy reference 2> err.txt; then not_ok "theta sweep accepted"; else
  check "theta sweep refused, naming the axis" grep -qF "axes[0].field: numerics.theta is fixed by --accuracy reference" err.txt; fi
check "no database created" [ ! -e new.db ]
if "$RUBBLE" init rf.json --db new.db --accuracy fast 2> err.txt; then not_ok "--accuracy fast accepted"; else
  check "--accuracy fast refused" grep -qF -- "--accuracy: must be reference or default, got 'fast'" err.txt; fi
finish
