#!/usr/bin/env bash
# `meson install --destdir` gives a working tree: rubble and rubble-worker in bin/, the
# schemas in share/rubble/, libengine's headers in include/rubble/ with a pkg-config file.
# Then, from the installed copy only: every header compiles on its own, a program links
# against the library through pkg-config, and `rubble run` finds its worker beside itself
# (PATH holds no rubble-worker, RUBBLE_WORKER is unset) and runs a tiny campaign.
# usage: test_install.sh BUILD_DIR SOURCE_ROOT CC
set -u
build=$1 src=$2 cc=$3
T=$(mktemp -d "${TMPDIR:-/tmp}/rubble-install.XXXXXX")
trap 'rm -rf "$T"' EXIT
n=0 fails=0
ok() { n=$((n + 1)); echo "ok $n - $*"; }
not_ok() { n=$((n + 1)); echo "not ok $n - $*"; fails=$((fails + 1)); }
check() { # check DESCRIPTION COMMAND...: the command's output shown as TAP comments
  local d=$1; shift
  if "$@" > "$T/log" 2>&1; then ok "$d"; else not_ok "$d"; fi
  sed 's/^/# /' "$T/log"
}

D=$T/root
check "meson install --destdir" meson install -C "$build" --destdir "$D" --no-rebuild --quiet
bin=$(dirname "$(find "$D" -path '*/bin/rubble' -type f | head -1)")
prefix=$(dirname "$bin")
check "bin/rubble is installed" test -x "$bin/rubble"
check "bin/rubble-worker is installed" test -x "$bin/rubble-worker"
for f in job.schema.json result.schema.json campaign.schema.json schema.sql protocol.md; do
  check "share/rubble/$f is the source's" cmp -s "$prefix/share/rubble/$f" "$src/schemas/$f"
done
check "nothing but the two programs in bin/" test "$(ls "$bin" | tr '\n' ' ')" = "rubble rubble-worker "

inc=$prefix/include/rubble
hdrs=$(cd "$src/engine" && ls engine.h eng_*.h)
for h in $hdrs; do
  check "include/rubble/$h is installed" test -f "$inc/$h"
  printf '#include <rubble/%s>\nint main(void) { return 0; }\n' "$h" > "$T/one.c"
  check "<rubble/$h> compiles on its own" \
    "$cc" -std=gnu11 -Wall -Wextra -pedantic -Werror -fsyntax-only -I "$prefix/include" "$T/one.c"
done
pc=$(find "$D" -name rubble-engine.pc | head -1)
check "rubble-engine.pc is installed" test -f "$pc"
export PKG_CONFIG_PATH=$(dirname "$pc") PKG_CONFIG_SYSROOT_DIR=$D
cat > "$T/use.c" <<'C'
#include <rubble/engine.h>
#include <stdio.h>
int main(void) { /* the paper's material must pass the engine's own check */
  eng_material m;
  eng_material_default(&m);
  char err[200];
  if (eng_material_check(&m, err, sizeof err) != ENG_OK) return 1;
  printf("%s %.3g\n", eng_status_name(ENG_OK), m.k_n);
  return 0;
}
C
flags=$(pkg-config --cflags --libs rubble-engine)
check "a program links through pkg-config ($flags)" "$cc" -std=gnu11 "$T/use.c" -o "$T/use" $flags
check "and runs" test "$("$T/use")" = "ok 3.9e+09"

# the installed rubble, from an unrelated directory, PATH without any rubble-worker
mkdir -p "$T/camp" && cd "$T/camp"
cat > c.json <<'JSON'
{"name": "inst",
 "base": {"planet": {"name": "earth"},
          "body": {"packing": "hcp", "radius": 1000, "particle_radius": 250, "period": 4.3, "seed": 1},
          "run": {"end_after_periapse": 0.05}},
 "axes": [{"field": "encounter.q", "values": [2.0]},
          {"field": "encounter.v_inf", "values": [10], "unit": "km/s"}]}
JSON
unset RUBBLE_WORKER
P=/usr/bin:/bin
check "installed rubble init" env PATH=$P "$bin/rubble" init c.json --db c.db
check "installed rubble run finds bin/rubble-worker" env PATH=$P "$bin/rubble" run --db c.db --workers 1
check "the job is done" test "$(sqlite3 c.db "select state from jobs")" = done
# the same binary alone in a folder finds no worker: the one above was found beside it
mkdir -p "$T/alone" && cp "$bin/rubble" "$T/alone/"
env PATH=$P "$T/alone/rubble" run --db c.db --workers 1 2> alone.err
check "rubble alone in a folder finds no worker" grep -q "no rubble-worker found" alone.err
echo "1..$n"
exit $((fails > 0))
