# Shared by the scheduler tests: a scratch directory, the spec writer, assertions.
# RUBBLE, FAKE_WORKER, PNG_CHECK come from tests/scheduler/meson.build. KEEP_T=1 keeps the
# scratch directory (/tmp/rubble-test.*) for a look at what a test wrote.
set -u
. "$(dirname "${BASH_SOURCE[0]}")/../common/tap.sh" # check, eq, ok, not_ok, note, tap_done
: "${RUBBLE:?}" "${FAKE_WORKER:?}"
T=$(mktemp -d "${TMPDIR:-/tmp}/rubble-test.XXXXXX")
[ -n "${KEEP_T:-}" ] || trap 'rm -rf "$T"' EXIT
cd "$T"
finish() { tap_done; }
q1() { sqlite3 "$1" "$2"; }

# The end-to-end tests (1, 2) use the real rubble-worker when it is built and answers a
# tiny job; the fault-injection tests always use the fake one.
real_worker_ok() {
  [ -n "${REAL_WORKER:-}" ] && [ -x "$REAL_WORKER" ] || return 1
  mkdir -p "$T/probe" && (cd "$T/probe" &&
    echo '{"id":"probe","encounter":{"q":2.0,"v_inf":10},"body":{"packing":"hcp","particle_radius":250},"run":{"end_after_periapse":0.05}}' > probe.json &&
    timeout 20 "$REAL_WORKER" run probe.json 2> /dev/null | grep -q '"type":"result"')
}

# spec NAME QVALUES VVALUES [extra top-level JSON]: a tiny campaign over (q, v_inf)
spec() {
  cat <<JSON
{
  "name": "$1",
  "base": {
    "planet": {"name": "earth"},
    "body": {"packing": "hcp", "radius": 1000, "particle_radius": 250, "period": 4.3, "seed": 1},
    "material": {"mu_s": 0.2, "beta": 0.3},
    "run": {"end_after_periapse": ${END_H:-0.5}, "checkpoint_every": 0.5}
  },
  "axes": [
    {"field": "encounter.q", "values": [$2]},
    {"field": "encounter.v_inf", "values": [$3], "unit": "km/s"}
  ]${4:+,
  $4}
}
JSON
}
