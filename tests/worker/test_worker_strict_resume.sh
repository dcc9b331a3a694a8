#!/usr/bin/env bash
# A resume is strict (worker/scene.c try_resume): a checkpoint written by another build
# or physics version, or of another layout (an engine block of another size), is refused
# with a message that says so, and the job starts over from the beginning: its result equals the
# uninterrupted run's (no fresh state mixed into a restored one, no stale series rows).
# Arguments: RUBBLE_WORKER JTOOL SOURCE_ROOT CKPT_TOOL.
. "$(dirname "$0")/common.sh"
K=$(realpath "$4")
ck_job full > "$T/full.json"
"$W" run "$T/full.json" > "$T/out_full" 2> /dev/null
check "reference run gives a result" [ "$("$J" count "$T/out_full" result)" = 1 ]
rows_full=$(h5dump -H "$T/runs/full/series.h5" 2>/dev/null | grep -m1 -o 'DATASPACE  SIMPLE { ( [0-9]*' | grep -o '[0-9]*$')

# killed_run ID: runs ck_job ID until its second checkpoint, then kill -9
killed_run() {
  ck_job "$1" > "$T/$1.json"
  "$W" run "$T/$1.json" > /dev/null 2>&1 &
  local pid=$!
  wait_for "$T/runs/$1/checkpoint.h5.prev" 20
  kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
  [ -e "$T/runs/$1/checkpoint.h5" ]
}

check "build: killed mid-run with a checkpoint" killed_run bld
"$K" attr "$T/runs/bld/checkpoint.h5" build_id 0.0.0-other-build
check "build: the checkpoints now name another build" "$K" attr "$T/runs/bld/checkpoint.h5.prev" build_id 0.0.0-other-build
"$W" run "$T/bld.json" > "$T/out_b" 2> "$T/err_b"
check "build: exit 0" [ $? -eq 0 ]
check "build: stderr says checkpoint of build X, this is build Y: starting the job over" \
  grep -qE "checkpoint of build 0.0.0-other-build, this is build [^ ]+: starting the job over" "$T/err_b"
check "build: not resumed (resumed_from_step = -1)" [ "$("$J" get "$T/out_b" result settings.resumed_from_step)" = -1 ]
check "build: result bit-identical to the uninterrupted run" same_result "$T/out_full" "$T/out_b"
rows_b=$(h5dump -H "$T/runs/bld/series.h5" 2>/dev/null | grep -m1 -o 'DATASPACE  SIMPLE { ( [0-9]*' | grep -o '[0-9]*$')
check "build: series.h5 has the uninterrupted run's $rows_full rows (no stale rows), got $rows_b" [ "$rows_b" = "$rows_full" ]

check "physics: killed mid-run with a checkpoint" killed_run phy
"$K" attr "$T/runs/phy/checkpoint.h5" physics_version 0
check "physics: the checkpoints now name physics version 0" "$K" attr "$T/runs/phy/checkpoint.h5.prev" physics_version 0
"$W" run "$T/phy.json" > "$T/out_p" 2> "$T/err_p"
check "physics: stderr says checkpoint of physics version 0, this is ...: starting the job over" \
  grep -qE "checkpoint of physics version 0, this is physics version [^ ]+: starting the job over" "$T/err_p"
check "physics: result bit-identical to the uninterrupted run" same_result "$T/out_full" "$T/out_p"

check "layout: killed mid-run with a checkpoint" killed_run lay
check "layout: the settle block of the checkpoint shrunk by 8 bytes" "$K" shrink "$T/runs/lay/checkpoint.h5" settle
"$W" run "$T/lay.json" > "$T/out_l" 2> "$T/err_l"
check "layout: exit 0" [ $? -eq 0 ]
check "layout: stderr names the block and its sizes, then starts over" \
  grep -qE "checkpoint of another layout \(block settle is [0-9]+ bytes, this build's is [0-9]+\): starting the job over" "$T/err_l"
check "layout: not resumed" [ "$("$J" get "$T/out_l" result settings.resumed_from_step)" = -1 ]
check "layout: result bit-identical to the uninterrupted run" same_result "$T/out_full" "$T/out_l"
done_tests
