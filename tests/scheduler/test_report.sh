#!/usr/bin/env bash
# `rubble report` on a small database made here by running tiny jobs (19-40 spheres) with
# the real worker: every figure is a PNG of the size its layout gives (scheduler/plot.c,
# map.c) and an SVG, report.md names every figure, and a map draws only the campaign's
# own points.
. "$(dirname "$0")/lib.sh"
real_worker_ok || { echo "1..0 # SKIP the real rubble-worker does not run here"; exit 0; }
spec2() { # NAME AXES: the tiny HCP body of lib.sh with series rows
  cat <<JSON
{"name": "$1", "base": {"planet": {"name": "earth"},
  "body": {"packing": "hcp", "radius": 1000, "particle_radius": 250, "period": 4.3, "seed": 1},
  "material": {"mu_s": 0.2, "beta": 0.3},
  "run": {"end_after_periapse": 0.5, "series_every": 120}}, "axes": [$2]}
JSON
}
one() { printf '{"field": "%s", "values": [%s]}' "$1" "$2"; }
spec2 frictioneffect-t "$(one encounter.q '1.2, 1.6'), $(one encounter.v_inf '1, 6')" > a.json
spec2 spin_path-t '{"name": "m", "cases": [{"material.mu_s": 0.2, "material.beta": 0.3}, {"material.mu_s": 1.0, "material.beta": 0.8}]}, '"$(one encounter.q 1.2), $(one encounter.v_inf 3)" > b.json
spec2 rollingfrictionv2v3-t '{"name": "m", "cases": [{"material.mu_s": 0.2, "material.beta": 0.3}, {"material.mu_s": 0.6, "material.beta": 0.3}, {"material.mu_s": 0.2, "material.beta": 0.5}]}, '"$(one encounter.q 1.1), $(one encounter.v_inf 1)" > c.json
spec2 pd_speed-t "$(one encounter.q '1.1, 1.2'), $(one encounter.v_inf 1)" > d.json
spec2 tidalprocess_vinf5-t "$(one encounter.q '1.3, 1.9'), $(one encounter.v_inf 5)" > e.json
cat > f.json <<'JSON'
{"name": "sl9-t", "base": {"planet": {"name": "jupiter"}, "encounter": {"q": 1.33, "e": 0.997},
  "body": {"packing": "rcp", "radius": 1000, "N": 40, "period": 0, "seed": 1},
  "material": {"mu_s": 1.0, "beta": 0.8}, "numerics": {"departure_f": 0},
  "run": {"end_after_periapse": 2, "end": "fixed", "series_every": 600}},
 "axes": [{"field": "body.bulk_density", "values": [0.3, 0.6]}]}
JSON
# the particle figures: two packings, snapshots every 15 min (snapshot) and 10 min (velocity)
snapspec() { # NAME SNAPSHOT_EVERY END_H
  cat <<JSON
{"name": "$1", "base": {"planet": {"name": "earth"}, "encounter": {"q": 1.6, "v_inf": 6},
  "body": {"radius": 1000, "particle_radius": 250, "period": 4.3, "seed": 1},
  "material": {"mu_s": 0.2, "beta": 0.3},
  "run": {"end_after_periapse": $3, "end": "fixed", "series_every": 120, "snapshot_every": $2}},
 "axes": [{"name": "packing", "cases": [{"body.packing": "rcp"}, {"body.packing": "hcp"}]}]}
JSON
}
snapspec snapshot-t 900 1.5 > h.json
snapspec velocityevolution-t 600 1.6 > i.json
# three scattered points of a (q, V_inf) plane: the map draws three cells, not nine
spec2 scattered-t '{"name": "p", "cases": [{"encounter.q": 1.2, "encounter.v_inf": 1}, {"encounter.q": 1.6, "encounter.v_inf": 6}, {"encounter.q": 2.0, "encounter.v_inf": 12}]}' > g.json
for f in a b c d e f g h i; do "$RUBBLE" init $f.json --db r.db > /dev/null; done
"$RUBBLE" run --db r.db --workers 2 --worker "$REAL_WORKER" > /dev/null 2>&1
eq "every job done" "$(q1 r.db "select count(*) from jobs where state != 'done'")" 0
check "series rows stored for every done job" test "$(q1 r.db "select count(distinct job_id) from series")" -eq "$(q1 r.db "select count(*) from jobs")"
eq "the bound particles' series (schema 8) for every done job" "$(q1 r.db "select count(distinct job_id) from series where bound_eps is not null")" "$(q1 r.db "select count(*) from jobs")"
eq "progenitor and CPU time recorded" "$(q1 r.db "select count(*) from results where progenitor_eps is null or cpu_s is null")" 0
check "n_particles filled from the result for a spec with a particle radius" test "$(q1 r.db "select count(*) from outcomes where campaign = 'frictioneffect-t' and n_particles = 19")" -eq 4
"$RUBBLE" map --db r.db --campaign scattered-t -o s.png --json > s.json
eq "map of three scattered points: three cells" "$(grep -o '"points":[0-9]*' s.json)" '"points":3'
"$RUBBLE" report --db r.db -o out > report.out
check "report ran" grep -q 'report.md: 13 figures (13 drawn) from 9 campaigns' report.out
# sizes from the layouts: map 4 panels a row (4 * 360 + 20) x (60 + rows * 266 + 74);
# plots cols * 630 + 20 by 40 + rows * 290 + 34
while read -r base w h; do
  check "$base.png: a PNG of $w x $h" "$PNG_CHECK" "out/$base.png" "$w" "$h"
  check "$base.svg written" grep -q '<svg' "out/$base.svg"
  check "report.md names $base" grep -q "(${base}.png)" out/report.md
done <<'LIST'
map_frictioneffect-t 1460 400
map_scattered-t 1460 400
spin_path_spin_path-t 650 364
fragment_mass_rollingfrictionv2v3-t 1280 364
pd_speed_pd_speed-t 650 364
series_tidalprocess_vinf5-t 650 944
sl9_counts_sl9-t 1280 364
sl9_snapshots_sl9-t 1280 364
lr_distribution 1280 364
series_snapshot-t 1280 944
snapshots_snapshot-t 3170 654
series_velocityevolution-t 1280 944
velocity_velocityevolution-t 1280 1234
LIST
eq "report.md lists every figure" "$(grep -c '^## Figure' out/report.md)" 13
eq "every figure says its runs and numerics" "$(grep -c '^- numerics: h = ' out/report.md)" 12
check "the snapshot figure found every run's snapshots" bash -c "grep -A12 'snapshots_snapshot-t.png' out/report.md | grep -q '^- missing: nothing'"
check "the velocity figure found every run's snapshots" bash -c "grep -A12 'velocity_velocityevolution-t.png' out/report.md | grep -q '^- missing: nothing'"
# without the run folders (another host): the particle figures say so, the rest is drawn
mkdir -p elsewhere && cp r.db elsewhere/
"$RUBBLE" report --db elsewhere/r.db --campaign snapshot-t --campaign velocityevolution-t -o away > /dev/null
check "runs not on this host: the snapshot figure says so" grep -q 'no snapshot on this host' away/report.md
check "runs not on this host: still a PNG of the same size" "$PNG_CHECK" away/snapshots_snapshot-t.png 3170 654
check "the time series are drawn for the bound particles of every run" grep -q 'solid: the bound particles .* for 2 of 2 runs' out/report.md
check "the map states each row's d_limit" grep -q 'row 1: d_limit = ' out/report.md
"$RUBBLE" report --db r.db --campaign pd_speed-t -o one > /dev/null
eq "--campaign: that campaign's figure only" "$(ls one/*.png | wc -l)" 1
check "an unknown campaign is an error" bash -c "! '$RUBBLE' report --db r.db --campaign nope -o x 2> err.txt && grep -q 'nope' err.txt"
finish
