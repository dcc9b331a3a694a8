# The one harness of the shell tests, sourced by each: TAP lines numbered in order and the
# plan "1..N" at the end (register the test with protocol: 'tap').
#   check DESCRIPTION COMMAND...   ok when the command succeeds; its output becomes "# " lines
#   eq DESCRIPTION GOT WANT        ok when the two strings are equal
#   ok DESCRIPTION / not_ok DESCRIPTION / note TEXT
#   skip_all REASON                the plan "1..0 # SKIP REASON", exit 77
#   tap_done                       the plan; exit 1 when any check failed
# Anything else a test prints on stdout must start with "# ".
tap_n=0 tap_fails=0
ok() { tap_n=$((tap_n + 1)); echo "ok $tap_n - $*"; }
not_ok() { tap_n=$((tap_n + 1)); tap_fails=$((tap_fails + 1)); echo "not ok $tap_n - $*"; }
note() { echo "# $*"; }
check() {
  local d=$1 out rc
  shift
  out=$(mktemp "${TMPDIR:-/tmp}/rubble-check.XXXXXX")
  "$@" > "$out" 2>&1
  rc=$?
  if [ $rc -eq 0 ]; then ok "$d"; else not_ok "$d"; fi
  sed 's/^/# /' "$out"
  rm -f "$out"
  return $rc
}
eq() { if [ "$2" = "$3" ]; then ok "$1 ($2)"; else not_ok "$1: got '$2', want '$3'"; fi; }
skip_all() { echo "1..0 # SKIP $*"; exit 77; }
tap_done() { echo "1..$tap_n"; exit $((tap_fails > 0)); }
