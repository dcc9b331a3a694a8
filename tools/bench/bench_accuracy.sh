#!/usr/bin/env bash
# tools/bench.sh accuracy [--quick|--full|--large|--smoke] [-j N] [--out DIR] [--radius M] [--end H]
#                         [--runs N (--large: runs per ensemble, 2-10, default 5)]:
# run time versus error of the numerical settings over a fixed set of encounters, through
# rubble-worker (the driver's header comment says what is measured). Default --quick.
set -euo pipefail
build=${1:?usage: bench_accuracy.sh BUILD_DIR [args]}
shift
worker="$build/worker/rubble-worker"
driver="$build/tools/bench/accuracy_driver"
[ -x "$worker" ] || { echo "bench accuracy: $worker not built" >&2; exit 2; }
[ -x "$driver" ] || { echo "bench accuracy: $driver not built" >&2; exit 2; }
out="$build/accuracy"
for a in "$@"; do [ "$a" = --large ] && out="$build/accuracy-large"; done # its own cache
exec "$driver" "$worker" --out "$out" "$@"
