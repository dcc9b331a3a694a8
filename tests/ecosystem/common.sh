# Shared by the ecosystem tests: Debian's python3 (the one the python3-* packages serve),
# a scratch folder, and a tiny campaign run by the real worker into demo.db and runs/.
# RUBBLE, REAL_WORKER, SOURCE_ROOT come from tests/ecosystem/meson.build.
set -u
: "${RUBBLE:?}" "${REAL_WORKER:?}" "${SOURCE_ROOT:?}"
PY=/usr/bin/python3
[ -x "$PY" ] || PY=$(command -v python3 || echo python3)
T=$(mktemp -d "${TMPDIR:-/tmp}/rubble-eco.XXXXXX")
trap 'rm -rf "$T"' EXIT
cd "$T"
# skip_unless_python MODULE...: exit 77 (skipped), saying why, when a module is missing
. "$SOURCE_ROOT/tests/common/tap.sh"
skip_unless_python() {
  local m
  for m in "$@"; do
    "$PY" -c "import $m" 2> /dev/null || skip_all "$PY cannot import $m (Debian: apt-get install python3-$m)"
  done
}
# a 2 x 2 grid of a 19-sphere HCP pile, 0.3 h after periapse, snapshots every 300 s
run_campaign() {
  cat > demo.json <<'JSON'
{"name": "demo",
 "base": {"planet": {"name": "earth"},
          "body": {"packing": "hcp", "radius": 1000, "particle_radius": 250, "period": 4.3, "seed": 1},
          "run": {"end_after_periapse": 0.3, "snapshot_every": 300, "series_every": 120}},
 "axes": [{"field": "encounter.q", "values": [1.2, 1.6]},
          {"field": "encounter.v_inf", "values": [3, 8], "unit": "km/s"}]}
JSON
  "$RUBBLE" init demo.json --db demo.db > init.log 2>&1 &&
    "$RUBBLE" run --db demo.db --workers 2 --worker "$REAL_WORKER" > run.log 2>&1 ||
    { echo "not ok 1 - the campaign ran"; sed 's/^/# /' init.log run.log; echo "1..1"; exit 1; }
}
