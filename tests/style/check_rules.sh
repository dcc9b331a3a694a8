#!/usr/bin/env bash
# Rules of the house (docs/design.md section 2, STYLE.md), checked on the built libraries and the
# sources: one prefix per library, engine/ does no I/O, only db/ holds SQL.
# usage: check_rules.sh SOURCE_ROOT LIB:PREFIX [LIB:PREFIX ...]
set -u
root=$1; shift
. "$root/tests/common/tap.sh"
for spec in "$@"; do
  lib=${spec%%:*}; prefix=${spec##*:}
  [ -f "$lib" ] || continue
  # defined global symbols (T text, D/B data, R read-only) must carry the prefix;
  # ASan adds __odr_asan.* markers for exported data, which are not ours
  bad=$(nm -g --defined-only "$lib" 2>/dev/null | awk 'NF == 3 && $2 ~ /[TDBR]/ {print $3}' \
        | grep -v "^${prefix}" | grep -v "^__odr_asan" | sort -u)
  if [ -n "$bad" ]; then
    not_ok "$(basename "$lib") exports symbols without the ${prefix} prefix:"; sed 's/^/# /' <<< "$bad"
  else
    ok "$(basename "$lib") symbols all start with ${prefix}"
  fi
done
# engine/ never does I/O: no stdio streams, no file descriptors, no printing to the terminal
io=$(grep -nE '\b(fopen|fprintf|printf|puts|fputs|fwrite|fread|open|write|read|exit|abort)\s*\(' \
       "$root"/engine/*.c 2>/dev/null | grep -vE 'snprintf|vsnprintf' || true)
if [ -n "$io" ]; then not_ok "engine/ does I/O:"; sed 's/^/# /' <<< "$io"
else ok "engine/ does no I/O"; fi
# only db/ contains SQL text
sql=$(grep -lE '"[^"]*\b(SELECT|INSERT INTO|UPDATE [a-z_]+ SET|CREATE TABLE|DELETE FROM)\b' \
        "$root"/engine/*.c "$root"/worker/*.c "$root"/scheduler/*.c 2>/dev/null || true)
if [ -n "$sql" ]; then not_ok "SQL outside db/:"; sed 's/^/# /' <<< "$sql"
else ok "SQL only in db/"; fi
tap_done
