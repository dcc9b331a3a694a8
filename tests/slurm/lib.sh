# Shared by the slurm suite: the scheduler tests' helpers plus a private single-node Slurm
# (cluster.sh) under the scratch directory, stopped when the test exits, even on failure.
# Exit 77 (skipped, with the reason) when it cannot run here (not root, no Slurm).
CLUSTER=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/cluster.sh
. "$(dirname "$CLUSTER")/../scheduler/lib.sh"
trap '"$CLUSTER" down "$T/cluster"; rm -rf "$T"' EXIT
trap 'exit 143' TERM INT # a timed-out test still stops its cluster
"$CLUSTER" up "$T/cluster" || exit $?
export SLURM_CONF=$T/cluster/slurm.conf
# until COMMAND... holds, at most $WAIT_S (60) seconds; non-zero if it never did
until_ok() {
  local i
  for i in $(seq $((${WAIT_S:-60} * 10))); do "$@" && return 0; sleep 0.1; done
  return 1
}
# slurm_run DB [options]: the Slurm backend, polling fast
slurm_run() {
  local db=$1; shift
  "$RUBBLE" run --db "$db" --backend slurm --poll 0.3 "$@"
}
# slurm_bg DB [options]: the same in the background, its pid in $pid (for kill -INT)
slurm_bg() {
  local db=$1; shift
  "$RUBBLE" run --db "$db" --backend slurm --poll 0.3 "$@" &
  pid=$!
}
