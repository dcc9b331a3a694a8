#!/usr/bin/env bash
# One definition of the job fields (the job schema, checked by the worker's validator):
# - `rubble init --dry-run` accepts every campaign in examples/ (and examples/paper/),
#   and every example job file as a campaign's base;
# - every field of schemas/job.schema.json is a field a spec may set (the scheduler's
#   table has no field the schema lacks and lacks none it has);
# - for every field of the schema, a value just outside its range (schema_cases) is
#   refused at init time with an error naming the field, and nothing is written;
# - rules across fields are the worker's too: N with particle_radius, a settled end
#   without series rows, a periapse that touches the planet, a spin period below 0.1 h,
#   a ".." or absolute output.dir, a reference run with another theta.
# Argument: SCHEMA_CASES (the helper). RUBBLE comes from the environment.
. "$(dirname "$0")/lib.sh"
C=$1
SRC=$(cd "$(dirname "$0")/../.." && pwd)
shopt -s nullglob
for f in "$SRC"/examples/*.json "$SRC"/examples/paper/*.json; do
  if grep -q '"axes"' "$f"; then
    check "examples: $(basename "$f") passes init --dry-run" "$RUBBLE" init "$f" --dry-run --db ex.db
  else
    { printf '{"name": "job-file", "base": '; cat "$f"; printf '}\n'; } > wrapped.json
    check "examples: job $(basename "$f") as a campaign base passes init --dry-run" \
      "$RUBBLE" init wrapped.json --dry-run --db ex.db
  fi
done
check "dry runs wrote no database" [ ! -e ex.db ]

# every schema field is known to the scheduler's table: a base that sets it parses
# (a bad value is fine here: the message must not say "unknown field")
n=0
while read -r p; do
  g=${p%%.*} k=${p#*.}
  printf '{"name": "f", "base": {"encounter": {"q": 1.6}, "%s": {"%s": 1}}}\n' "$g" "$k" > known.json
  [ "$g" = encounter ] && printf '{"name": "f", "base": {"encounter": {"q": 1.6, "%s": 1.6}}}\n' "$k" > known.json
  "$RUBBLE" init known.json --dry-run > /dev/null 2> err.txt
  if grep -q "unknown field" err.txt; then not_ok "schema field $p unknown to rubble init: $(cat err.txt)"; fi
  n=$((n + 1))
done < <("$C" fields)
check "the schema's $n fields are all known to rubble init" [ "$n" -gt 40 ]

# one value just outside each field's range
cases=0
while IFS=$'\t' read -r p v; do
  g=${p%%.*} k=${p#*.}
  if [ "$g" = encounter ]; then
    [ "$k" = q ] && base="{\"encounter\": {\"q\": $v}}" || base="{\"encounter\": {\"q\": 1.6, \"$k\": $v}}"
  else
    base="{\"encounter\": {\"q\": 1.6}, \"$g\": {\"$k\": $v}}"
  fi
  printf '{"name": "out", "base": %s}\n' "$base" > out.json
  if "$RUBBLE" init out.json --dry-run --db out.db > /dev/null 2> err.txt; then
    not_ok "$p = ${v:0:40}: accepted"
  elif grep -qF "$p" err.txt; then
    ok "$p = ${v:0:40}: $(head -c 160 err.txt)"
  else
    not_ok "$p = ${v:0:40}: the error does not name the field: $(head -c 300 err.txt)"
  fi
  cases=$((cases + 1))
done < <("$C")
check "one case per bound: $cases cases" [ "$cases" -gt 50 ]
check "no database written by refused specs" [ ! -e out.db ]

# the worker's rules across fields, at init
refused() { # refused NAME TEXT BASE
  printf '{"name": "x", "base": %s}\n' "$3" > x.json
  if "$RUBBLE" init x.json --dry-run > /dev/null 2> err.txt; then not_ok "$1: accepted"
  elif grep -qF -- "$2" err.txt; then ok "$1: $(head -c 200 err.txt)"
  else not_ok "$1: '$(cat err.txt)' lacks '$2'"; fi
}
refused "theta 2 (the bug of issue 17)" "numerics.theta" '{"encounter": {"q": 1.6}, "numerics": {"theta": 2}}'
refused "q = 0.3" "encounter.q" '{"encounter": {"q": 0.3}}'
refused "N and particle_radius" "body.N: give N or particle_radius, not both" '{"encounter": {"q": 1.6}, "body": {"N": 100, "particle_radius": 40}}'
refused "settled end without series rows" "run.series_every: must be > 0" '{"encounter": {"q": 1.6}, "run": {"end": "settled", "series_every": 0}}'
refused "periapse touching the planet" "the body must pass the planet without touching it" '{"encounter": {"q": 1.0001}, "body": {"radius": 1000}}'
refused "output.dir with .." 'output.dir: must not contain a ".." component' '{"encounter": {"q": 1.6}, "output": {"dir": "../../../../tmp/x"}}'
refused "absolute output.dir" "output.dir: must be relative" '{"encounter": {"q": 1.6}, "output": {"dir": "/tmp/x"}}'
refused "spin period of 0.05 h" "body.period: must be 0 (not spinning) or at least 0.1 h, got 0.05 h" '{"encounter": {"q": 1.6}, "body": {"period": 0.05}}'
refused "reference with theta" "numerics.theta: must be 0.3 with accuracy" '{"encounter": {"q": 1.6}, "numerics": {"accuracy": "reference", "theta": 0.5}, "run": {"end": "fixed"}}'
finish
