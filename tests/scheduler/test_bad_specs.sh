#!/usr/bin/env bash
# Bad specs give an error that names the JSON path, exit non-zero and
# leave the database untouched (not created; or byte for byte the same). A --where value
# holding SQL text is a value: it matches nothing and changes nothing.
. "$(dirname "$0")/lib.sh"
bad() { # bad NAME EXPECTED_PATH_TEXT  (spec on stdin)
  cat > "$1.json"
  if "$RUBBLE" init "$1.json" --db new.db 2> err.txt; then not_ok "$1: accepted"; return; fi
  if grep -qF -- "$2" err.txt; then ok "$1: $(cat err.txt)"; else not_ok "$1: '$(cat err.txt)' lacks '$2'"; fi
  check "$1: no database created" [ ! -e new.db ]
  if "$RUBBLE" init "$1.json" --db good.db 2> /dev/null; then not_ok "$1: accepted (existing db)"; fi
  check "$1: existing database unchanged" cmp -s good.db good.orig
}
spec good "1.2" "1" > good.json
"$RUBBLE" init good.json --db good.db > /dev/null
cp good.db good.orig
bad unknown_axis_field 'axes[1].field: unknown field '"'"'encounter.vinf'"'" < <(spec s "1.2" "1" | sed 's/encounter.v_inf/encounter.vinf/')
bad unknown_base_field 'base.body.colour: unknown field' < <(spec s "1.2" "1" | sed 's/"seed": 1/"seed": 1, "colour": 3/')
bad unknown_top_field 'retry: unknown field' < <(spec s "1.2" "1" '"retry": 3')
bad wrong_axis_unit "axes[1].unit: unit 'kg' is not a unit of encounter.v_inf" < <(spec s "1.2" "1" | sed 's/"unit": "km\/s"/"unit": "kg"/')
bad wrong_value_unit "axes[1].values[0]: unit 'kg' is not a unit of encounter.v_inf" < <(spec s "1.2" '"3 kg"' | sed 's/, "unit": "km\/s"//')
bad wrong_base_unit "base.body.radius: unit 'kg'" < <(spec s "1.2" "1" | sed 's/"radius": 1000/"radius": "1 kg"/')
bad empty_axis 'axes[0].values: empty axis' < <(spec s "" "1")
bad step_zero 'axes[0].range.step: must be > 0' < <(spec s "1.2" "1" | sed 's/{"field": "encounter.q", "values": \[1.2\]}/{"field": "encounter.q", "range": {"start": 1.1, "stop": 2.5, "step": 0}}/')
bad step_negative 'axes[0].range.step: must be > 0' < <(spec s "1.2" "1" | sed 's/{"field": "encounter.q", "values": \[1.2\]}/{"field": "encounter.q", "range": {"start": 1.1, "stop": 2.5, "step": -0.1}}/')
bad nan_value 'axes[0].values[1]: must be a finite number' < <(spec s "1.2, NaN" "1")
bad nan_base 'base.body.period: must be a finite number' < <(spec s "1.2" "1" | sed 's/"period": 4.3/"period": NaN/')
bad invalid_json 'invalid_json.json:2:' < <(spec s "1.2" "1" | sed 's/"name": "s"/"name": "s",/; s/"base"/,"base"/')
# --where with SQL text: bound as a value, so it matches no row and runs nothing
n_before=$(q1 good.db "select count(*) from jobs")
eq "SQL text in a value matches nothing" "$("$RUBBLE" query --db good.db --where "packing=hcp' OR '1'='1" --format csv | tail -n +2 | wc -l)" 0
eq "SQL text after a number matches nothing" "$("$RUBBLE" query --db good.db --where "q=1.2; DROP TABLE jobs; --" --format csv | tail -n +2 | wc -l)" 0
eq "the plain value matches" "$("$RUBBLE" query --db good.db --where packing=hcp --format csv | tail -n +2 | wc -l)" 1
eq "jobs table intact" "$(q1 good.db "select count(*) from jobs")" "$n_before"
if "$RUBBLE" query --db good.db --where "q) OR (1=1=1" 2> err.txt; then not_ok "SQL text as a name accepted"
else ok "SQL text as a name rejected: $(cat err.txt)"; fi
finish
