#!/usr/bin/env bash
# Skips (docs/design.md 3.7) through the worker, each recorded in the result's settings:
# - numerics.approach_f: the body rides the orbit rigidly from 10 R_E to where the tide
#   reaches f = 0.1 of its surface gravity (d = r (2 M_p/(f M_b))^(1/3) ~ 4.2 R_E for this
#   6e12 kg, 1.07 km body), then full SSDEM. Same step count as the full run (the skip
#   advances the step counter), skips = ["approach_rigid"], and the outcome within the
#   accuracy-benchmark tolerance (|d eps| <= 0.02, |dP/P0| <= 0.02) of the full run: the neglected
#   tidal torque changes the spin by <~ (3/4) f (w_b/w)^2 (B-A)/C, under 1e-2 here.
# - run.end = settled: ends before the cap with end_criterion = settled; SIGTERM + resume
#   of such a run is bit-identical (the tracker travels in the checkpoint).
# - numerics.departure_f: rigid departure to the fixed end; same steps and end time as the
#   full run, outcome within the tolerance, SIGTERM + resume bit-identical.
# - numerics.accuracy = reference is the paper-faithful computation: h = t_c/50, theta 0.3,
#   gravity every step, no skips; a skip or another value given with it is refused.
# Each job pins the knobs it does not test (the defaults skip too: K = 20, f = 0.01, the
# departure at 0.01).
. "$(dirname "$0")/common.sh"
ap_job() { # ID NUMERICS
  echo "{\"id\":\"$1\",\"encounter\":{\"q\":1.6,\"v_inf\":6,\"start_distance\":10},\"body\":{\"packing\":\"hcp\",\"particle_radius\":200},\"numerics\":{$2},\"run\":{\"end_after_periapse\":0.02},\"output\":{\"dir\":\"$T/runs\"}}"
}
ap_job full '"approach_f":0,"gravity_every":1' > "$T/full.json"
ap_job skip '"approach_f":0.1,"gravity_every":1' > "$T/skip.json"
ap_job ref '"accuracy":"reference"' > "$T/ref.json"
ap_job full50 '"steps_per_contact":50,"theta":0.3,"gravity_every":1,"approach_f":0' > "$T/full50.json"
ap_job refskip '"approach_f":0.1,"accuracy":"reference"' > "$T/refskip.json"
for j in full skip ref full50 refskip; do "$W" run "$T/$j.json" > "$T/out_$j" 2> "$T/err_$j"; done
check "approach: skips = [\"approach_rigid\"]" [ "$("$J" get "$T/out_skip" result settings.skips)" = '["approach_rigid"]' ]
check "approach: steps skipped > 0, stderr says so" bash -c "[ \$('$J' get '$T/out_skip' result settings.approach_skipped_steps) -gt 0 ] && grep -q 'approach as a rigid rotator' '$T/err_skip'"
check "approach: same step count as the full run" [ "$("$J" get "$T/out_skip" result steps)" = "$("$J" get "$T/out_full" result steps)" ]
close() { # KEY TOL
  awk -v a="$("$J" get "$T/out_skip" result "$1")" -v b="$("$J" get "$T/out_full" result "$1")" -v t="$2" \
    'BEGIN { d = a - b; if (d < 0) d = -d; print "  " a " vs " b; exit !(d <= t) }'
}
check "approach: eps_lr within 0.02 of the full run" close eps_lr 0.02
check "approach: P_lr/P0 within 0.02 of the full run" close p_lr_over_p0 0.02
check "approach: M_lr/M0 within 0.02" close m_lr_over_m0 0.02
check "reference: no skips" bash -c "[ \$('$J' get '$T/out_ref' result settings.skips) = '[]' ] && [ \$('$J' get '$T/out_ref' result settings.approach_skipped_steps) = 0 ]"
check "reference: the final state of h = t_c/50, theta 0.3, K 1, no skips" [ "$("$J" get "$T/out_ref" result final_state_hash)" = "$("$J" get "$T/out_full50" result final_state_hash)" ]
check "reference with approach_f: refused, naming the field" grep -qF 'numerics.approach_f: must be 0 with accuracy' "$T/out_refskip"
ap_job refdep '"departure_f":0.01,"accuracy":"reference"' > "$T/refdep.json"
"$W" run "$T/refdep.json" > "$T/out_refdep" 2> /dev/null
check "reference with departure_f: refused, naming the field" grep -qF 'numerics.departure_f: must be 0 with accuracy' "$T/out_refdep"

se_job() {
  echo "{\"id\":\"$1\",\"encounter\":{\"q\":1.6,\"v_inf\":6,\"start_distance\":2.0},\"body\":{\"packing\":\"hcp\",\"particle_radius\":200},\"numerics\":{\"approach_f\":0,\"departure_f\":0,\"gravity_every\":1},\"run\":{\"end_after_periapse\":5,\"end\":\"settled\",\"settle_window\":600,\"settle_min_after_periapse\":0.1,\"series_every\":60,\"checkpoint_every\":0.1},\"output\":{\"dir\":\"$T/runs\"}}"
}
se_job se1 > "$T/se1.json"
"$W" run "$T/se1.json" > "$T/out_se1" 2> /dev/null
tend=$("$J" get "$T/out_se1" result t_end_s); tp=$("$J" get "$T/out_se1" result settings.t_peri_s)
check "settled: end_criterion = settled, skips = [\"settled_end\"]" bash -c "[ \$('$J' get '$T/out_se1' result settings.end_criterion) = settled ] && [ \$('$J' get '$T/out_se1' result settings.skips) = '[\"settled_end\"]' ]"
check "settled: ended at t = $tend s, before the cap t_peri + 5 h = $tp + 18000 s" awk -v a="$tend" -v b="$tp" 'BEGIN { exit !(a < b + 18000) }'
se_job se2 > "$T/se2.json"
"$W" run "$T/se2.json" > /dev/null 2>&1 &
pid=$!
wait_for "$T/runs/se2/checkpoint.h5.prev" 20
kill -TERM $pid; wait $pid
"$W" run "$T/se2.json" > "$T/out_se2" 2> "$T/err_se2"
# a cap (0.02 h) before settle_min_after_periapse (4 h): nothing for the settled end to
# cut, the run ends at the cap as a fixed end
echo "{\"id\":\"se3\",\"encounter\":{\"q\":1.6,\"v_inf\":6,\"start_distance\":2.0},\"body\":{\"packing\":\"hcp\",\"particle_radius\":200},\"numerics\":{\"departure_f\":0},\"run\":{\"end_after_periapse\":0.02,\"end\":\"settled\"},\"output\":{\"dir\":\"$T/runs\"}}" > "$T/se3.json"
"$W" run "$T/se3.json" > "$T/out_se3" 2> /dev/null
check "settled with a cap before settle_min: runs to the cap, end_criterion fixed" [ "$("$J" get "$T/out_se3" result settings.end_criterion)" = fixed_time_after_periapse ]
# numerics.departure_f: once the remnant is quiet and the tide below f = 0.01 (~7 R_E
# here), the body rides to the fixed end (8 h) as a rigid body; same step count and end
# time as the full run, and the outcome within the accuracy-benchmark tolerance of it (it deforms
# only: a rigid body's eps is exact, its P swings by the wobble it carries)
de_job() { # ID DEPARTURE_F
  echo "{\"id\":\"$1\",\"encounter\":{\"q\":1.6,\"v_inf\":6,\"start_distance\":2.0},\"body\":{\"packing\":\"hcp\",\"particle_radius\":200},\"numerics\":{\"approach_f\":0,\"gravity_every\":1,\"departure_f\":$2},\"run\":{\"end_after_periapse\":8,\"end\":\"fixed\",\"settle_window\":600,\"settle_min_after_periapse\":0.1,\"series_every\":60,\"checkpoint_every\":0.1},\"output\":{\"dir\":\"$T/runs\"}}"
}
de_job de0 0 > "$T/de0.json"
de_job de1 0.01 > "$T/de1.json"
de_job de2 0.01 > "$T/de2.json"
"$W" run "$T/de0.json" > "$T/out_de0" 2> /dev/null
"$W" run "$T/de1.json" > "$T/out_de1" 2> "$T/err_de1"
check "departure: skips = [\"departure_rigid\"], end_criterion departure_rigid_to_cap, stderr says so" bash -c "[ \$('$J' get '$T/out_de1' result settings.skips) = '[\"departure_rigid\"]' ] && [ \$('$J' get '$T/out_de1' result settings.end_criterion) = departure_rigid_to_cap ] && grep -q 'departure as rigid bodies' '$T/err_de1'"
check "departure: steps skipped > 0, same step count as the full run" bash -c "[ \$('$J' get '$T/out_de1' result settings.departure_skipped_steps) -gt 0 ] && [ \$('$J' get '$T/out_de1' result steps) = \$('$J' get '$T/out_de0' result steps) ]"
dclose() { # KEY TOL
  awk -v a="$("$J" get "$T/out_de1" result "$1")" -v b="$("$J" get "$T/out_de0" result "$1")" -v t="$2" \
    'BEGIN { d = a - b; if (d < 0) d = -d; print "  " a " vs " b; exit !(d <= t) }'
}
check "departure: ends at the full run's t_end (1e-6 s)" dclose t_end_s 1e-6
check "departure: M_lr/M0 within 0.02 of the full run" dclose m_lr_over_m0 0.02
check "departure: eps_lr within 0.02 of the full run" dclose eps_lr 0.02
check "departure: P_lr/P0 within 0.02 of the full run" dclose p_lr_over_p0 0.02
"$W" run "$T/de2.json" > /dev/null 2>&1 &
pid=$!
wait_for "$T/runs/de2/checkpoint.h5.prev" 20
kill -TERM $pid; wait $pid
"$W" run "$T/de2.json" > "$T/out_de2" 2> "$T/err_de2"
check "departure: SIGTERM + resume bit-identical to the uninterrupted run" bash -c "grep -q 'resuming from' '$T/err_de2' && [ \$('$J' get '$T/out_de2' result final_state_hash) = \$('$J' get '$T/out_de1' result final_state_hash) ]"
check "settled: SIGTERM + resume bit-identical (tracker checkpointed)" bash -c "grep -q 'resuming from' '$T/err_se2' && [ \$('$J' get '$T/out_se2' result final_state_hash) = \$('$J' get '$T/out_se1' result final_state_hash) ] && [ \$('$J' get '$T/out_se2' result t_end_s) = '$tend' ]"
done_tests
