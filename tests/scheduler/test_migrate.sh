#!/usr/bin/env bash
# A database of schema version 1 (its outcomes view without the skip columns) opened by
# this rubble is migrated: version 8, the view made anew with approach_f, departure_f,
# run_end and perturb_m, the results columns and series table of version 6 added, the
# outcome_stats view created, the series' bound_* columns of version 8 added, every job
# and campaign kept. A version-7 database gains the bound_* columns, its series rows kept.
. "$(dirname "$0")/lib.sh"
spec mg "1.2, 1.6" "1, 3" > mg.json
"$RUBBLE" init mg.json --db m.db > /dev/null
# make it a version-1 database: no replica views, the old view had no skip columns, results none of schema
# 6's columns, and there was no series table
v6cols="cpu_s omega_hat_lr_rho0 progenitor_eps progenitor_alpha1 progenitor_alpha2 progenitor_p_h progenitor_omega_hat progenitor_bulk_density"
v8cols="progenitor_rot_index progenitor_tumbling"
sqlite3 m.db "DROP VIEW outcome_stats; DROP VIEW outcome_points; DROP VIEW outcomes; DROP TABLE series; $(for c in $v6cols $v8cols; do printf 'ALTER TABLE results DROP COLUMN %s; ' "$c"; done)"
sqlite3 m.db "UPDATE meta SET value = '1' WHERE key = 'schema_version'; DROP VIEW outcomes; CREATE VIEW outcomes AS SELECT c.name AS campaign, j.id AS job, j.state AS state, cj.ord AS ord FROM campaign_jobs cj JOIN campaigns c ON c.id = cj.campaign_id JOIN jobs j ON j.id = cj.job_id;"
cols=$("$RUBBLE" query --db m.db --list-columns | tr '\n' ' ')
check "migrated view has approach_f, departure_f, run_end, perturb_m" bash -c "echo '$cols' | grep -qw approach_f && echo '$cols' | grep -qw departure_f && echo '$cols' | grep -qw run_end && echo '$cols' | grep -qw perturb_m"
eq "schema version 8" "$(q1 m.db "select value from meta where key = 'schema_version'")" 8
eq "outcome_stats made: one row per point" "$(q1 m.db "select count(*) from outcome_stats where campaign = 'mg'")" 4
check "migrated view has schema 6's cpu_s and progenitor_eps" bash -c "echo '$cols' | grep -qw cpu_s && echo '$cols' | grep -qw progenitor_eps"
eq "series table made by the migration" "$(q1 m.db "select count(*) from sqlite_master where name = 'series'")" 1
eq "series has version 8's bound columns" "$(q1 m.db "select count(*) from pragma_table_info('series') where name like 'bound_%'")" 5
eq "jobs kept" "$(q1 m.db "select count(*) from jobs")" 4
eq "campaign rows in the view" "$(q1 m.db "select count(*) from outcomes where campaign = 'mg'")" 4
# a campaign may now sweep the skips, and query them
spec sk "1.6" "6" | sed 's/"axes": \[/"axes": [{"field": "numerics.approach_f", "values": [0, 0.01]}, /' > sk.json
"$RUBBLE" init sk.json --db m.db > /dev/null
eq "approach_f swept: two jobs, queryable" "$(q1 m.db "select group_concat(approach_f) from (select approach_f from outcomes where campaign = 'sk' order by approach_f)")" "0,0.01"
# version 7 -> 8 alone: a series row of a version-7 database stays, its bound columns NULL
"$RUBBLE" init mg.json --db m7.db > /dev/null
j7=$(q1 m7.db "select id from jobs limit 1")
sqlite3 m7.db "DROP TABLE series; CREATE TABLE series (job_id TEXT NOT NULL REFERENCES jobs (id), idx INTEGER NOT NULL, t_s REAL, t_peri_s REAL, distance_m REAL, eps REAL, alpha1 REAL, alpha2 REAL, period_h REAL, omega_hat REAL, m_lr_over_m0 REAL, PRIMARY KEY (job_id, idx)); INSERT INTO series VALUES ('$j7', 0, 1, -5, 2e7, 0.1, 0.8, 0.9, 4.3, 0.5, 1); DROP VIEW outcome_stats; DROP VIEW outcome_points; DROP VIEW outcomes; $(for c in $v8cols; do printf 'ALTER TABLE results DROP COLUMN %s; ' "$c"; done) UPDATE meta SET value = '7' WHERE key = 'schema_version';"
"$RUBBLE" query --db m7.db --list-columns > /dev/null
eq "7 -> 8: version 8" "$(q1 m7.db "select value from meta where key = 'schema_version'")" 8
eq "7 -> 8: results gain progenitor_rot_index and progenitor_tumbling" "$(q1 m7.db "select count(*) from pragma_table_info('results') where name like 'progenitor_%'")" 8
eq "7 -> 8: the row kept, bound columns NULL" "$(q1 m7.db "select eps || ',' || coalesce(bound_eps, 'null') from series")" "0.1,null"
finish
