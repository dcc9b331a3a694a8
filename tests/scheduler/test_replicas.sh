#!/usr/bin/env bash
# Replicas and their statistics: replicas.vary "seed" gives body.seed = 1..n and
# "perturbation" replica k = 0..n-1 body.perturb_m = k * 1e-12 m at the tide (k = 0 the
# plain job, the same id); the outcome_stats view's n, means, sample standard deviations
# and class fractions per point equal those computed here from the outcomes rows; `rubble
# query --stats` shows them; `rubble map` draws tiles with the spread.
# The fake worker's FAKE_NOISE=x adds x * (r - 1) to M_lr/M0 with r = (seed + perturb_m /
# 1e-12) mod 3, so seeds 1, 2, 3 give offsets 0, +x, -x: mean = the seed-1 value and
# sample sd = sqrt((x^2 + x^2) / 2) = x exactly (up to the doubles' round-off, 1e-12 here).
. "$(dirname "$0")/lib.sh"
spec rs "1.5, 2" "1, 3" '"replicas": {"count": 3}' > rs.json
"$RUBBLE" init rs.json --db r.db > /dev/null
eq "3 seed replicas of 4 points" "$(q1 r.db "select count(*) || ':' || (select group_concat(seed) from (select distinct seed from outcomes order by seed)) from outcomes")" "12:1,2,3"
eq "seed is a swept column" "$(q1 r.db "select axes from campaigns")" '["q","v_inf","seed"]'
eq "stats: 4 points, 3 jobs each, none done" "$(q1 r.db "select count(*) || ':' || min(n_jobs) || ':' || max(n) from outcome_stats")" "4:3:0"
FAKE_NOISE=0.05 "$RUBBLE" run --db r.db --workers 2 --worker "$FAKE_WORKER" > run.log 2>&1
eq "all done" "$(q1 r.db "select count(*) from outcomes where state = 'done'")" 12
# the view against a computation from the rows themselves (awk: two-pass sample sd)
q1 r.db "select q, v_inf, m_lr_over_m0, outcome_class from outcomes order by q, v_inf" |
  awk -F'|' '{k=$1"|"$2; n[k]++; s[k]+=$3; x[k,n[k]]=$3; c[k,$4]++}
    END {for (k in n) {m=s[k]/n[k]; v=0; for (i=1;i<=n[k];i++) v+=(x[k,i]-m)^2;
      printf "%s|%d|%.10f|%.10f|%.4f|%.4f|%.4f\n", k, n[k], m, sqrt(v/(n[k]-1)),
        c[k,"deformation"]/n[k], c[k,"shedding"]/n[k], c[k,"disruption"]/n[k]}}' | sort > want.txt
q1 r.db "select q, v_inf, n, printf('%.10f|%.10f|%.4f|%.4f|%.4f', m_lr_over_m0_mean, m_lr_over_m0_sd, frac_deformation, frac_shedding, frac_disruption) from outcome_stats" | sort > got.txt
check "outcome_stats = mean, sd, class fractions of the rows" diff want.txt got.txt
eq "sd = FAKE_NOISE at every point" "$(q1 r.db "select count(*) from outcome_stats where abs(m_lr_over_m0_sd - 0.05) < 1e-12")" 4
eq "eps_lr does not vary: sd exactly 0" "$(q1 r.db "select count(*) from outcome_stats where eps_lr_sd = 0")" 4
# q = 2, v = 1: M = 0.906 + (0, +0.05, -0.05) = shedding, shedding, disruption
eq "majority class and disagreement" "$(q1 r.db "select outcome_class || ':' || n_classes from outcome_stats where q = 2 and v_inf = 1")" "shedding:2"
"$RUBBLE" query --db r.db --stats --where q=2 --format csv > st.csv
eq "query --stats: header" "$(head -1 st.csv)" "campaign,q,v_inf,n,m_lr_over_m0_mean,m_lr_over_m0_sd,eps_lr_mean,eps_lr_sd,p_lr_over_p0_mean,p_lr_over_p0_sd,frac_deformation,frac_shedding,frac_disruption,outcome_class"
eq "query --stats --where q=2: two points" "$(tail -n +2 st.csv | wc -l)" 2
check "query --stats --list-columns has n_classes" bash -c "'$RUBBLE' query --db r.db --stats --list-columns | grep -qx n_classes"
# map: replicas -> tiles (4 panels a row); both points at q = 2 disagree
"$RUBBLE" map --db r.db -o m.png --json > m.json
eq "map: tiles with the class panel" "$(grep -o '"panels":[0-9]*' m.json)" '"panels":4'
eq "map: two points whose replicas disagree" "$(grep -o '"mixed":[0-9]*' m.json)" '"mixed":2'
check "map PNG 1460 x 400 (map_spread.c layout, one row)" "$PNG_CHECK" m.png 1460 400
"$RUBBLE" map --db r.db -o sd.png --sd --json > sd.json
eq "map --sd: tiles" "$(grep -o '"panels":[0-9]*' sd.json)" '"panels":4'
"$RUBBLE" map --db r.db -o g.png --cells grid --json > g.json
eq "map --cells grid: the averaged cells of map.c (three quantities and the class panel)" "$(grep -o '"panels":[0-9]*' g.json)" '"panels":4'
eq "tiles and cells draw the same d_limit per row" "$(grep -o '"d_limit":[^]]*]' m.json)" "$(grep -o '"d_limit":[^]]*]' g.json)"
# a nearly non-spinning LR (P_lr/P0 = 60 at one point): both maps stop the P scale at 4
eq "the P scale below the cap as the data give it (tiles)" "$(grep -o '"p_scale":[^]]*]' m.json | grep -c ',4\]')" 0
cp r.db pcap.db
sqlite3 pcap.db "UPDATE results SET p_lr_over_p0 = 60 WHERE job_id IN (SELECT job FROM outcomes WHERE q = 2 AND v_inf = 1)"
"$RUBBLE" map --db pcap.db -o pt.png --json > pt.json
"$RUBBLE" map --db pcap.db -o pg.png --cells grid --json > pg.json
check "tiles: P_lr/P0 = 60 takes the top colour of a scale capped at 4" grep -q '"p_scale":\[[0-9.e-]*,4\]' pt.json
check "cells: the same cap" grep -q '"p_scale":\[[0-9.e-]*,4\]' pg.json
"$RUBBLE" map --db r.db -o m2.png --d-limit 1.7 --json > m2.json
eq "tiles: a given --d-limit in every row" "$(grep -o '"d_limit":[^]]*]' m2.json)" '"d_limit":[1.7]'
check "--cells bad is refused" bash -c "! '$RUBBLE' map --db r.db --cells hex 2> e.txt && grep -q 'auto, grid or voronoi' e.txt"
# perturbation replicas
spec pp "1.5" "1" '"replicas": {"count": 3, "vary": "perturbation"}' > pp.json
spec p0 "1.5" "1" > p0.json
if "$RUBBLE" init pp.json --db p.db > pp.out 2>&1; then
  eq "perturbation: 3 replicas, perturb_m 0, 1e-12, 2e-12" "$(q1 p.db "select group_concat(iif(json_extract(params, '\$.body.perturb_m') IS NULL, 'none', printf('%g', json_extract(params, '\$.body.perturb_m'))) || '@' || coalesce(json_extract(params, '\$.body.perturb_at'), 'none'), ' ') from (select params from jobs order by coalesce(json_extract(params, '\$.body.perturb_m'), 0))")" "none@none 1e-12@tide 2e-12@tide"
  "$RUBBLE" init p0.json --db p.db > /dev/null
  eq "replica 0 is the plain job (same id)" "$(q1 p.db "select count(*) from jobs")" 3
  eq "stats: one point of 3" "$(q1 p.db "select n_jobs from outcome_stats where campaign = 'pp'")" 3
else
  not_ok "perturbation replicas: $(cat pp.out)"
fi
# end to end with the real worker: the perturbed replicas record the displacement applied
# at the tide (settings.perturbation), the plain one none
if real_worker_ok; then
  END_H=0.2 spec pr "2.0" "10" '"replicas": {"count": 3, "vary": "perturbation"}' > pr.json
  "$RUBBLE" init pr.json --db pr.db > /dev/null
  "$RUBBLE" run --db pr.db --workers 2 --worker "$REAL_WORKER" > /dev/null 2>&1
  eq "real worker: 3 replicas done, one point" "$(q1 pr.db "select n || '/' || n_jobs from outcome_stats")" "3/3"
  eq "real worker: perturbation applied as asked" "$(q1 pr.db "select group_concat(printf('%s:%g', json_extract(r.settings, '\$.perturbation.at'), json_extract(r.settings, '\$.perturbation.m')), ' ') from (select settings from results order by json_extract(settings, '\$.perturbation.m')) r")" "start:0 tide:1e-12 tide:2e-12"
else
  note "real worker not available: perturbation replicas not run"
fi
spec bad "1.5" "1" '"replicas": {"count": 2, "vary": "perturbation", "seed_start": 3}' > bad.json
check "seed_start with perturbation refused" bash -c "! '$RUBBLE' init bad.json --db b.db 2> e.txt && grep -q 'replicas.seed_start' e.txt"
spec bad2 "1.5" "1" '"replicas": {"count": 2, "vary": "dice"}' > bad2.json
check "unknown vary refused" bash -c "! '$RUBBLE' init bad2.json --db b.db 2> e.txt && grep -q 'replicas.vary' e.txt"
finish
