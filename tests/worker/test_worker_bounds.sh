#!/usr/bin/env bash
# No made-up results, bounded and confined input, no hang (README "Bounds"):
# - the absurd jobs that used to give "steps = 0, deformation" are refused, each naming
#   its field: h = 1e-308, steps_per_contact = 1e29, end_after_periapse = 9e18 h,
#   start_distance = 9e18 R_p, v_inf = 1e29 km/s, q = 0.5; in range but impossible runs
#   are refused with the estimate: > 1e10 steps, a periapse passage of < 100 steps,
#   > 1e5 snapshots, > 1e7 series rows; a periapse that touches the planet;
# - a job file that is not regular (/dev/zero, a directory) or larger than 1 MiB exits 66;
#   duplicate keys, text after the value, two objects, a NUL byte or \u0000 exit 65;
# - a protocol line over 1 MiB is dropped with an error line and the next job is served;
# - output.dir with a ".." component or a control character is refused;
# - the rigid approach from 9000 R_p heartbeats at least every 2 s and stops on SIGTERM
#   within 2 s (it used to hang in eng_rigid_advance, deaf to SIGTERM);
# - the pile build's (stage_index, stage_fraction) never decreases, and it stops on
#   SIGTERM within 2 s.
. "$(dirname "$0")/common.sh"
B='"body":{"packing":"hcp","particle_radius":200,"radius":1000}'
E='"encounter":{"q":1.6,"v_inf":6,"start_distance":2.0}'
O="\"output\":{\"dir\":\"$T/runs\"}"
refused() { # refused NAME TEXT JOB: by hand, exit 65, one error line containing TEXT, no result
  printf '%s\n' "$3" > "$T/$1.json"
  "$W" run "$T/$1.json" > "$T/$1.out" 2> /dev/null
  local rc=$?
  if [ $rc -eq 65 ] && [ "$("$J" count "$T/$1.out" result)" = 0 ] && grep '"type":"error"' "$T/$1.out" | grep -qF -- "$2"; then
    ok "$1: exit 65, $(grep -o '"message":"[^"]*' "$T/$1.out" | head -c 200)"
  else
    fail "$1: rc $rc, wanted 65 and an error naming '$2': $(grep -v progress "$T/$1.out" | head -c 400)"
  fi
}
refused h_tiny 'numerics.h: must be >= 1e-09, got 1e-308' "{$E,$B,\"numerics\":{\"h\":1e-308},$O}"
refused spc_huge 'numerics.steps_per_contact: must be <= 10000, got 1e+29' "{$E,$B,\"numerics\":{\"steps_per_contact\":1e29},$O}"
refused end_huge 'run.end_after_periapse: must be <= 100000, got 9e+18' "{$E,$B,\"run\":{\"end_after_periapse\":9e18},$O}"
refused start_huge 'encounter.start_distance: must be <= 10000, got 9e+18' "{\"encounter\":{\"q\":1.6,\"v_inf\":6,\"start_distance\":9e18},$B,$O}"
refused vinf_huge 'encounter.v_inf: must be <= 100, got 1e+29' "{\"encounter\":{\"q\":1.6,\"v_inf\":1e29},$B,$O}"
refused q_inside 'encounter.q: must be > 1, got 0.5' "{\"encounter\":{\"q\":0.5,\"v_inf\":6},$B,$O}"
refused q_touching 'encounter.q: must be > 1.00015679 (1 + body.radius / R_p' "{\"encounter\":{\"q\":1.0001,\"v_inf\":6},$B,$O}"
refused steps_bound 'the run would take 1.7' "{$E,$B,\"numerics\":{\"h\":1e-9},$O}"
refused steps_bound_names 'more than the bound 1e+10' "{$E,$B,\"numerics\":{\"h\":1e-9},$O}"
refused passage 'encounter.v_inf: the periapse passage' "{\"encounter\":{\"q\":1.6,\"v_inf\":100,\"start_distance\":2.0},$B,\"numerics\":{\"steps_per_contact\":10},$O}"
refused snapshots 'run.snapshot_every: 1e-06 s would write about' "{$E,$B,\"run\":{\"snapshot_every\":1e-6},$O}"
refused series 'run.series_every: 0.001 s would write about' "{$E,$B,\"numerics\":{\"h\":0.001},\"run\":{\"series_every\":0.001},$O}"
refused dup_key 'encounter.q: key given more than once' "{\"encounter\":{\"q\":1.6,\"q\":1.7},$B,$O}"
refused trailing 'more after the value at byte' "{$E,$B,$O} x"
refused two_objects 'more after the value at byte' "{$E,$B,$O}{$E,$B,$O}"
refused nul_escape 'a string holds a NUL character' "{$E,$B,\"output\":{\"dir\":\"runs\\u0000x\"}}"
printf '{"encounter":{"q":1.6}}\0{"x":1}' > "$T/nul_byte.json"
"$W" run "$T/nul_byte.json" > "$T/nul_byte.out" 2> /dev/null
check "a NUL byte in the file: exit 65, error says so" bash -c "[ $? -eq 65 ] && grep -q 'a NUL byte at byte 23' '$T/nul_byte.out'"
refused dotdot 'output.dir: must not contain a \"..\" component' "{$E,$B,\"output\":{\"dir\":\"../../../../tmp/x\"}}"
refused newline 'output.dir: must not contain control characters' "{$E,$B,\"output\":{\"dir\":\"$T/a\\nb\"}}"

# job files that are not regular, or too large: exit 66 before reading them
"$W" run /dev/zero > "$T/zero.out" 2> /dev/null
check "run /dev/zero: exit 66 at once, 'not a regular file'" bash -c "[ $? -eq 66 ] && grep -q 'not a regular file' '$T/zero.out'"
"$W" run "$T" > "$T/dir.out" 2> /dev/null
check "run DIRECTORY: exit 66" [ $? -eq 66 ]
head -c 1100000 /dev/zero | tr '\0' ' ' > "$T/big.json"
"$W" run "$T/big.json" > "$T/big.out" 2> /dev/null
check "run a 1.1 MB file: exit 66, names the cap" bash -c "[ $? -eq 66 ] && grep -q 'more than the 1048576 bytes a job file may have' '$T/big.out'"

# a protocol line longer than the cap, then a good job: one error line, then its result
{ head -c 1500000 /dev/zero | tr '\0' 'x'; echo; tiny_job after; } > "$T/long.in"
serve "$T/long.in" "$T/long.out" "$T/long.err" 2
check "long line: an error line naming the cap" grep -q 'a request line longer than 1048576 bytes: dropped' "$T/long.out"
check "long line: the next job still ran" [ "$("$J" count "$T/long.out" result)" = 1 ]

# the rigid approach from 9000 R_p: heartbeats and SIGTERM
echo "{\"id\":\"far\",\"encounter\":{\"q\":1.6,\"v_inf\":0,\"start_distance\":9000},$B,$O}" > "$T/far.json"
"$W" run "$T/far.json" 2> "$T/far.err" | while IFS= read -r l; do printf '%s %s\n' "$(date +%s.%N)" "$l"; done > "$T/far.ts" &
sleep 6
pid=$(pgrep -n -f "rubble-worker run $T/far.json")
t0=$(date +%s.%N)
kill -TERM "$pid"
for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.05; done
t1=$(date +%s.%N)
wait
check "approach: the worker left within 2 s of SIGTERM" awk -v a="$t0" -v b="$t1" 'BEGIN { exit !(b - a <= 2.0) }'
check "approach: stderr says it stopped during the rigid approach" grep -q "stopped by a signal during the rigid approach" "$T/far.err"
gap=$(awk 'NR > 1 { g = $1 - p; if (g > m) m = g } { p = $1 } END { printf "%.2f", m }' "$T/far.ts")
check "approach: $(wc -l < "$T/far.ts") heartbeats, largest gap ${gap} s <= 2 s" awk -v g="$gap" -v n="$(wc -l < "$T/far.ts")" 'BEGIN { exit !(g <= 2.0 && n >= 3) }'
# the pile build: its progress (stage_index, stage_fraction) never decreases, and SIGTERM
# in the middle of it is obeyed within 2 s (the builder polls after every step)
echo "{\"id\":\"pile\",\"encounter\":{\"q\":1.6,\"v_inf\":6,\"start_distance\":2},\"body\":{\"packing\":\"rcp\",\"particle_radius\":90,\"radius\":1000},\"run\":{\"end_after_periapse\":0.02},$O}" > "$T/pile.json"
"$W" run "$T/pile.json" > "$T/pile.out" 2> "$T/pile.err" &
wpid=$!
sleep 6
t0=$(date +%s.%N)
kill -TERM $wpid
wait $wpid
rc=$?
t1=$(date +%s.%N)
check "pile: SIGTERM mid-build obeyed within 2 s, exit 75" bash -c "[ $rc -eq 75 ] && awk -v a=$t0 -v b=$t1 'BEGIN { exit !(b - a <= 2.0) }'"
check "pile: stderr says it stopped while building the pile" grep -q "stopped while building the pile" "$T/pile.err"
grep '"phase":"pile"' "$T/pile.out" | sed -E 's/.*"stage_index":([0-9]+),"stage_fraction":([-0-9.e]+).*/\1 \2/' > "$T/stages"
check "pile: $(wc -l < "$T/stages") progress lines, (stage_index, stage_fraction) never decreases" \
  awk 'NR > 1 && ($1 < i || ($1 == i && $2 < f)) { bad = 1 } { i = $1; f = $2 } END { exit bad || NR < 3 }' "$T/stages"
done_tests
