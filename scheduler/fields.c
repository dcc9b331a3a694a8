/* The job fields the scheduler knows, with the units a spec may write them in and their
 * outcomes columns: the table behind spec parsing, unit normalisation and the query
 * names. Types, ranges and enums are not here: they are the job schema's
 * (schemas/job.schema.json, embedded in libwrkjob), checked by its validator, so that a
 * field has one definition. */
#define _GNU_SOURCE
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sch.h"
#include "job.h"
#include "validate.h"

static const sch_unit u_m[] = {{"m", 1}, {"km", 1e3}, {"cm", 1e-2}, {NULL, 0}};
static const sch_unit u_km[] = {{"km", 1}, {"m", 1e-3}, {NULL, 0}};
static const sch_unit u_kg[] = {{"kg", 1}, {NULL, 0}};
static const sch_unit u_rp[] = {{"R_p", 1}, {"planet_radii", 1}, {NULL, 0}};
static const sch_unit u_kms[] = {{"km/s", 1}, {"m/s", 1e-3}, {NULL, 0}};
static const sch_unit u_h[] = {
    {"h", 1}, {"min", 1.0 / 60}, {"s", 1.0 / 3600}, {"d", 24}, {NULL, 0}};
static const sch_unit u_s[] = {{"s", 1},    {"ms", 1e-3}, {"min", 60},
                               {"h", 3600}, {"d", 86400}, {NULL, 0}};
static const sch_unit u_gcc[] = {
    {"g/cm^3", 1}, {"g/cm3", 1}, {"kg/m^3", 1e-3}, {"kg/m3", 1e-3}, {NULL, 0}};
static const sch_unit u_npm[] = {{"N/m", 1}, {"kN/m", 1e3}, {"MN/m", 1e6}, {NULL, 0}};

static const sch_field fields[] = {
    {"planet.name", SCH_ENUM, "", NULL, 1, "planet"},
    {"planet.mass", SCH_NUM, "kg", u_kg, 1, "planet_mass"},
    {"planet.radius", SCH_NUM, "km", u_km, 1, "planet_radius"},
    {"encounter.q", SCH_NUM, "R_p", u_rp, 1, "q"},
    {"encounter.v_inf", SCH_NUM, "km/s", u_kms, 1, "v_inf"},
    {"encounter.e", SCH_NUM, "", NULL, 1, "e"},
    {"encounter.d_limit", SCH_NUM, "R_p", u_rp, 1, "d_limit"},
    {"encounter.start_factor", SCH_NUM, "", NULL, 1, "start_factor"},
    {"encounter.start_distance", SCH_NUM, "R_p", u_rp, 1, "start_distance"},
    {"body.packing", SCH_ENUM, "", NULL, 1, "packing"},
    {"body.carve", SCH_ENUM, "", NULL, 1, "carve"},
    {"body.N", SCH_INT, "", NULL, 1, "n_particles"},
    {"body.particle_radius", SCH_NUM, "m", u_m, 1, "particle_radius"},
    {"body.radius", SCH_NUM, "m", u_m, 1, "body_radius"},
    {"body.particle_density", SCH_NUM, "g/cm^3", u_gcc, 1, "particle_density"},
    {"body.bulk_density", SCH_NUM, "g/cm^3", u_gcc, 1, "bulk_density"},
    {"body.period", SCH_NUM, "h", u_h, 1, "period"},
    {"body.spin_axis", SCH_SPIN, "", NULL, 1, NULL},
    {"body.spin_about", SCH_ENUM, "", NULL, 1, "spin_about"},
    {"body.seed", SCH_INT, "", NULL, 1, "seed"},
    {"body.perturb_m", SCH_NUM, "m", u_m, 1, "perturb_m"},
    {"body.perturb_at", SCH_ENUM, "", NULL, 1, NULL},
    {"material.preset", SCH_ENUM, "", NULL, 1, "preset"},
    {"material.k_n", SCH_NUM, "N/m", u_npm, 1, "k_n"},
    {"material.k_s", SCH_NUM, "N/m", u_npm, 1, "k_s"},
    {"material.eps_n", SCH_NUM, "", NULL, 1, "eps_n"},
    {"material.eps_s", SCH_NUM, "", NULL, 1, "eps_s"},
    {"material.mu_s", SCH_NUM, "", NULL, 1, "mu_s"},
    {"material.mu_r", SCH_NUM, "", NULL, 1, "mu_r"},
    {"material.mu_t", SCH_NUM, "", NULL, 1, "mu_t"},
    {"material.beta", SCH_NUM, "", NULL, 1, "beta"},
    {"numerics.h", SCH_NUM, "s", u_s, 1, "h"},
    {"numerics.steps_per_contact", SCH_NUM, "", NULL, 1, "steps_per_contact"},
    {"numerics.theta", SCH_NUM, "", NULL, 1, "theta"},
    {"numerics.gravity", SCH_ENUM, "", NULL, 1, "gravity"},
    {"numerics.gravity_every", SCH_INT, "", NULL, 1, "gravity_every"},
    {"numerics.skin", SCH_NUM, "m", u_m, 1, "skin"},
    {"numerics.threads", SCH_INT, "", NULL, 0, NULL}, /* same bits for any count */
    {"numerics.accuracy", SCH_ENUM, "", NULL, 1, "accuracy"},
    {"numerics.approach_f", SCH_NUM, "", NULL, 1, "approach_f"},
    {"numerics.approach_dlimit", SCH_NUM, "", NULL, 1, "approach_dlimit"},
    {"numerics.departure_f", SCH_NUM, "", NULL, 1, "departure_f"},
    {"run.end_after_periapse", SCH_NUM, "h", u_h, 1, "end_after_periapse"},
    {"run.snapshot_every", SCH_NUM, "s", u_s, 1, "snapshot_every"},
    {"run.series_every", SCH_NUM, "s", u_s, 1, NULL},
    {"run.end", SCH_ENUM, "", NULL, 1, "run_end"},
    {"run.settle_tol", SCH_NUM, "", NULL, 1, NULL},
    {"run.settle_window", SCH_NUM, "s", u_s, 1, NULL},
    {"run.settle_min_after_periapse", SCH_NUM, "h", u_h, 1, NULL},
    /* wall-clock knobs and the output place change no result: not part of the job id */
    {"run.checkpoint_every", SCH_NUM, "s", u_s, 0, NULL},
    {"run.max_wall", SCH_NUM, "s", u_s, 0, NULL},
    {"output.dir", SCH_STR, "", NULL, 0, NULL},
};
#define N_FIELDS (sizeof fields / sizeof fields[0])

const sch_field *sch_field_find(const char *path)
{
  for (size_t i = 0; i < N_FIELDS; i++)
    if (!strcmp(fields[i].path, path)) return &fields[i];
  return NULL;
}

int sch_field_is_group(const char *name)
{
  size_t n = strlen(name);
  for (size_t i = 0; i < N_FIELDS; i++)
    if (!strncmp(fields[i].path, name, n) && fields[i].path[n] == '.') return 1;
  return 0;
}

void sch_field_names(const char *group, char *out, size_t outlen)
{
  size_t n = group ? strlen(group) : 0, o = 0;
  out[0] = '\0';
  const char *last = "";
  for (size_t i = 0; i < N_FIELDS && o + 1 < outlen; i++) {
    const char *p = fields[i].path;
    if (group) {
      if (strncmp(p, group, n) || p[n] != '.') continue;
      o += (size_t)snprintf(out + o, outlen - o, "%s%s", o ? ", " : "", p + n + 1);
    } else {
      size_t g = (size_t)(strchr(p, '.') - p);
      if (!strncmp(last, p, g) && last[g] == '.') continue;
      o += (size_t)snprintf(out + o, outlen - o, "%s%.*s", o ? ", " : "", (int)g, p);
      last = p;
    }
  }
}

double sch_round12(double x)
{
  if (x == 0 || !isfinite(x)) return x == 0 ? 0.0 : x;
  char buf[40];
  snprintf(buf, sizeof buf, "%.12g", x);
  return strtod(buf, NULL);
}

static const sch_unit *find_unit(const sch_field *f, const char *name)
{
  for (const sch_unit *u = f->units; u && u->name; u++)
    if (!strcmp(u->name, name)) return u;
  return NULL;
}

static void unit_list(const sch_field *f, char *out, size_t outlen)
{
  size_t o = 0;
  out[0] = '\0';
  for (const sch_unit *u = f->units; u && u->name && o + 1 < outlen; u++)
    o += (size_t)snprintf(out + o, outlen - o, "%s%s", o ? ", " : "", u->name);
}

static int err_set(char *err, size_t errlen, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int err_set(char *err, size_t errlen, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, errlen, fmt, ap);
  va_end(ap);
  return -1;
}

/* "3 km/s" -> 3 and "km/s"; whitespace between is optional. */
static int split_quantity(const char *s, double *x, char *unit, size_t unitlen)
{
  char *end;
  *x = strtod(s, &end);
  if (end == s) return -1;
  while (isspace((unsigned char)*end)) end++;
  snprintf(unit, unitlen, "%s", end);
  return 0;
}

/* Converts a number in unit_given (NULL/"": the field's unit) to the field's unit. */
static int convert(const sch_field *f, double *x, const char *unit_given, const char *where,
                   char *err, size_t errlen)
{
  char units[160];
  if (!isfinite(*x)) return err_set(err, errlen, "%s: must be a finite number, got %g", where, *x);
  if (unit_given && *unit_given) {
    const sch_unit *u = find_unit(f, unit_given);
    if (!u) {
      unit_list(f, units, sizeof units);
      if (f->units)
        return err_set(err, errlen, "%s: unit '%s' is not a unit of %s (expected one of: %s)",
                       where, unit_given, f->path, units);
      return err_set(err, errlen, "%s: %s is dimensionless, got unit '%s'", where, f->path,
                     unit_given);
    }
    if (u->factor != 1) *x = sch_round12(*x * u->factor);
  }
  return 0;
}

int sch_field_number(const sch_field *f, const cJSON *v, const char *axis_unit, const char *where,
                     double *x, char *err, size_t errlen)
{
  char unit[64];
  if (cJSON_IsNumber(v)) {
    *x = v->valuedouble;
    return convert(f, x, axis_unit, where, err, errlen);
  }
  if (cJSON_IsString(v)) {
    if (split_quantity(v->valuestring, x, unit, sizeof unit))
      return err_set(err, errlen, "%s: expected a number%s%s, got \"%s\"", where,
                     f->units ? " or \"<number> <unit>\" in " : "", f->units ? f->unit : "",
                     v->valuestring);
    if (axis_unit && *unit && strcmp(axis_unit, unit))
      return err_set(err, errlen, "%s: unit '%s' differs from the axis unit '%s'", where, unit,
                     axis_unit);
    return convert(f, x, *unit ? unit : axis_unit, where, err, errlen);
  }
  return err_set(err, errlen, "%s: expected a number%s%s", where, *f->unit ? " in " : "", f->unit);
}

const cJSON *sch_field_schema(const char *path)
{
  const char *dot = strchr(path, '.');
  if (!dot) return NULL;
  char group[64];
  snprintf(group, sizeof group, "%.*s", (int)(dot - path), path);
  const cJSON *props = cJSON_GetObjectItemCaseSensitive(wrk_job_schema(), "properties");
  const cJSON *g = cJSON_GetObjectItemCaseSensitive(props, group);
  return cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(g, "properties"),
                                          dot + 1);
}

/* v against the field's schema: "where: path reason (in unit)". */
static int schema_check(const sch_field *f, const cJSON *v, const char *where, char *err,
                        size_t errlen)
{
  const cJSON *fs = sch_field_schema(f->path);
  if (!fs) return err_set(err, errlen, "%s: %s is not in the job schema", where, f->path);
  wrk_errlist e;
  wrk_errlist_init(&e);
  int rc = 0;
  if (wrk_schema_validate(fs, v, &e) > 0) {
    char *m = wrk_errlist_message(&e);
    rc = err_set(err, errlen, "%s: %s %s%s%s%s", where, f->path, m ? m : "is invalid",
                 *f->unit ? " (in " : "", f->unit, *f->unit ? ")" : "");
    free(m);
  }
  wrk_errlist_free(&e);
  return rc;
}

int sch_field_check(const sch_field *f, double x, const char *where, char *err, size_t errlen)
{
  cJSON *v = cJSON_CreateNumber(x);
  int rc = v ? schema_check(f, v, where, err, errlen) : err_set(err, errlen, "out of memory");
  cJSON_Delete(v);
  return rc;
}

cJSON *sch_field_value(const sch_field *f, const cJSON *v, const char *axis_unit, const char *where,
                       char *err, size_t errlen)
{
  double x;
  switch (f->kind) {
  case SCH_NUM:
  case SCH_INT:
    if (sch_field_number(f, v, axis_unit, where, &x, err, errlen) ||
        sch_field_check(f, x, where, err, errlen))
      return NULL;
    return cJSON_CreateNumber(x == 0 ? 0.0 : x);
  case SCH_ENUM:
    if (axis_unit) {
      err_set(err, errlen, "%s: %s takes no unit, got '%s'", where, f->path, axis_unit);
      return NULL;
    }
    if (schema_check(f, v, where, err, errlen)) return NULL;
    return cJSON_Duplicate(v, 1);
  case SCH_STR:
    if (schema_check(f, v, where, err, errlen)) return NULL;
    return cJSON_CreateString(v->valuestring);
  case SCH_SPIN:
    if (cJSON_IsString(v) && !strcmp(v->valuestring, "prograde"))
      return cJSON_CreateString("prograde");
    if (cJSON_IsArray(v) && cJSON_GetArraySize(v) == 3) {
      double a[3], n2 = 0;
      for (int i = 0; i < 3; i++) {
        const cJSON *c = cJSON_GetArrayItem(v, i);
        if (!cJSON_IsNumber(c) || !isfinite(c->valuedouble)) {
          err_set(err, errlen, "%s[%d]: expected a finite number", where, i);
          return NULL;
        }
        a[i] = c->valuedouble;
        n2 += a[i] * a[i];
      }
      if (n2 == 0) {
        err_set(err, errlen, "%s: the spin axis must not be the zero vector", where);
        return NULL;
      }
      return cJSON_CreateDoubleArray(a, 3);
    }
    err_set(err, errlen, "%s: expected \"prograde\" or [x, y, z]", where);
    return NULL;
  }
  return NULL;
}
