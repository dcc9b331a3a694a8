#!/usr/bin/env bash
# Test 2 (issue 5): every kind of wrong field (missing, wrong type, out of range, unknown
# field, bad enum, bad combination, not JSON, unknown message type) gives exactly one
# error line of kind bad_input naming the field; a job whose physics fails gets one
# error line of kind numerical naming the particles and the cause; the worker stays alive and serves the
# good job that follows; a job with several wrong fields gets one line naming all.
# By hand, a bad job file exits 65.
. "$(dirname "$0")/common.sh"
E='"encounter":{"q":1.6,"v_inf":6}'
cat > "$T/in" <<EOT
{"type":"job","id":"b1",$E,"body":{"N":0}}
{"type":"job","id":"b2","encounter":{"v_inf":6}}
{"type":"job","id":"b3",$E,"body":{"radius":"big"}}
{"type":"job","id":"b4",$E,"material":{"eps_n":1.5}}
{"type":"job","id":"b5",$E,"body":{"colour":"grey"}}
{"type":"job","id":"b6",$E,"numerics":{"gravity":"fmm"}}
{"type":"job","id":"b7","encounter":{"q":1.6,"v_inf":6,"e":2}}
{"type":"job","id":"b8",$E,"body":{"N":0},"material":{"mu_s":-1},"run":{"snapshot_every":"often"}}
{"type":"job", "id":
{"type":"jobs","id":"b10"}
{"type":"job","id":"b11","encounter":{"q":1.6,"v_inf":6,"start_distance":2.0},"body":{"packing":"hcp","particle_radius":200},"material":{"k_n":1000}}
{"type":"job","id":"b12",$E,"body":{"perturb_m":0.5}}
EOT
tiny_job good >> "$T/in"
serve "$T/in" "$T/out" "$T/err" 13
rc=$?
check "exit 0 at EOF after bad jobs" [ $rc -eq 0 ]
check "stdout: only protocol lines" "$J" lines "$T/out"
check "twelve error lines" [ "$("$J" count "$T/out" error)" = 12 ]
check "the good job after them ran" [ "$("$J" count "$T/out" result)" = 1 ]
line() { grep -F "\"job\":\"$1\"" "$T/out" | grep '"type":"error"'; }
expect() { # id, text the message must contain
  local l; l=$(line "$1")
  check "$1: one bad_input error naming: $2" bash -c '[ "$(printf "%s\n" "$1" | grep -c .)" = 1 ] && printf "%s" "$1" | grep -qF "\"kind\":\"bad_input\"" && printf "%s" "$1" | grep -qF -- "$2"' _ "$l" "$2"
}
expect b1 'body.N: must be >= 2, got 0'
expect b2 'encounter.q: required field missing'
expect b3 'body.radius: must be a number, got string \"big\"'
expect b4 'material.eps_n: must be <= 1, got 1.5'
expect b5 'body.colour: unknown field'
expect b6 'numerics.gravity: must be one of'
expect b7 'encounter.e: give v_inf or e, not both'
expect b12 'body.perturb_m: must be at most 1 % of the particle radius (40 m)'
expect b8 'body.N: must be >= 2, got 0; material.mu_s: must be >= 0, got -1; run.snapshot_every: must be a number, got string \"often\"'
check "not JSON: an error line" grep -q '"job":null,"kind":"bad_input","message":"not a JSON object' "$T/out"
check "unknown type: an error line naming type" grep -qF 'type: must be one of \"job\", \"shutdown\", got string \"jobs\"' "$T/out"
# k_N = 1000 N/m is far too soft for 1e12 kg grains: the overlap guard stops the build
check "numerical failure: kind numerical, names the particles and the cause" bash -c "grep -F '\"job\":\"b11\"' '$T/out' | grep -F '\"kind\":\"numerical\"' | grep -qE 'particles id [0-9]+ and id [0-9]+ is .* above 50 %'"
check "errors array carries path and reason" grep -qF '"errors":[{"path":"body.N","reason":"must be >= 2, got 0"}' "$T/out"
check "diagnostics on stderr" grep -q "bad job b1" "$T/err"
echo '{"encounter":{"q":-1}}' > "$T/bad.json"
"$W" run "$T/bad.json" > "$T/out2" 2>/dev/null
check "run bad.json: exit 65" [ $? -eq 65 ]
check "run bad.json: the error line names encounter.q" grep -qF 'encounter.q: must be > 1, got -1' "$T/out2"
"$W" run "$T/missing.json" > /dev/null 2>&1
check "run missing.json: exit 66" [ $? -eq 66 ]
done_tests
