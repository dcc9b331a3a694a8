# Sourced by tools/test.sh, tools/demo.sh and tools/bench.sh: installs the Debian packages
# rubble needs (only the missing ones) and configures/builds a build directory.
RUBBLE_PACKAGES="meson ninja-build pkg-config gcc libc6-dev libsqlite3-dev sqlite3 \
libuv1-dev libhdf5-dev hdf5-tools libcjson-dev libcairo2-dev libxxhash-dev libxml2-utils"

rubble_install() {
  local missing=() p
  for p in $RUBBLE_PACKAGES; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' \
      || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    echo "rubble: missing Debian packages: ${missing[*]}" >&2
    echo "install them as root with: apt-get update && apt-get install -y ${missing[*]}" >&2
    return 1
  fi
  echo "rubble: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq && apt-get install -y -qq "${missing[@]}" >/dev/null
}

# The slurm suite and benchmark run a private single-node Slurm (tests/slurm/cluster.sh):
# installed as root when missing; without them those tests skip (exit 77) and say why.
rubble_install_slurm() {
  local p missing=()
  for p in slurm-wlm munge; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  [ "$(id -u)" -eq 0 ] || { echo "rubble: not root: the slurm suite will be skipped" >&2; return 0; }
  echo "rubble: installing ${missing[*]} (for the slurm suite)" >&2
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null 2>&1 ||
    { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null 2>&1; } ||
    echo "rubble: cannot install ${missing[*]}: the slurm suite will be skipped" >&2
  return 0
}

# rubble_build DIR [meson options...]: configure DIR once (reused afterwards), then build.
rubble_build() {
  local dir=$1; shift
  if [ ! -f "$dir/build.ninja" ]; then
    meson setup "$dir" "$@" >/dev/null || { echo "rubble: meson setup $dir failed" >&2; return 1; }
  fi
  ninja -C "$dir" >/dev/null || { ninja -C "$dir"; return 1; }
}
