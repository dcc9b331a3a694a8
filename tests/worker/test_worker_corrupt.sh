#!/usr/bin/env bash
# A corrupted or truncated checkpoint is detected; the worker falls back
# to checkpoint.h5.prev, or starts the job from the beginning when both are bad, says so
# on stderr, and still ends bit-identical to an uninterrupted run (the physics does not
# depend on where it resumed).
. "$(dirname "$0")/common.sh"
ck_job ref > "$T/ref.json"
"$W" run "$T/ref.json" > "$T/out_ref" 2> /dev/null
# interrupt a run after two checkpoints so that both checkpoint.h5 and .prev exist
interrupted() {
  ck_job "$1" > "$T/$1.json"
  "$W" run "$T/$1.json" > /dev/null 2>&1 &
  local pid=$!
  wait_for "$T/runs/$1/checkpoint.h5.prev" 20
  kill -TERM $pid; wait $pid
}
flip() { # flip bytes in the middle of a file
  local size; size=$(stat -c %s "$1")
  printf '\xde\xad\xbe\xef\xde\xad\xbe\xef' | dd of="$1" bs=1 seek=$((size / 2)) conv=notrunc status=none
}
interrupted c1
flip "$T/runs/c1/checkpoint.h5"
"$W" run "$T/c1.json" > "$T/out_c1" 2> "$T/err_c1"
check "flipped bytes: detected, falls back to .prev, says so" grep -q "falling back to .*checkpoint.h5.prev" "$T/err_c1"
check "flipped bytes: result bit-identical" same_result "$T/out_ref" "$T/out_c1"

interrupted c2
truncate -s $(( $(stat -c %s "$T/runs/c2/checkpoint.h5") / 3 )) "$T/runs/c2/checkpoint.h5"
"$W" run "$T/c2.json" > "$T/out_c2" 2> "$T/err_c2"
check "truncated: detected, falls back to .prev" grep -q "falling back to" "$T/err_c2"
check "truncated: result bit-identical" same_result "$T/out_ref" "$T/out_c2"

interrupted c3
flip "$T/runs/c3/checkpoint.h5"
truncate -s 100 "$T/runs/c3/checkpoint.h5.prev"
"$W" run "$T/c3.json" > "$T/out_c3" 2> "$T/err_c3"
check "both bad: starts from the beginning, says so" grep -q "starting the job from the beginning" "$T/err_c3"
check "both bad: result says resumed_from_step = -1" [ "$("$J" get "$T/out_c3" result settings.resumed_from_step)" = -1 ]
check "both bad: result bit-identical" same_result "$T/out_ref" "$T/out_c3"
done_tests
