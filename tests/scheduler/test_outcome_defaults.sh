#!/usr/bin/env bash
# The outcomes view holds the values a job ran with: a parameter the spec leaves to the
# worker's default reads, once the job is done, as that default (the one in
# schemas/job.schema.json), so `rubble query --where gravity_every=20` finds the jobs
# that used 20. Before the job has run the column is NULL (nothing has run with it), and
# the job ids are those of the job as given (filling defaults renames nothing).
. "$(dirname "$0")/lib.sh"
: "${SOURCE_ROOT:?}"
real_worker_ok || skip_all "the real rubble-worker does not answer a tiny job"
schema=$SOURCE_ROOT/schemas/job.schema.json
default() { sqlite3 :memory: "select json_extract(readfile('$schema'), '$.properties.$1.properties.$2.default')"; }
END_H=0.05 spec dflt "1.6" "6, 8" > d.json
check "init" "$RUBBLE" init d.json --db d.db
eq "before the run, gravity_every is NULL" "$(q1 d.db "select count(*) from outcomes where gravity_every is null")" 2
ids_before=$(q1 d.db "select id from jobs order by id" | tr '\n' ' ')
check "run" "$RUBBLE" run --db d.db --workers 2 --worker "$REAL_WORKER"
eq "jobs done" "$(q1 d.db "select count(*) from jobs where state = 'done'")" 2
eq "job ids unchanged by the run" "$(q1 d.db "select id from jobs order by id" | tr '\n' ' ')" "$ids_before"
# every column the spec leaves to the default, against the schema's default
for pair in numerics.theta:theta numerics.gravity:gravity numerics.gravity_every:gravity_every \
    numerics.steps_per_contact:steps_per_contact numerics.accuracy:accuracy \
    numerics.approach_f:approach_f numerics.approach_dlimit:approach_dlimit \
    numerics.departure_f:departure_f run.end:run_end run.snapshot_every:snapshot_every \
    material.k_n:k_n material.eps_n:eps_n material.eps_s:eps_s material.mu_r:mu_r \
    material.mu_t:mu_t encounter.d_limit:d_limit encounter.start_factor:start_factor \
    body.perturb_m:perturb_m; do
  path=${pair%%:*} col=${pair##*:}
  want=$(default "${path%%.*}" "${path#*.}")
  got=$(q1 d.db "select group_concat(distinct $col) from outcomes where campaign = 'dflt'")
  eq "$col (default of $path)" "$got" "$want"
done
# the values the worker derived rather than took from the schema
eq "h = the step the result reports" "$(q1 d.db "select count(*) from outcomes o join results r on r.job_id = o.job where o.h = json_extract(r.settings, '$.h_s') and o.h > 0")" 2
eq "e > 1 for a hyperbola" "$(q1 d.db "select count(*) from outcomes where e > 1")" 2
eq "n_particles = the worker's count" "$(q1 d.db "select count(*) from outcomes where n_particles = n_particles_result")" 2
eq "given values stay as given (mu_s)" "$(q1 d.db "select group_concat(distinct mu_s) from outcomes")" 0.2
eq "query --where gravity_every=20 finds both" \
  "$("$RUBBLE" query --db d.db --where gravity_every=20 --format csv | tail -n +2 | wc -l)" 2
finish
