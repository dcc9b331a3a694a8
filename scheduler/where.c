/* --where parsing: NAME=VALUE, NAME=LO:HI (inclusive range), NAME=A,B,C (any of).
 * The value is only ever a value: libdb binds it, so SQL text in it matches nothing. */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sch.h"

const char *sch_column_name(const char *name)
{
  const sch_field *f = sch_field_find(name);
  if (f && f->column) return f->column;
  if (!strcmp(name, "N")) return "n_particles";
  if (!strcmp(name, "V_inf")) return "v_inf";
  return name;
}

static int is_number(const char *s)
{
  char *end;
  if (!*s) return 0;
  double x = strtod(s, &end);
  return *end == '\0' && isfinite(x);
}

int sch_where_add(sch_where *w, const char *arg, char *err, size_t errlen)
{
  if (w->n >= 64) {
    snprintf(err, errlen, "--where: at most 64 filters");
    return -1;
  }
  const char *eq = strchr(arg, '=');
  if (!eq || eq == arg) {
    snprintf(err, errlen, "--where %s: expected NAME=VALUE, NAME=LO:HI or NAME=A,B", arg);
    return -1;
  }
  char *s = strdup(arg);
  s[eq - arg] = '\0';
  char *val = s + (eq - arg) + 1;
  db_filter *f = &w->f[w->n];
  w->store[w->n] = s;
  f->column = sch_column_name(s);
  f->values = w->vals[w->n];
  if (!*val) {
    snprintf(err, errlen, "--where %s: empty value (give %s=VALUE, %s=LO:HI or %s=A,B)", arg, s, s,
             s);
    free(s);
    return -1;
  }
  /* a colon always means a range: no parameter or result value holds one */
  char *colon = strchr(val, ':');
  if (colon) {
    *colon = '\0';
    if (!is_number(val) || !is_number(colon + 1)) {
      snprintf(err, errlen, "--where %s: a range LO:HI needs two finite numbers, got '%s' and '%s'",
               arg, val, colon + 1);
      free(s);
      return -1;
    }
    f->kind = DB_F_RANGE;
    f->n = 2;
    w->vals[w->n][0] = val;
    w->vals[w->n][1] = colon + 1;
    w->n++;
    return 0;
  }
  f->kind = strchr(val, ',') ? DB_F_IN : DB_F_EQ;
  f->n = 0;
  for (char *p = val;;) {
    if (f->n >= 64) {
      snprintf(err, errlen, "--where %s: at most 64 values", arg);
      free(s);
      return -1;
    }
    char *comma = strchr(p, ',');
    if (comma) *comma = '\0';
    if (!*p) {
      snprintf(err, errlen, "--where %s: an empty value in the list A,B,...", arg);
      free(s);
      return -1;
    }
    w->vals[w->n][f->n++] = p;
    if (!comma) break;
    p = comma + 1;
  }
  w->n++;
  return 0;
}

void sch_where_free(sch_where *w)
{
  for (size_t i = 0; i < w->n; i++) free(w->store[i]);
  w->n = 0;
}
