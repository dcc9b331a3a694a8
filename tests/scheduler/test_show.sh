#!/usr/bin/env bash
# rubble show: a done job's state, parameters, result and files, its times in ISO 8601
# UTC (what the database holds as Unix seconds), in the text and the JSON form.
. "$(dirname "$0")/lib.sh"
spec sh "1.2" "3" > s.json
check "init" "$RUBBLE" init s.json --db s.db
check "run" "$RUBBLE" run --db s.db --workers 1 --worker "$FAKE_WORKER"
id=$(q1 s.db "select id from jobs")
"$RUBBLE" show "${id:0:8}" --db s.db > show.txt
iso='[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}\.[0-9]{3}Z'
check "a unique prefix finds the job" grep -q "^id  *$id\$" show.txt
check "state done" grep -q '^state  *done$' show.txt
# read back with date(1), each printed time is the database's instant to the millisecond
same_instant() { # same_instant ISO UNIX_SECONDS
  [[ $1 =~ ^$iso$ ]] || return 1
  awk -v a="$(date -u -d "$1" +%s.%N)" -v b="$2" 'BEGIN { d = a - b; exit !(d < 6e-4 && d > -6e-4) }'
}
for col in started_at finished_at; do
  check "$col in ISO 8601 UTC, the database's instant" \
    same_instant "$(sed -n "s/^$col  *//p" show.txt)" "$(q1 s.db "select printf('%.6f', $col) from jobs")"
done
"$RUBBLE" show "$id" --db s.db --json > show.json
check "JSON: started_at as an ISO string" grep -Eq "\"started_at\":[[:space:]]*\"$iso\"" show.json
check "JSON: the result is there" grep -q '"m_lr_over_m0":' show.json
finish
