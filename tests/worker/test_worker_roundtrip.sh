#!/usr/bin/env bash
# A tiny job through the protocol gives progress lines and one result
# line that validates against schemas/result.schema.json (its series with the bound
# particles' columns); stdout holds nothing but
# protocol lines; `rubble-worker run job.json` prints the same result; a second job on
# the same pile is a cache hit; the worker exits 0 at EOF.
. "$(dirname "$0")/common.sh"
tiny_job rt1 > "$T/in"
tiny_job rt2 ',"snapshot_every":200' >> "$T/in"
serve "$T/in" "$T/out" "$T/err" 2
check "exit 0 at EOF after the jobs" [ $? -eq 0 ]
check "stdout: only protocol lines" "$J" lines "$T/out"
check "two result lines" [ "$("$J" count "$T/out" result)" = 2 ]
check "progress lines (heartbeat)" [ "$("$J" count "$T/out" progress)" -ge 2 ]
check "result lines validate against result.schema.json" "$J" validate "$SRC/schemas/result.schema.json" "$T/out" result
check "second job: pile cache hit" [ "$("$J" get "$T/out" result settings.pile_cache)" = hit ]
check "M_lr/M0 = 1 for a gentle flyby of a 60-particle lattice" [ "$("$J" get "$T/out" result m_lr_over_m0)" = 1 ]
check "result.json written" [ -s "$T/runs/rt1/result.json" ]
# the bound particles (worker/bound.h): in this flyby no particle leaves, so they are the
# largest clump at every output. Their spin period, from L and I (well conditioned), agrees
# to the records' float32 rounding (1e-6, test_worker_bound). Their eps need not: the
# settled 57-sphere lattice has near-equal moments, so its principal axes, and the extents
# along them, move far more than the 1e-7 rounding (2.4e-4 in eps at the first row, with
# the period equal to 1e-7); eps is checked against an analytic shape in test_worker_bound.
check "series rows: 8 of the largest clump + 5 of the bound particles; P equal when nothing leaves" \
  python3 -c "
import json, sys
r = json.load(open(sys.argv[1]))
s = r['series']
assert len(s) > 2 and all(len(x) == 13 for x in s), [len(x) for x in s]
w = max(abs(x[5] - x[11]) / x[5] for x in s)
assert w < 1e-6, w
" "$T/runs/rt1/result.json"
check "bound.rows removed at the end" [ ! -e "$T/runs/rt1/bound.rows" ]
check "series.h5 has the Bound* columns" bash -c "h5ls '$T/runs/rt1/series.h5' | grep -q BoundEps"
# by hand: the same job file gives the same result line (same final state)
tiny_job rt3 > "$T/job.json"
"$W" run "$T/job.json" > "$T/out3" 2>> "$T/err"
check "run job.json: exit 0" [ $? -eq 0 ]
check "run job.json: result validates" "$J" validate "$SRC/schemas/result.schema.json" "$T/out3" result
h1=$(grep '"job":"rt1"' "$T/out" > "$T/o1"; "$J" get "$T/o1" result final_state_hash)
h3=$("$J" get "$T/out3" result final_state_hash)
check "run job.json: same final state as through the protocol ($h1)" [ -n "$h1" ] && [ "$h1" = "$h3" ]
# the same job again (a scheduler killed before committing its result sends it again): the
# result line is answered from runs/rt3/, byte for byte, without recomputing
"$W" run "$T/job.json" > "$T/out3b" 2> "$T/err3b"
check "same job again: answered from its run directory" grep -q "its result line again" "$T/err3b"
check "same job again: the same result line" cmp -s <(grep '"type":"result"' "$T/out3") <(grep '"type":"result"' "$T/out3b")
# the same id with other content is computed (its job.json differs)
sed 's/"end_after_periapse":0.02/"end_after_periapse":0.03/' "$T/job.json" > "$T/job3c.json"
"$W" run "$T/job3c.json" > "$T/out3c" 2> "$T/err3c"
check "same id, other content: computed" bash -c "! grep -q 'its result line again' '$T/err3c' && [ \"\$('$J' get '$T/out3c' result final_state_hash)\" != '$h3' ]"
# body.perturb_m: the same pile (a cache hit), a different final state
tiny_job rt6 | sed 's/"radius":1000}/"radius":1000,"perturb_m":1e-12}/' > "$T/job6.json"
"$W" run "$T/job6.json" > "$T/out6" 2>> "$T/err"
check "perturb_m: pile cache hit" [ "$("$J" get "$T/out6" result settings.pile_cache)" = hit ]
h6=$("$J" get "$T/out6" result final_state_hash)
check "perturb_m 1e-12 m: a different final state ($h6)" [ -n "$h6" ] && [ "$h6" != "$h1" ]
# shutdown: the worker stops at a shutdown line, jobs after it are not run
{ tiny_job rt4; echo '{"type":"shutdown"}'; tiny_job rt5; } > "$T/in4"
serve "$T/in4" "$T/out4" "$T/err4" 2
check "shutdown: exit 0" [ $? -eq 0 ]
check "shutdown: the job before it ran, the one after did not" [ "$("$J" count "$T/out4" result)" = 1 ]
check "examples/job-tiny.json validates and runs" bash -c "cd '$T' && '$W' run '$SRC/examples/job-tiny.json' > ex.out 2>/dev/null && '$J' validate '$SRC/schemas/result.schema.json' ex.out result"
done_tests
