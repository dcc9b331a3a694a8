# Sourced by the worker's process-level tests. Arguments: RUBBLE_WORKER JTOOL SOURCE_ROOT.
set -u
W=$(realpath "$1") J=$(realpath "$2") SRC=$(realpath "$3")
T=$(mktemp -d /tmp/rubble-wtest-XXXXXX)
export RUBBLE_PACKINGS=$T/packings
trap 'rm -rf "$T"' EXIT
. "$SRC/tests/common/tap.sh" # check, eq, ok, not_ok, note, tap_done
fail() { not_ok "$@"; }
done_tests() { tap_done; }

# tiny_job ID [EXTRA_RUN_FIELDS]: ~60 HCP particles, a short hyperbolic flyby starting at
# 2 Earth radii (q = 1.6), ending 72 s after periapse: a fraction of a second of CPU.
tiny_job() {
  local id=$1 extra=${2:-}
  echo "{\"type\":\"job\",\"id\":\"$id\",\"encounter\":{\"q\":1.6,\"v_inf\":6,\"start_distance\":2.0},\"body\":{\"packing\":\"hcp\",\"particle_radius\":200,\"radius\":1000},\"run\":{\"end_after_periapse\":0.02$extra},\"output\":{\"dir\":\"$T/runs\"}}"
}

# ck_job ID: ~135 particles for ~5000 steps (about a second), checkpoints every 0.1 s
# of wall time, so that a kill mid-run finds checkpoints. It runs the reference numerics
# (the defaults' larger steps and skips would end it before a kill lands). The id is left out of the
# content, so every ID runs the same physics.
ck_job() {
  echo "{\"type\":\"job\",\"id\":\"$1\",\"encounter\":{\"q\":1.6,\"v_inf\":6,\"start_distance\":2.0},\"body\":{\"packing\":\"hcp\",\"particle_radius\":150,\"radius\":1000},\"numerics\":{\"accuracy\":\"reference\"},\"run\":{\"end_after_periapse\":0.1,\"checkpoint_every\":0.1},\"output\":{\"dir\":\"$T/runs\"}}"
}

# wait_for FILE [SECONDS]: until FILE exists (polls every 20 ms).
wait_for() {
  local i n=$(( ${2:-20} * 50 ))
  for ((i = 0; i < n; i++)); do [ -e "$1" ] && return 0; sleep 0.02; done
  return 1
}

# same_result A B: the result lines of two runs agree in every physical quantity (the series,
# the bound particles' columns included) and in
# the final state (bit for bit, final_state_hash); wall time and run bookkeeping may differ.
same_result() {
  local k a b
  for k in final_state_hash m_lr_over_m0 m_bound_over_m0 eps_lr alpha1 alpha2 a_m b_m c_m p_lr_h \
           omega_hat_lr rot_index_lr n_fragments n_clumps t_end_s steps max_overlap_frac fragments series; do
    a=$("$J" get "$1" result "$k"); b=$("$J" get "$2" result "$k")
    if [ "$a" != "$b" ]; then echo "  $k differs: $a vs $b"; return 1; fi
  done
}

# final_dump DIR: the particle datasets of the last snapshot, as text.
final_dump() {
  local last; last=$(ls "$1"/snap_*.h5 | sort | tail -1)
  h5dump -d /Coordinates -d /Velocities -d /Spins -d /ParticleIDs "$last" | sed 1d
}

# serve IN OUT ERR N: feeds the lines of IN to a serving worker and keeps its stdin open
# until N result/error lines have come back (EOF mid-job would checkpoint and exit 75),
# then closes stdin; returns the worker's exit code.
serve() {
  local fifo pid i rc
  fifo=$(mktemp -u "$T/fifo-XXXXXX"); mkfifo "$fifo"
  "$W" < "$fifo" > "$2" 2> "$3" &
  pid=$!
  exec 4> "$fifo"
  cat "$1" >&4
  for ((i = 0; i < 1500; i++)); do
    [ "$(grep -cE '"type":"(result|error)"' "$2")" -ge "$4" ] && break
    kill -0 $pid 2>/dev/null || break
    sleep 0.02
  done
  exec 4>&-
  wait $pid; rc=$?
  rm -f "$fifo"
  return $rc
}
