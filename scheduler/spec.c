/* Campaign specs (schemas/campaign.schema.json): validation with JSON paths in every
 * message, then enumeration of the grid into canonical jobs. Nothing here touches the
 * database, so a bad spec leaves it as it was. */
#define _GNU_SOURCE
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sch.h"

#define MAX_POINTS 1000000
static size_t max_points = MAX_POINTS;

void sch_spec_set_max_points(size_t n) { max_points = n && n < MAX_POINTS ? n : MAX_POINTS; }
#define SCH_NAME_MAX 128 /* campaign name length */

static int fail(char *err, size_t errlen, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int fail(char *err, size_t errlen, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, errlen, fmt, ap);
  va_end(ap);
  return -1;
}

/* One value an axis point gives to one field. */
typedef struct assign {
  const sch_field *f;
  cJSON *v; /* normalised */
} assign;

/* One point of an axis: the fields it sets (one for a field axis, several for cases). */
typedef struct apoint {
  assign *as;
  size_t n;
} apoint;

typedef struct axis {
  apoint *pts;
  size_t n;
} axis;

static void axes_free(axis *ax, size_t na)
{
  for (size_t a = 0; a < na; a++) {
    for (size_t i = 0; i < ax[a].n; i++) {
      for (size_t k = 0; k < ax[a].pts[i].n; k++) cJSON_Delete(ax[a].pts[i].as[k].v);
      free(ax[a].pts[i].as);
    }
    free(ax[a].pts);
  }
  free(ax);
}

/* JSON has no NaN or Infinity; people write them anyway. Such bare tokens become strings
 * that start with NONFINITE (a control character no spec string may hold), so that
 * nonfinite_check can name their path instead of a string field taking "NaN" as text.
 * *nul gets the first "\u0000" escape inside a string (cJSON would cut the string there),
 * or NULL. */
#define NONFINITE '\x01'
static char *quote_nonfinite(const char *t, const char **nul)
{
  size_t n = strlen(t);
  char *o = malloc(9 * n + 1), *w = o;
  if (!o) return NULL;
  int in_str = 0;
  *nul = NULL;
  for (size_t i = 0; i < n;) {
    char c = t[i];
    if (in_str) {
      if (c == '\\' && !*nul && !strncmp(t + i + 1, "u0000", 5)) *nul = t + i;
      *w++ = c;
      if (c == '\\' && i + 1 < n)
        *w++ = t[++i];
      else if (c == '"')
        in_str = 0;
      i++;
      continue;
    }
    if (c == '"') in_str = 1;
    static const char *const toks[] = {"-Infinity", "Infinity", "-inf", "inf", "NaN", "nan", NULL};
    int hit = 0;
    for (const char *const *k = toks; *k && !hit; k++) {
      size_t l = strlen(*k);
      if (!strncmp(t + i, *k, l) && !isalnum((unsigned char)t[i + l]) &&
          (i == 0 || !isalnum((unsigned char)t[i - 1]))) {
        memcpy(w, "\"\\u0001", 7);
        w += 7;
        memcpy(w, *k, l);
        w += l;
        *w++ = '"';
        i += l;
        hit = 1;
      }
    }
    if (!hit) *w++ = t[i++];
  }
  *w = '\0';
  return o;
}

/* The first bare NaN or Infinity in the tree, by its JSON path. */
static int nonfinite_check(const cJSON *v, const char *where, char *err, size_t errlen)
{
  if (cJSON_IsString(v) && v->valuestring[0] == NONFINITE)
    return fail(err, errlen, "%s: must be a finite number, got %s (JSON has no NaN or Infinity)",
                *where ? where : "(top level)", v->valuestring + 1);
  int i = 0;
  for (const cJSON *c = v->child; c; c = c->next, i++) {
    char w[512];
    if (cJSON_IsArray(v))
      sch_snprintf(w, sizeof w, "%s[%d]", where, i);
    else
      sch_snprintf(w, sizeof w, "%s%s%s", where, *where ? "." : "", c->string);
    if (nonfinite_check(c, w, err, errlen)) return -1;
  }
  return 0;
}

static int syntax_error(const char *text, const char *source, const char *at, char *err,
                        size_t errlen)
{
  int line = 1, col = 1;
  for (const char *p = text; at && p < at && *p; p++) {
    if (*p == '\n') {
      line++;
      col = 1;
    } else {
      col++;
    }
  }
  char near[24] = "";
  if (at) snprintf(near, sizeof near, "%.20s", at);
  for (char *p = near; *p; p++)
    if (*p == '\n' || *p == '\r' || *p == '\t') *p = ' ';
  return fail(err, errlen, "%s:%d:%d: invalid JSON near '%s'", source, line, col, near);
}

static const char *const top_keys[] = {"name",  "description", "base",        "axes",    "replicas",
                                       "order", "retries",     "heartbeat_s", "$schema", NULL};

static int check_keys(const cJSON *o, const char *const *keys, const char *where, char *err,
                      size_t errlen)
{
  for (const cJSON *c = o->child; c; c = c->next) {
    int ok = 0;
    for (const char *const *k = keys; *k; k++) ok |= !strcmp(*k, c->string);
    if (!ok) {
      char list[256] = "";
      size_t n = 0;
      for (const char *const *k = keys; *k; k++)
        n += (size_t)snprintf(list + n, sizeof list - n, "%s%s", n ? ", " : "", *k);
      return fail(err, errlen, "%s%s%s: unknown field (known: %s)", where, *where ? "." : "",
                  c->string, list);
    }
  }
  return 0;
}

/* base: {group: {field: value}} with every field known; normalised into *out. */
static int parse_base(const cJSON *base, cJSON **out, char *err, size_t errlen)
{
  char where[256], names[512];
  *out = cJSON_CreateObject();
  if (!base) return 0;
  if (!cJSON_IsObject(base)) return fail(err, errlen, "base: expected an object of job fields");
  for (const cJSON *g = base->child; g; g = g->next) {
    if (!sch_field_is_group(g->string)) {
      sch_field_names(NULL, names, sizeof names);
      return fail(err, errlen, "base.%s: unknown field (known: %s)", g->string, names);
    }
    if (!cJSON_IsObject(g)) return fail(err, errlen, "base.%s: expected an object", g->string);
    cJSON *og = cJSON_AddObjectToObject(*out, g->string);
    for (const cJSON *f = g->child; f; f = f->next) {
      char path[256];
      snprintf(path, sizeof path, "%s.%s", g->string, f->string);
      sch_snprintf(where, sizeof where, "base.%s", path);
      const sch_field *fd = sch_field_find(path);
      if (!fd) {
        sch_field_names(g->string, names, sizeof names);
        return fail(err, errlen, "%s: unknown field (known in %s: %s)", where, g->string, names);
      }
      cJSON *v = sch_field_value(fd, f, NULL, where, err, errlen);
      if (!v) return -1;
      cJSON_AddItemToObject(og, f->string, v);
    }
  }
  return 0;
}

static const sch_field *axis_field(const cJSON *f, const char *where, char *err, size_t errlen)
{
  char names[512];
  if (!cJSON_IsString(f)) {
    fail(err, errlen, "%s: expected a job field path such as \"encounter.q\"", where);
    return NULL;
  }
  const sch_field *fd = sch_field_find(f->valuestring);
  if (!fd) {
    const char *dot = strchr(f->valuestring, '.');
    char group[64];
    snprintf(group, sizeof group, "%.*s", dot ? (int)(dot - f->valuestring) : 0, f->valuestring);
    if (dot && sch_field_is_group(group)) {
      sch_field_names(group, names, sizeof names);
      fail(err, errlen, "%s: unknown field '%s' (known in %s: %s)", where, f->valuestring, group,
           names);
    } else {
      sch_field_names(NULL, names, sizeof names);
      fail(err, errlen, "%s: unknown field '%s' (a path GROUP.FIELD, groups: %s)", where,
           f->valuestring, names);
    }
  }
  return fd;
}

static int value_cmp_num(const void *a, const void *b)
{
  double x = ((const apoint *)a)->as[0].v->valuedouble,
         y = ((const apoint *)b)->as[0].v->valuedouble;
  return (x > y) - (x < y);
}

static int value_cmp_str(const void *a, const void *b)
{
  return strcmp(((const apoint *)a)->as[0].v->valuestring,
                ((const apoint *)b)->as[0].v->valuestring);
}

static int add_point(axis *ax, const sch_field *f, cJSON *v)
{
  apoint *np = realloc(ax->pts, (ax->n + 1) * sizeof *np);
  if (!np) return -1;
  ax->pts = np;
  ax->pts[ax->n].as = malloc(sizeof(assign));
  if (!ax->pts[ax->n].as) return -1;
  ax->pts[ax->n].as[0].f = f;
  ax->pts[ax->n].as[0].v = v;
  ax->pts[ax->n].n = 1;
  ax->n++;
  return 0;
}

static int parse_range(const cJSON *r, const sch_field *f, const char *unit, const char *where,
                       axis *ax, char *err, size_t errlen)
{
  static const char *const keys[] = {"start", "stop", "step", NULL};
  char w[300];
  double x[3];
  if (!cJSON_IsObject(r))
    return fail(err, errlen, "%s: expected {\"start\", \"stop\", \"step\"}", where);
  if (check_keys(r, keys, where, err, errlen)) return -1;
  for (int i = 0; i < 3; i++) {
    sch_snprintf(w, sizeof w, "%s.%s", where, keys[i]);
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(r, keys[i]);
    if (!v) return fail(err, errlen, "%s: missing", w);
    if (sch_field_number(f, v, unit, w, &x[i], err, errlen)) return -1;
  }
  if (!(x[2] > 0)) return fail(err, errlen, "%s.step: must be > 0, got %.17g", where, x[2]);
  if (x[1] < x[0])
    return fail(err, errlen, "%s: empty axis: stop %.17g < start %.17g", where, x[1], x[0]);
  double span = (x[1] - x[0]) / x[2];
  if (span > (double)max_points)
    return fail(err, errlen, "%s: more than %zu values", where, max_points);
  /* inclusive of stop up to rounding: 1.1:2.5:0.2 has 8 values */
  size_t n = (size_t)floor(span + 1e-9) + 1;
  for (size_t i = 0; i < n; i++) {
    double v = sch_round12(x[0] + (double)i * x[2]);
    sch_snprintf(w, sizeof w, "%s (value %zu = %.12g)", where, i, v);
    if (sch_field_check(f, v, w, err, errlen)) return -1;
    if (add_point(ax, f, cJSON_CreateNumber(v))) return fail(err, errlen, "out of memory");
  }
  return 0;
}

typedef struct canon_pt {
  char *text; /* canonical text of the point's assignments */
  size_t idx;
} canon_pt;

static int canon_pt_cmp(const void *a, const void *b)
{
  const canon_pt *x = a, *y = b;
  int c = strcmp(x->text, y->text);
  return c ? c : (x->idx > y->idx) - (x->idx < y->idx);
}

/* Two entries of one axis that normalise to the same point (1.3 and 1.30) are an error:
 * sorted canonical texts, neighbours compared, O(n log n). */
static int dup_check(const axis *ax, const char *where, char *err, size_t errlen)
{
  canon_pt *c = calloc(ax->n + 1, sizeof *c);
  if (!c) return fail(err, errlen, "out of memory");
  for (size_t i = 0; i < ax->n; i++) {
    cJSON *o = cJSON_CreateObject();
    for (size_t k = 0; k < ax->pts[i].n; k++)
      cJSON_AddItemToObject(o, ax->pts[i].as[k].f->path, cJSON_Duplicate(ax->pts[i].as[k].v, 1));
    c[i].text = sch_canon_json(o);
    c[i].idx = i;
    cJSON_Delete(o);
  }
  qsort(c, ax->n, sizeof *c, canon_pt_cmp);
  int rc = 0;
  for (size_t i = 1; i < ax->n && !rc; i++)
    if (!strcmp(c[i].text, c[i - 1].text))
      rc = fail(err, errlen, "%s: entries %zu and %zu are the same point", where, c[i - 1].idx,
                c[i].idx);
  for (size_t i = 0; i < ax->n; i++) free(c[i].text);
  free(c);
  return rc;
}

static int parse_cases(const cJSON *cases, const char *where, axis *ax, char *err, size_t errlen)
{
  char w[300];
  if (!cJSON_IsArray(cases)) return fail(err, errlen, "%s: expected an array of objects", where);
  int i = 0;
  for (const cJSON *c = cases->child; c; c = c->next, i++) {
    sch_snprintf(w, sizeof w, "%s[%d]", where, i);
    if (!cJSON_IsObject(c) || !c->child)
      return fail(err, errlen, "%s: expected an object {\"group.field\": value, ...}", w);
    apoint p = {0};
    for (const cJSON *f = c->child; f; f = f->next) p.n++;
    p.as = calloc(p.n, sizeof *p.as);
    apoint *np = realloc(ax->pts, (ax->n + 1) * sizeof *np);
    if (!p.as || !np) return fail(err, errlen, "out of memory");
    ax->pts = np;
    ax->pts[ax->n++] = p;
    size_t k = 0;
    for (const cJSON *f = c->child; f; f = f->next, k++) {
      char fw[400];
      snprintf(fw, sizeof fw, "%s.%s", w, f->string);
      cJSON name = {0};
      name.type = cJSON_String;
      name.valuestring = f->string;
      const sch_field *fd = axis_field(&name, fw, err, errlen);
      if (!fd) return -1;
      cJSON *v = sch_field_value(fd, f, NULL, fw, err, errlen);
      if (!v) return -1;
      p.as[k].f = fd;
      p.as[k].v = v;
    }
    if (i > 0) {
      /* every case sets the same fields, so rows of the outcomes view line up */
      const apoint *first = &ax->pts[0];
      int same = first->n == p.n;
      for (size_t m = 0; same && m < p.n; m++) same = first->as[m].f == p.as[m].f;
      if (!same) return fail(err, errlen, "%s: sets other fields than %s[0]", w, where);
    }
  }
  if (i == 0) return fail(err, errlen, "%s: empty axis (give at least one case)", where);
  return 0;
}

static int parse_axis(const cJSON *a, const char *where, axis *ax, char *err, size_t errlen)
{
  static const char *const keys[] = {"field", "values", "range", "unit",
                                     "order", "cases",  "name",  NULL};
  char w[300];
  if (!cJSON_IsObject(a)) return fail(err, errlen, "%s: expected an object", where);
  if (check_keys(a, keys, where, err, errlen)) return -1;
  const cJSON *cases = cJSON_GetObjectItemCaseSensitive(a, "cases");
  const cJSON *field = cJSON_GetObjectItemCaseSensitive(a, "field");
  const cJSON *values = cJSON_GetObjectItemCaseSensitive(a, "values");
  const cJSON *range = cJSON_GetObjectItemCaseSensitive(a, "range");
  const cJSON *unit = cJSON_GetObjectItemCaseSensitive(a, "unit");
  const cJSON *order = cJSON_GetObjectItemCaseSensitive(a, "order");
  if (cases) {
    if (field || values || range || unit)
      return fail(err, errlen, "%s: a \"cases\" axis takes no field, values, range or unit", where);
    snprintf(w, sizeof w, "%s.cases", where);
    if (parse_cases(cases, w, ax, err, errlen)) return -1;
  } else {
    snprintf(w, sizeof w, "%s.field", where);
    if (!field) return fail(err, errlen, "%s: missing (or give \"cases\")", w);
    const sch_field *fd = axis_field(field, w, err, errlen);
    if (!fd) return -1;
    const char *u = NULL;
    if (unit) {
      snprintf(w, sizeof w, "%s.unit", where);
      if (!cJSON_IsString(unit)) return fail(err, errlen, "%s: expected a unit string", w);
      u = unit->valuestring;
      double one = 1;
      if (fd->kind != SCH_NUM && fd->kind != SCH_INT)
        return fail(err, errlen, "%s: %s takes no unit, got '%s'", w, fd->path, u);
      if (sch_field_number(fd, &(cJSON){.type = cJSON_Number, .valuedouble = one}, u, w, &one, err,
                           errlen))
        return -1;
    }
    if (!!values == !!range)
      return fail(err, errlen, "%s: give exactly one of \"values\" and \"range\"", where);
    if (values) {
      snprintf(w, sizeof w, "%s.values", where);
      if (!cJSON_IsArray(values)) return fail(err, errlen, "%s: expected an array", w);
      int i = 0;
      for (const cJSON *v = values->child; v; v = v->next, i++) {
        char vw[320];
        snprintf(vw, sizeof vw, "%s[%d]", w, i);
        cJSON *nv = sch_field_value(fd, v, u, vw, err, errlen);
        if (!nv) return -1;
        if (add_point(ax, fd, nv)) return fail(err, errlen, "out of memory");
      }
      if (i == 0) return fail(err, errlen, "%s: empty axis (give at least one value)", w);
    } else {
      snprintf(w, sizeof w, "%s.range", where);
      if (parse_range(range, fd, u, w, ax, err, errlen)) return -1;
    }
  }
  snprintf(w, sizeof w, "%s.%s", where, cases ? "cases" : values ? "values" : "range");
  if (dup_check(ax, w, err, errlen)) return -1;
  if (order) {
    snprintf(w, sizeof w, "%s.order", where);
    const char *o = cJSON_IsString(order) ? order->valuestring : "";
    int asc = !strcmp(o, "ascending"), desc = !strcmp(o, "descending"), given = !strcmp(o, "given"),
        rev = !strcmp(o, "reverse");
    if (!asc && !desc && !given && !rev)
      return fail(err, errlen,
                  "%s: expected \"given\", \"reverse\", \"ascending\" or \"descending\"", w);
    if ((asc || desc) && cases)
      return fail(err, errlen, "%s: a \"cases\" axis is ordered \"given\" or \"reverse\"", w);
    if (asc || desc)
      qsort(ax->pts, ax->n, sizeof *ax->pts,
            cJSON_IsNumber(ax->pts[0].as[0].v) ? value_cmp_num : value_cmp_str);
    if (desc || rev)
      for (size_t i = 0; i < ax->n / 2; i++) {
        apoint t = ax->pts[i];
        ax->pts[i] = ax->pts[ax->n - 1 - i];
        ax->pts[ax->n - 1 - i] = t;
      }
  }
  return 0;
}

/* Perturbation replicas: replica k (k = 0 .. count - 1) displaces particle 0 by
 * k * step metres (body.perturb_m) when the tide starts to act (body.perturb_at = "tide");
 * k = 0 sets neither, so it is the point's plain job (the same id as without replicas).
 * The default step, 1e-12 m, is about ten ulps of a coordinate of a 1-km body (the ulp of
 * 1000 m is 1.1e-13 m): a round-off-sized change whose effect on the outcome measures
 * how chaotic the encounter is, not a physical difference. */
#define SCH_PERTURB_STEP_M 1e-12

static int replicas_perturb(axis *ax, double count, const cJSON *step, char *err, size_t errlen)
{
  double dx = SCH_PERTURB_STEP_M;
  const sch_field *fm = sch_field_find("body.perturb_m"), *fa = sch_field_find("body.perturb_at");
  if (!fa)
    return fail(err, errlen,
                "replicas.vary: \"perturbation\" needs the job field body.perturb_at, which this "
                "build does not know");
  if (step) {
    if (sch_field_number(fm, step, NULL, "replicas.perturb_step", &dx, err, errlen)) return -1;
    if (!(dx > 0)) return fail(err, errlen, "replicas.perturb_step: must be > 0, got %.17g", dx);
  }
  for (double k = 0; k < count; k++) {
    apoint *np = realloc(ax->pts, (ax->n + 1) * sizeof *np);
    if (!np) return fail(err, errlen, "out of memory");
    ax->pts = np;
    apoint *p = &ax->pts[ax->n++];
    p->n = k > 0 ? 2 : 0;
    p->as = calloc(2, sizeof *p->as);
    if (!p->as) return fail(err, errlen, "out of memory");
    if (k == 0) continue;
    p->as[0].f = fm;
    p->as[0].v = cJSON_CreateNumber(sch_round12(k * dx));
    p->as[1].f = fa;
    p->as[1].v = cJSON_CreateString("tide");
    char w[64];
    snprintf(w, sizeof w, "replicas (replica %.0f: perturb_m = %.12g m)", k, k * dx);
    if (sch_field_check(fm, p->as[0].v->valuedouble, w, err, errlen)) return -1;
  }
  return 0;
}

/* replicas: count, or {count, vary, seed_start, perturb_step}; vary "seed" (default)
 * gives body.seed = seed_start + k, "perturbation" the displacements above. */
static int parse_replicas(const cJSON *r, const cJSON *base, axis *ax, char *err, size_t errlen)
{
  static const char *const keys[] = {"count", "vary", "seed_start", "perturb_step", NULL};
  double count, start = 1;
  const cJSON *c = r, *s = NULL, *vary = NULL, *step = NULL;
  if (cJSON_IsObject(r)) {
    if (check_keys(r, keys, "replicas", err, errlen)) return -1;
    c = cJSON_GetObjectItemCaseSensitive(r, "count");
    s = cJSON_GetObjectItemCaseSensitive(r, "seed_start");
    vary = cJSON_GetObjectItemCaseSensitive(r, "vary");
    step = cJSON_GetObjectItemCaseSensitive(r, "perturb_step");
  }
  if (!cJSON_IsNumber(c) || !isfinite(c->valuedouble) || c->valuedouble < 1 ||
      c->valuedouble != floor(c->valuedouble) || c->valuedouble > 10000)
    return fail(err, errlen, "replicas%s: expected an integer count in 1..10000",
                cJSON_IsObject(r) ? ".count" : "");
  count = c->valuedouble;
  int perturb = 0;
  if (vary) {
    const char *v = cJSON_IsString(vary) ? vary->valuestring : "";
    perturb = !strcmp(v, "perturbation");
    if (!perturb && strcmp(v, "seed"))
      return fail(err, errlen, "replicas.vary: expected \"seed\" or \"perturbation\"");
  }
  if (perturb && s) return fail(err, errlen, "replicas.seed_start: only with vary \"seed\"");
  if (!perturb && step)
    return fail(err, errlen, "replicas.perturb_step: only with vary \"perturbation\"");
  if (perturb) {
    const cJSON *b = cJSON_GetObjectItemCaseSensitive(base, "body");
    for (const char *const *k = (const char *const[]){"perturb_m", "perturb_at", NULL}; *k; k++)
      if (cJSON_GetObjectItemCaseSensitive(b, *k))
        return fail(err, errlen, "base.body.%s: set by replicas.vary \"perturbation\"", *k);
    return replicas_perturb(ax, count, step, err, errlen);
  }
  if (s) {
    if (!cJSON_IsNumber(s) || s->valuedouble < 0 || s->valuedouble != floor(s->valuedouble))
      return fail(err, errlen, "replicas.seed_start: expected an integer >= 0");
    start = s->valuedouble;
  }
  const sch_field *fd = sch_field_find("body.seed");
  for (double i = 0; i < count; i++)
    if (add_point(ax, fd, cJSON_CreateNumber(start + i))) return fail(err, errlen, "out of memory");
  return 0;
}

static void set_field(cJSON *job, const sch_field *f, const cJSON *v)
{
  char group[64];
  const char *dot = strchr(f->path, '.');
  snprintf(group, sizeof group, "%.*s", (int)(dot - f->path), f->path);
  cJSON *g = cJSON_GetObjectItemCaseSensitive(job, group);
  if (!g) g = cJSON_AddObjectToObject(job, group);
  if (cJSON_GetObjectItemCaseSensitive(g, dot + 1))
    cJSON_DeleteItemFromObjectCaseSensitive(g, dot + 1);
  cJSON_AddItemToObject(g, dot + 1, cJSON_Duplicate(v, 1));
}

/* The worker's validator on job k of n (sch_job_check): its message, with the job's
 * fields so that the axis point can be found. */
static int job_error(const cJSON *job, size_t k, size_t n, char *err, size_t errlen)
{
  char why[1024];
  if (sch_job_check(job, why, sizeof why) == 0) return 0;
  char *text = sch_canon_json(job);
  fail(err, errlen, "job %zu of %zu: %s (the job: %.400s)", k + 1, n, why, text ? text : "?");
  free(text);
  return -1;
}

static int enumerate(const cJSON *base, axis *ax, size_t na, int interleaved, sch_campaign *c,
                     char *err, size_t errlen)
{
  size_t n = 1;
  size_t *dims = calloc(na + 1, sizeof *dims);
  for (size_t a = 0; a < na; a++) {
    dims[a] = ax[a].n;
    if (n > max_points / ax[a].n) {
      free(dims);
      return fail(err, errlen, "axes: the grid has more than %zu points", max_points);
    }
    n *= ax[a].n;
  }
  size_t *idx = calloc(n * (na ? na : 1), sizeof *idx), *perm = calloc(n, sizeof *perm);
  c->points = calloc(n, sizeof *c->points);
  if (!idx || !perm || !c->points) abort();
  /* nested order: the first axis varies slowest */
  for (size_t p = 0; p < n; p++) {
    size_t r = p;
    for (size_t a = na; a-- > 0;) {
      idx[p * na + a] = r % dims[a];
      r /= dims[a];
    }
    perm[p] = p;
  }
  if (interleaved && na) sch_grid_interleave(n, na, idx, dims, perm);
  for (size_t k = 0; k < n; k++) {
    size_t p = perm[k];
    cJSON *job = cJSON_Duplicate(base, 1);
    for (size_t a = 0; a < na; a++) {
      const apoint *pt = &ax[a].pts[idx[p * na + a]];
      for (size_t m = 0; m < pt->n; m++) set_field(job, pt->as[m].f, pt->as[m].v);
    }
    if (job_error(job, k, n, err, errlen)) {
      c->n_points = k; /* the points before it hold their params: freed with the campaign */
      cJSON_Delete(job);
      free(dims);
      free(idx);
      free(perm);
      return -1;
    }
    sch_job_id(job, c->points[k].id);
    c->points[k].params = sch_canon_json(job);
    cJSON_Delete(job);
  }
  c->n_points = n;
  free(dims);
  free(idx);
  free(perm);
  return 0;
}

/* The view columns swept, in axis order, each once. */
static char *axes_columns(const axis *ax, size_t na)
{
  cJSON *arr = cJSON_CreateArray();
  for (size_t a = 0; a < na; a++)
    for (size_t m = 0; ax[a].n && m < ax[a].pts[ax[a].n - 1].n; m++) {
      const char *col = ax[a].pts[ax[a].n - 1].as[m].f->column;
      if (!col) continue;
      int seen = 0;
      for (const cJSON *x = arr->child; x; x = x->next) seen |= !strcmp(x->valuestring, col);
      if (!seen) cJSON_AddItemToArray(arr, cJSON_CreateString(col));
    }
  char *s = cJSON_PrintUnformatted(arr);
  cJSON_Delete(arr);
  return s;
}

/* A field set by two axes (or by an axis and the replicas) is an error; each axis is
 * judged by its last point (a perturbation replica axis' first point sets nothing). */
static int swept_twice(const axis *ax, size_t na, int reps, char *err, size_t errlen)
{
  for (size_t a = 0; a < na; a++)
    for (size_t b = 0; b < a; b++) {
      const apoint *pa = &ax[a].pts[ax[a].n - 1], *pb = &ax[b].pts[ax[b].n - 1];
      for (size_t m = 0; m < pa->n; m++)
        for (size_t k = 0; k < pb->n; k++) {
          if (pa->as[m].f != pb->as[k].f) continue;
          if (reps && a == na - 1)
            return fail(err, errlen, "replicas: %s is already swept by axes[%zu]",
                        pa->as[m].f->path, b);
          return fail(err, errlen, "axes[%zu]: %s is already swept by axes[%zu]", a,
                      pa->as[m].f->path, b);
        }
    }
  return 0;
}

static int parse_tree(const cJSON *root, sch_campaign *c, char *err, size_t errlen)
{
  char w[64];
  if (!cJSON_IsObject(root)) return fail(err, errlen, "(top level): expected a campaign object");
  if (check_keys(root, top_keys, "", err, errlen)) return -1;
  const cJSON *name = cJSON_GetObjectItemCaseSensitive(root, "name");
  if (!cJSON_IsString(name) || !*name->valuestring)
    return fail(err, errlen, "name: expected a non-empty string");
  for (const char *p = name->valuestring; *p; p++)
    if (!isalnum((unsigned char)*p) && !strchr("_.-", *p))
      return fail(err, errlen, "name: use letters, digits, '_', '.' and '-' only, got \"%s\"",
                  name->valuestring);
  if (name->valuestring[strspn(name->valuestring, ".")] == '\0')
    return fail(err, errlen, "name: \"%s\" is not a name (give at least one letter or digit)",
                name->valuestring);
  if (strlen(name->valuestring) > SCH_NAME_MAX)
    return fail(err, errlen, "name: at most %d characters, got %zu", SCH_NAME_MAX,
                strlen(name->valuestring));
  const cJSON *desc = cJSON_GetObjectItemCaseSensitive(root, "description");
  if (desc && !cJSON_IsString(desc)) return fail(err, errlen, "description: expected a string");
  const cJSON *ret = cJSON_GetObjectItemCaseSensitive(root, "retries");
  c->retries = 2;
  if (ret) {
    if (!cJSON_IsNumber(ret) || ret->valuedouble < 0 || ret->valuedouble > 100 ||
        ret->valuedouble != floor(ret->valuedouble))
      return fail(err, errlen, "retries: expected an integer in 0..100");
    c->retries = ret->valueint;
  }
  const cJSON *hb = cJSON_GetObjectItemCaseSensitive(root, "heartbeat_s");
  c->heartbeat_s = 120;
  if (hb) {
    if (!cJSON_IsNumber(hb) || !isfinite(hb->valuedouble) || hb->valuedouble <= 0)
      return fail(err, errlen, "heartbeat_s: expected a number of seconds > 0");
    c->heartbeat_s = hb->valuedouble;
  }
  const cJSON *order = cJSON_GetObjectItemCaseSensitive(root, "order");
  int interleaved = 1;
  if (order) {
    if (!cJSON_IsString(order) ||
        (strcmp(order->valuestring, "interleaved") && strcmp(order->valuestring, "nested")))
      return fail(err, errlen, "order: expected \"interleaved\" or \"nested\"");
    interleaved = !strcmp(order->valuestring, "interleaved");
  }
  cJSON *base = NULL;
  if (parse_base(cJSON_GetObjectItemCaseSensitive(root, "base"), &base, err, errlen)) {
    cJSON_Delete(base);
    return -1;
  }
  const cJSON *axes = cJSON_GetObjectItemCaseSensitive(root, "axes");
  const cJSON *reps = cJSON_GetObjectItemCaseSensitive(root, "replicas");
  int rc = 0;
  size_t na = 0, cap = (size_t)(axes ? cJSON_GetArraySize(axes) : 0) + 2;
  axis *ax = calloc(cap, sizeof *ax);
  if (axes && !cJSON_IsArray(axes)) rc = fail(err, errlen, "axes: expected an array of axes");
  for (const cJSON *a = axes ? axes->child : NULL; !rc && a; a = a->next) {
    snprintf(w, sizeof w, "axes[%zu]", na);
    rc = parse_axis(a, w, &ax[na], err, errlen);
    na++;
  }
  if (!rc && reps) {
    rc = parse_replicas(reps, base, &ax[na], err, errlen);
    na++;
  }
  if (!rc) rc = swept_twice(ax, na, reps != NULL, err, errlen);
  if (!rc) {
    rc = enumerate(base, ax, na, interleaved, c, err, errlen);
    c->name = strdup(name->valuestring);
    c->axes_json = axes_columns(ax, na);
    c->spec_text = cJSON_PrintUnformatted(root);
  }
  axes_free(ax, na);
  cJSON_Delete(base);
  return rc;
}

int sch_spec_parse(const char *text, const char *source, int preset, sch_campaign *c, char *err,
                   size_t errlen)
{
  memset(c, 0, sizeof *c);
  const char *nul;
  char *t = quote_nonfinite(text, &nul);
  if (!t) return fail(err, errlen, "out of memory");
  if (nul) {
    syntax_error(text, source, nul, err, errlen);
    char *colon = strstr(err, ": invalid JSON");
    if (colon)
      sch_snprintf(colon, errlen - (size_t)(colon - err),
                   ": \\u0000 (NUL) in a string would cut it short");
    free(t);
    return -1;
  }
  const char *end = NULL;
  cJSON *root = cJSON_ParseWithOpts(t, &end, 1);
  if (!root) {
    int rc = syntax_error(t, source, cJSON_GetErrorPtr(), err, errlen);
    free(t);
    return rc;
  }
  int rc = nonfinite_check(root, "", err, errlen);
  if (!rc && preset) rc = sch_spec_reference(root, preset, err, errlen);
  if (!rc) rc = parse_tree(root, c, err, errlen);
  cJSON_Delete(root);
  free(t);
  if (rc) sch_campaign_free(c);
  return rc;
}

int sch_spec_load(const char *path, int preset, sch_campaign *c, char *err, size_t errlen)
{
  FILE *f = fopen(path, "rb");
  if (!f) return fail(err, errlen, "%s: %s", path, strerror(errno));
  size_t cap = 4096, n = 0;
  char *t = malloc(cap);
  for (size_t r; t && (r = fread(t + n, 1, cap - n - 1, f)) > 0;) {
    n += r;
    if (n + 1 == cap) {
      char *nt = realloc(t, cap *= 2);
      if (!nt) free(t);
      t = nt;
    }
  }
  fclose(f);
  if (!t) return fail(err, errlen, "%s: out of memory", path);
  t[n] = '\0';
  int rc = sch_spec_parse(t, path, preset, c, err, errlen);
  free(t);
  return rc;
}

void sch_campaign_free(sch_campaign *c)
{
  for (size_t i = 0; i < c->n_points; i++) free(c->points[i].params);
  free(c->points);
  free(c->name);
  free(c->spec_text);
  free(c->axes_json);
  memset(c, 0, sizeof *c);
}
