#!/usr/bin/env bash
# tools/bench.sh accuracy [--smoke|--n1250|--n2900|--n10000] [-j N] [--runs N] [--out DIR]
#                         [--radius M] [--end H] [--only ENCOUNTER] [--emit-jobs DIR]:
# is a faster setting as accurate as the converged computation? Ensembles through
# rubble-worker, judged by the fixed rule of docs/performance.md ("Accuracy benchmark");
# tools/bench/accuracy_driver.c's header says what runs in each mode. Default: N ~ 230,
# the three encounters, 10 runs a side (about 45 CPU minutes: under an hour with -j 2).
set -euo pipefail
build=${1:?usage: bench_accuracy.sh BUILD_DIR [args]}
shift
worker="$build/worker/rubble-worker"
driver="$build/tools/bench/accuracy_driver"
[ -x "$worker" ] || { echo "bench accuracy: $worker not built" >&2; exit 2; }
[ -x "$driver" ] || { echo "bench accuracy: $driver not built" >&2; exit 2; }
mode=n230
for a in "$@"; do
  case $a in --smoke|--n1250|--n2900|--n10000) mode=${a#--} ;; esac
done
out="$build/accuracy-$mode" # each mode its own run cache
for a in "$@"; do [ "$a" = --out ] && out=; done
# The runs of earlier sessions live in git (a checkout's build directory does not outlive
# it): seed the run cache from them, so that a mode is finished across sessions. A cached
# result counts only for the same job text and worker version (accuracy_runs.c).
kept="tools/bench/accuracy-runs/$mode"
if [ -n "$out" ] && [ -d "$kept" ]; then
  mkdir -p "$out/runs"
  cp -n "$kept"/*.result.json "$out/runs/" 2>/dev/null || true
fi
"$driver" "$worker" ${out:+--out "$out"} "$@" && rc=0 || rc=$?
[ -n "$out" ] && [ -d "$out/runs" ] &&
  echo "bench accuracy: to keep this mode's runs for a later session:" \
    "mkdir -p $kept && cp $out/runs/*.result.json $kept/ && git add $kept" >&2
exit $rc
