#!/usr/bin/env bash
# Installs what is missing, builds, runs the default test suites (unit, integration and
# slurm, which starts a private single-node Slurm: tests/slurm), then the unit suite
# again under AddressSanitizer + UndefinedBehaviorSanitizer, then the fuzz harnesses for
# RUBBLE_FUZZ_SECONDS (15) each (tools/fuzz.sh), then the ecosystem suite (pandas, h5py,
# matplotlib, ParaView reading our files; its packages are installed here too unless
# RUBBLE_ECOSYSTEM=0, and a test whose package is missing skips). Non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
. tools/setup.sh
rubble_install
rubble_install_slurm
rubble_build build
meson test -C build --print-errorlogs --num-processes "${RUBBLE_TEST_JOBS:-2}"
rubble_build build-asan -Db_sanitize=address,undefined -Dbuildtype=debugoptimized
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  meson test -C build-asan --suite unit --print-errorlogs --num-processes "${RUBBLE_TEST_JOBS:-2}" \
  --timeout-multiplier 4
# the fuzz suite (tests/fuzz): each libFuzzer harness a short fixed time under ASan +
# UBSan; 77 (clang with libFuzzer cannot be had) is a skip, not a failure
fuzz_rc=0
RUBBLE_FUZZ_SEED=${RUBBLE_FUZZ_SEED:-1} tools/fuzz.sh "${RUBBLE_FUZZ_SECONDS:-15}" || fuzz_rc=$?
[ "$fuzz_rc" -eq 0 ] || [ "$fuzz_rc" -eq 77 ] || exit "$fuzz_rc"
if [ "${RUBBLE_ECOSYSTEM:-1}" != 0 ]; then
  rubble_install $RUBBLE_ECOSYSTEM_PACKAGES ||
    echo "rubble: the ecosystem packages could not be installed; their tests skip" >&2
fi
meson test -C build --suite ecosystem --print-errorlogs --num-processes "${RUBBLE_TEST_JOBS:-2}"
echo "rubble: all tests passed"
