#!/usr/bin/env bash
# body.perturb_at = "tide" (schemas/job.schema.json): perturb_m is added at the first sync
# point after the orbit reaches 3 d_limit (here d_limit = 0.6 R_E: 1.8 R_E, crossed between
# the start at 2.0 R_E and periapse at 1.6 R_E). The run is bit for bit the unperturbed one
# up to that step and differs after it; "start" differs from the first snapshot on. A run
# stopped by max_wall over and over and resumed from its checkpoints applies it exactly
# once and ends bit-identical to the uninterrupted one.
. "$(dirname "$0")/common.sh"
pjob() { # ID BODY_EXTRA
  echo "{\"type\":\"job\",\"id\":\"$1\",\"encounter\":{\"q\":1.6,\"v_inf\":6,\"start_distance\":2.0,\"d_limit\":0.6},\"body\":{\"packing\":\"hcp\",\"particle_radius\":200,\"radius\":1000$2},\"run\":{\"end_after_periapse\":0.02,\"snapshot_every\":100},\"output\":{\"dir\":\"$T/runs\"}}"
}
state() { h5dump -d /Coordinates -d /Velocities -d /Spins "$1" | sed 1d | md5sum; }
snap_t() { h5dump -a /Header/Time "$1" | sed -n 's/^ *(0): //p'; }
pjob none '' > "$T/none.json"
pjob tide ',"perturb_m":1e-12,"perturb_at":"tide"' > "$T/tide.json"
pjob start ',"perturb_m":1e-12' > "$T/start.json"
for k in none tide start; do "$W" run "$T/$k.json" > "$T/$k.out" 2>> "$T/err"; done
check "tide: result validates" "$J" validate "$SRC/schemas/result.schema.json" "$T/tide.out" result
eq "tide: settings.perturbation.at" "$("$J" get "$T/tide.out" result settings.perturbation.at)" tide
step=$("$J" get "$T/tide.out" result settings.perturbation.step)
tp=$("$J" get "$T/tide.out" result settings.perturbation.t_s)
d=$("$J" get "$T/tide.out" result settings.perturbation.distance_m)
sync=$("$J" get "$T/tide.out" result settings.sync_interval)
check "tide: applied at a sync point after the start ($step, sync $sync)" \
  bash -c "[ '$step' -gt 0 ] && [ \$(( $step % $sync )) -eq 0 ]"
# 3 d_limit = 1.8 R_E = 1.1480e7 m; one sync interval later the body is a little closer
check "tide: applied just inside 3 d_limit (d = $d m)" \
  awk -v d="$d" 'BEGIN { exit !(d <= 3 * 0.6 * 6.378137e6 && d > 0.97 * 3 * 0.6 * 6.378137e6) }'
eq "none: nothing applied" "$("$J" get "$T/none.out" result settings.perturbation.step)" -1
eq "start: applied at step 0" "$("$J" get "$T/start.out" result settings.perturbation.step)" 0
before=0 after=0
for s in "$T"/runs/none/snap_*.h5; do
  b=$(basename "$s") t=$(snap_t "$s")
  same=no; [ "$(state "$s")" = "$(state "$T/runs/tide/$b")" ] && same=yes
  if awk -v t="$t" -v tp="$tp" 'BEGIN { exit !(t < tp) }'; then
    before=$((before + 1)); eq "tide: $b (t = $t s < $tp s) bit for bit the unperturbed" "$same" yes
  else
    after=$((after + 1)); eq "tide: $b (t = $t s >= $tp s) differs from the unperturbed" "$same" no
  fi
done
check "snapshots on both sides of the moment ($before before, $after after)" \
  bash -c "[ $before -ge 2 ] && [ $after -ge 2 ]"
check "start: the first snapshot after t = 0 differs already" \
  bash -c "[ '$(state "$T/runs/none/snap_0001.h5")' != '$(state "$T/runs/start/snap_0001.h5")' ]"
check "tide and start end in different states" bash -c \
  "[ '$("$J" get "$T/tide.out" result final_state_hash)' != '$("$J" get "$T/start.out" result final_state_hash)' ]"
# resumed == uninterrupted across the moment: attempts of max_wall 0.02 s, each resumed.
# The worker samples its stop requests every 50 ms, so the pair runs a finer pile (N ~ 640,
# ~0.3 s) that cannot finish in one attempt; the 200 m pile above takes ~0.05 s.
pjob tide ',"perturb_m":1e-12,"perturb_at":"tide"' | sed 's/"particle_radius":200/"particle_radius":100/; s/"id":"tide"/"id":"tidef"/' > "$T/tidef.json"
"$W" run "$T/tidef.json" > "$T/tidef.out" 2> "$T/tidef.err"
step=$("$J" get "$T/tidef.out" result settings.perturbation.step)
sed 's/"snapshot_every":100}/"snapshot_every":100,"checkpoint_every":0.01,"max_wall":0.02}/; s/"id":"tidef"/"id":"tidew"/' "$T/tidef.json" > "$T/tidew.json"
: > "$T/tidew.err"
for i in $(seq 1 400); do
  echo "attempt $i" >> "$T/tidew.err"
  "$W" run "$T/tidew.json" > "$T/tidew.out" 2>> "$T/tidew.err" && break
done
note "$(grep -E '^attempt|resuming|added' "$T/tidew.err" | sed 's/rubble-worker: job tidew: //' | tr '\n' ' ' | cut -c1-400)"
check "max_wall attempts finish ($i attempts)" [ "$("$J" count "$T/tidew.out" result)" = 1 ]
check "more than one attempt (the test stops and resumes)" [ "$i" -gt 1 ]
eq "perturbation applied exactly once over the attempts" "$(grep -c 'perturb_m = 1e-12 m added' "$T/tidew.err")" 1
check "resumed result bit-identical to the uninterrupted tide run" same_result "$T/tidef.out" "$T/tidew.out"
eq "the resumed result records the same moment" "$("$J" get "$T/tidew.out" result settings.perturbation.step)" "$step"
done_tests
