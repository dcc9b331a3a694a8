/* A small JSON-schema validator: the keywords listed in validate.h, every error
 * collected with its path, so that one message names every wrong field. */
#define _GNU_SOURCE
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "validate.h"

void wrk_errlist_init(wrk_errlist *e)
{
  e->items = cJSON_CreateArray();
  e->count = 0;
}

void wrk_errlist_free(wrk_errlist *e)
{
  cJSON_Delete(e->items);
  e->items = NULL;
  e->count = 0;
}

void wrk_errlist_add(wrk_errlist *e, const char *path, const char *fmt, ...)
{
  char reason[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(reason, sizeof reason, fmt, ap);
  va_end(ap);
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "path", path);
  cJSON_AddStringToObject(o, "reason", reason);
  cJSON_AddItemToArray(e->items, o);
  e->count++;
}

char *wrk_errlist_message(const wrk_errlist *e)
{
  size_t cap = 1, len = 0;
  const cJSON *it;
  cJSON_ArrayForEach(it, e->items)
  {
    cap += strlen(cJSON_GetObjectItem(it, "path")->valuestring) +
           strlen(cJSON_GetObjectItem(it, "reason")->valuestring) + 4;
  }
  char *s = malloc(cap);
  if (!s) return NULL;
  s[0] = '\0';
  cJSON_ArrayForEach(it, e->items)
  {
    const char *p = cJSON_GetObjectItem(it, "path")->valuestring;
    const char *r = cJSON_GetObjectItem(it, "reason")->valuestring;
    len +=
        (size_t)snprintf(s + len, cap - len, "%s%s%s%s", len ? "; " : "", p, p[0] ? ": " : "", r);
  }
  return s;
}

int wrk_errlist_has(const wrk_errlist *e, const char *path)
{
  const cJSON *it;
  cJSON_ArrayForEach(it, e->items)
  {
    if (strcmp(cJSON_GetObjectItem(it, "path")->valuestring, path) == 0) return 1;
  }
  return 0;
}

/* Shortest %g form that reads back to the same double. */
static void fmt_num(double x, char *buf, size_t len)
{
  snprintf(buf, len, "%.15g", x);
  if (strtod(buf, NULL) != x) snprintf(buf, len, "%.17g", x);
}

void wrk_json_describe(const cJSON *v, char *buf, size_t len)
{
  if (cJSON_IsNumber(v)) {
    fmt_num(v->valuedouble, buf, len);
  } else if (cJSON_IsString(v)) {
    size_t n = strlen(v->valuestring);
    if (n > 40)
      snprintf(buf, len, "string \"%.40s...\"", v->valuestring);
    else
      snprintf(buf, len, "string \"%s\"", v->valuestring);
  } else if (cJSON_IsBool(v)) {
    snprintf(buf, len, "%s", cJSON_IsTrue(v) ? "true" : "false");
  } else if (cJSON_IsNull(v)) {
    snprintf(buf, len, "null");
  } else if (cJSON_IsArray(v)) {
    snprintf(buf, len, "an array of %d items", cJSON_GetArraySize(v));
  } else if (cJSON_IsObject(v)) {
    snprintf(buf, len, "an object");
  } else {
    snprintf(buf, len, "an invalid value");
  }
}

static int is_integral(double x)
{
  return isfinite(x) && floor(x) == x && fabs(x) < 9.007199254740992e15;
}

static int type_matches(const char *t, const cJSON *v)
{
  if (strcmp(t, "object") == 0) return cJSON_IsObject(v);
  if (strcmp(t, "array") == 0) return cJSON_IsArray(v);
  if (strcmp(t, "string") == 0) return cJSON_IsString(v);
  if (strcmp(t, "number") == 0) return cJSON_IsNumber(v);
  if (strcmp(t, "integer") == 0) return cJSON_IsNumber(v) && is_integral(v->valuedouble);
  if (strcmp(t, "boolean") == 0) return cJSON_IsBool(v);
  if (strcmp(t, "null") == 0) return cJSON_IsNull(v);
  return 0;
}

static const char *article(const char *t)
{
  return (t[0] == 'a' || t[0] == 'i' || t[0] == 'o') ? "an" : "a";
}

/* Returns 1 if v passes "type"; otherwise adds one error. */
static int check_type(const cJSON *type, const cJSON *v, const char *path, wrk_errlist *e)
{
  char got[96], want[160] = "";
  if (cJSON_IsString(type)) {
    if (type_matches(type->valuestring, v)) return 1;
    snprintf(want, sizeof want, "%s %s", article(type->valuestring), type->valuestring);
  } else if (cJSON_IsArray(type)) {
    const cJSON *t;
    size_t len = 0;
    cJSON_ArrayForEach(t, type)
    {
      if (cJSON_IsString(t) && type_matches(t->valuestring, v)) return 1;
      if (cJSON_IsString(t))
        len += (size_t)snprintf(want + len, sizeof want - len, "%s%s", len ? " or " : "",
                                t->valuestring);
    }
  } else {
    return 1;
  }
  wrk_json_describe(v, got, sizeof got);
  wrk_errlist_add(e, path, "must be %s, got %s", want, got);
  return 0;
}

static void check_number(const cJSON *s, const cJSON *v, const char *path, wrk_errlist *e)
{
  char got[64], lim[64];
  const cJSON *k;
  double x = v->valuedouble;
  fmt_num(x, got, sizeof got);
  if (!isfinite(x)) {
    wrk_errlist_add(e, path, "must be finite, got %s", got);
    return;
  }
  if ((k = cJSON_GetObjectItem(s, "minimum")) && x < k->valuedouble) {
    fmt_num(k->valuedouble, lim, sizeof lim);
    wrk_errlist_add(e, path, "must be >= %s, got %s", lim, got);
  }
  if ((k = cJSON_GetObjectItem(s, "exclusiveMinimum")) && cJSON_IsNumber(k) &&
      x <= k->valuedouble) {
    fmt_num(k->valuedouble, lim, sizeof lim);
    wrk_errlist_add(e, path, "must be > %s, got %s", lim, got);
  }
  if ((k = cJSON_GetObjectItem(s, "maximum")) && x > k->valuedouble) {
    fmt_num(k->valuedouble, lim, sizeof lim);
    wrk_errlist_add(e, path, "must be <= %s, got %s", lim, got);
  }
  if ((k = cJSON_GetObjectItem(s, "exclusiveMaximum")) && cJSON_IsNumber(k) &&
      x >= k->valuedouble) {
    fmt_num(k->valuedouble, lim, sizeof lim);
    wrk_errlist_add(e, path, "must be < %s, got %s", lim, got);
  }
}

static void check_string(const cJSON *s, const cJSON *v, const char *path, wrk_errlist *e)
{
  const cJSON *k;
  double n = (double)strlen(v->valuestring);
  if ((k = cJSON_GetObjectItem(s, "minLength")) && n < k->valuedouble)
    wrk_errlist_add(e, path, "must be at least %g characters long, got %g", k->valuedouble, n);
  if ((k = cJSON_GetObjectItem(s, "maxLength")) && n > k->valuedouble)
    wrk_errlist_add(e, path, "must be at most %g characters long, got %g", k->valuedouble, n);
}

static int validate_at(const cJSON *s, const cJSON *v, const char *path, wrk_errlist *e);

static void child_path(char *out, size_t len, const char *path, const char *key)
{
  snprintf(out, len, "%s%s%s", path, path[0] ? "." : "", key);
}

static void check_object(const cJSON *s, const cJSON *v, const char *path, wrk_errlist *e)
{
  char cp[512];
  const cJSON *props = cJSON_GetObjectItem(s, "properties");
  const cJSON *req = cJSON_GetObjectItem(s, "required");
  const cJSON *addl = cJSON_GetObjectItem(s, "additionalProperties");
  const cJSON *r, *m;
  cJSON_ArrayForEach(r, req)
  {
    if (cJSON_IsString(r) && !cJSON_GetObjectItemCaseSensitive(v, r->valuestring)) {
      child_path(cp, sizeof cp, path, r->valuestring);
      wrk_errlist_add(e, cp, "required field missing");
    }
  }
  cJSON_ArrayForEach(m, v)
  {
    const cJSON *ps = props ? cJSON_GetObjectItemCaseSensitive(props, m->string) : NULL;
    child_path(cp, sizeof cp, path, m->string);
    if (ps)
      validate_at(ps, m, cp, e);
    else if (cJSON_IsFalse(addl))
      wrk_errlist_add(e, cp, "unknown field");
    else if (cJSON_IsObject(addl))
      validate_at(addl, m, cp, e);
  }
}

static void check_array(const cJSON *s, const cJSON *v, const char *path, wrk_errlist *e)
{
  char cp[512];
  const cJSON *k, *it;
  double n = (double)cJSON_GetArraySize(v);
  const cJSON *mn = cJSON_GetObjectItem(s, "minItems"), *mx = cJSON_GetObjectItem(s, "maxItems");
  if (mn && mx && mn->valuedouble == mx->valuedouble && n != mn->valuedouble)
    wrk_errlist_add(e, path, "must have %g items, got %g", mn->valuedouble, n);
  else if (mn && n < mn->valuedouble)
    wrk_errlist_add(e, path, "must have at least %g items, got %g", mn->valuedouble, n);
  else if (mx && n > mx->valuedouble)
    wrk_errlist_add(e, path, "must have at most %g items, got %g", mx->valuedouble, n);
  if ((k = cJSON_GetObjectItem(s, "items")) && cJSON_IsObject(k)) {
    int i = 0;
    cJSON_ArrayForEach(it, v)
    {
      snprintf(cp, sizeof cp, "%s[%d]", path, i++);
      validate_at(k, it, cp, e);
    }
  }
}

static void check_enum(const cJSON *en, const cJSON *v, const char *path, wrk_errlist *e)
{
  char want[256], got[96];
  size_t len = 0;
  const cJSON *c;
  cJSON_ArrayForEach(c, en)
  {
    if (cJSON_Compare(c, v, 1)) return;
  }
  cJSON_ArrayForEach(c, en)
  {
    char *t = cJSON_PrintUnformatted(c);
    if (t)
      len += (size_t)snprintf(want + len, len < sizeof want ? sizeof want - len : 0, "%s%s",
                              len ? ", " : "", t);
    free(t);
    if (len >= sizeof want) break;
  }
  wrk_json_describe(v, got, sizeof got);
  wrk_errlist_add(e, path, "must be one of %s, got %s", want, got);
}

/* oneOf: exactly one branch must pass. When none does and exactly one branch accepts
 * the value's type, report that branch's own errors (the most useful message). */
static void check_oneof(const cJSON *one, const cJSON *v, const char *path, wrk_errlist *e)
{
  const cJSON *b, *typed = NULL;
  int pass = 0, ntyped = 0;
  cJSON_ArrayForEach(b, one)
  {
    wrk_errlist tmp;
    wrk_errlist_init(&tmp);
    if (validate_at(b, v, path, &tmp) == 0) pass++;
    wrk_errlist_free(&tmp);
    const cJSON *t = cJSON_GetObjectItem(b, "type");
    if (t && cJSON_IsString(t) && type_matches(t->valuestring, v)) {
      typed = b;
      ntyped++;
    }
  }
  if (pass == 1) return;
  if (pass > 1) {
    wrk_errlist_add(e, path, "matches more than one allowed form");
    return;
  }
  if (ntyped == 1) {
    validate_at(typed, v, path, e);
    return;
  }
  char want[256], got[96];
  size_t len = 0;
  cJSON_ArrayForEach(b, one)
  {
    const cJSON *t = cJSON_GetObjectItem(b, "title");
    len += (size_t)snprintf(want + len, len < sizeof want ? sizeof want - len : 0, "%s%s",
                            len ? " or " : "", cJSON_IsString(t) ? t->valuestring : "?");
    if (len >= sizeof want) break;
  }
  wrk_json_describe(v, got, sizeof got);
  wrk_errlist_add(e, path, "must be %s, got %s", want, got);
}

static int validate_at(const cJSON *s, const cJSON *v, const char *path, wrk_errlist *e)
{
  int before = e->count;
  const cJSON *k;
  if ((k = cJSON_GetObjectItem(s, "type")) && !check_type(k, v, path, e)) return e->count - before;
  if ((k = cJSON_GetObjectItem(s, "const")) && !cJSON_Compare(k, v, 1)) {
    char want[96], got[96];
    wrk_json_describe(k, want, sizeof want);
    wrk_json_describe(v, got, sizeof got);
    wrk_errlist_add(e, path, "must be %s, got %s", want, got);
  }
  if ((k = cJSON_GetObjectItem(s, "enum"))) check_enum(k, v, path, e);
  if ((k = cJSON_GetObjectItem(s, "oneOf"))) check_oneof(k, v, path, e);
  if (cJSON_IsNumber(v))
    check_number(s, v, path, e);
  else if (cJSON_IsString(v))
    check_string(s, v, path, e);
  else if (cJSON_IsObject(v))
    check_object(s, v, path, e);
  else if (cJSON_IsArray(v))
    check_array(s, v, path, e);
  return e->count - before;
}

int wrk_schema_validate(const cJSON *schema, const cJSON *doc, wrk_errlist *errs)
{
  return validate_at(schema, doc, "", errs);
}

/* A "\u0000" inside a string: cJSON would cut the string there. Returns its offset or -1. */
static long nul_escape(const char *t, size_t len)
{
  int in_str = 0;
  for (size_t i = 0; i < len; i++) {
    if (!in_str) {
      in_str = t[i] == '"';
      continue;
    }
    if (t[i] == '"') {
      in_str = 0;
      continue;
    }
    if (t[i] != '\\' || i + 1 >= len) continue;
    if (t[i + 1] == 'u' && i + 5 < len && strncmp(t + i + 2, "0000", 4) == 0) return (long)i;
    i++; /* the escaped character */
  }
  return -1;
}

static int name_cmp(const void *a, const void *b)
{
  return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* Adds an error for every key given twice in an object of v (sorted names, neighbours
 * compared: hostile objects with many keys stay O(n log n)). */
static void check_duplicates(const cJSON *v, const char *path, wrk_errlist *e)
{
  char cp[512];
  if (!cJSON_IsObject(v) && !cJSON_IsArray(v)) return;
  size_t n = 0, k = 0;
  const cJSON *c;
  cJSON_ArrayForEach(c, v) n++;
  if (cJSON_IsObject(v) && n > 1) {
    const char **names = malloc(n * sizeof *names);
    if (!names) {
      wrk_errlist_add(e, path, "out of memory checking for duplicate keys");
      return;
    }
    cJSON_ArrayForEach(c, v) names[k++] = c->string;
    qsort(names, n, sizeof *names, name_cmp);
    for (size_t i = 1; i < n; i++)
      if (strcmp(names[i], names[i - 1]) == 0 && (i < 2 || strcmp(names[i], names[i - 2]) != 0)) {
        child_path(cp, sizeof cp, path, names[i]);
        wrk_errlist_add(e, cp, "key given more than once");
      }
    free(names);
  }
  int i = 0;
  cJSON_ArrayForEach(c, v)
  {
    if (cJSON_IsObject(v))
      child_path(cp, sizeof cp, path, c->string);
    else
      snprintf(cp, sizeof cp, "%s[%d]", path, i++);
    check_duplicates(c, cp, e);
  }
}

cJSON *wrk_json_parse_strict(const char *text, size_t len, wrk_errlist *errs)
{
  const char *nul = memchr(text, '\0', len);
  if (nul) {
    wrk_errlist_add(errs, "", "not valid JSON: a NUL byte at byte %zu", (size_t)(nul - text));
    return NULL;
  }
  long esc = nul_escape(text, len);
  if (esc >= 0) {
    wrk_errlist_add(errs, "",
                    "a string holds a NUL character (\\u0000) at byte %ld: refused, it would cut "
                    "the string short",
                    esc);
    return NULL;
  }
  const char *end = NULL;
  cJSON *j = cJSON_ParseWithLengthOpts(text, len, &end, 0);
  if (!j) {
    size_t off = end ? (size_t)(end - text) : 0;
    wrk_errlist_add(errs, "", "not valid JSON (parse error at byte %zu)", off);
    return NULL;
  }
  size_t off = (size_t)(end - text);
  while (off < len && strchr(" \t\r\n", text[off])) off++;
  if (off < len) {
    wrk_errlist_add(errs, "",
                    "not valid JSON: more after the value at byte %zu (one JSON object per job)",
                    off);
    cJSON_Delete(j);
    return NULL;
  }
  int before = errs->count;
  check_duplicates(j, "", errs);
  if (errs->count > before) {
    cJSON_Delete(j);
    return NULL;
  }
  return j;
}
