/* Canonical JSON and content hashes (docs/design.md section 2: job identity is content), the one
 * implementation behind the scheduler's job ids and the worker's pile keys and job files.
 * Canonical: object keys sorted bytewise, no white space, numbers in one round-trip form
 * (integral values below 1e15 as integers, others the shortest %.Ng that reads back
 * exactly), so that 1.3 and 1.30 print alike. */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <xxhash.h>
#include "canon.h"

typedef struct buf {
  char *s;
  size_t len, cap;
  int oom;
} buf;

static void put(buf *b, const char *t, size_t n)
{
  if (b->oom) return;
  if (b->len + n + 1 > b->cap) {
    size_t cap = b->cap * 2 + n + 64;
    char *s = realloc(b->s, cap);
    if (!s) {
      b->oom = 1;
      return;
    }
    b->s = s;
    b->cap = cap;
  }
  memcpy(b->s + b->len, t, n);
  b->len += n;
  b->s[b->len] = '\0';
}

static void puts_(buf *b, const char *t) { put(b, t, strlen(t)); }

static void put_number(buf *b, double x)
{
  char s[40];
  if (x == 0) x = 0; /* -0 prints as 0 */
  if (x == floor(x) && fabs(x) < 1e15) {
    snprintf(s, sizeof s, "%.0f", x);
  } else {
    for (int prec = 1; prec <= 17; prec++) {
      snprintf(s, sizeof s, "%.*g", prec, x);
      if (strtod(s, NULL) == x) break;
    }
  }
  puts_(b, s);
}

static void put_string(buf *b, const char *v)
{
  put(b, "\"", 1);
  for (const unsigned char *p = (const unsigned char *)v; *p; p++) {
    char e[8];
    if (*p == '"' || *p == '\\') {
      e[0] = '\\';
      e[1] = (char)*p;
      put(b, e, 2);
    } else if (*p < 0x20) {
      snprintf(e, sizeof e, "\\u%04x", *p);
      puts_(b, e);
    } else {
      put(b, (const char *)p, 1);
    }
  }
  put(b, "\"", 1);
}

static int key_cmp(const void *a, const void *b)
{
  const cJSON *x = *(const cJSON *const *)a, *y = *(const cJSON *const *)b;
  return strcmp(x->string, y->string);
}

static void put_object(buf *b, const cJSON *v);

static void put_value(buf *b, const cJSON *v)
{
  if (cJSON_IsObject(v)) {
    put_object(b, v);
  } else if (cJSON_IsArray(v)) {
    put(b, "[", 1);
    for (const cJSON *c = v->child; c; c = c->next) {
      if (c != v->child) put(b, ",", 1);
      put_value(b, c);
    }
    put(b, "]", 1);
  } else if (cJSON_IsNumber(v)) {
    put_number(b, v->valuedouble);
  } else if (cJSON_IsString(v)) {
    put_string(b, v->valuestring);
  } else {
    puts_(b, cJSON_IsTrue(v) ? "true" : cJSON_IsFalse(v) ? "false" : "null");
  }
}

static void put_object(buf *b, const cJSON *v)
{
  size_t n = 0, i = 0;
  for (const cJSON *c = v->child; c; c = c->next) n++;
  const cJSON **kids = malloc((n ? n : 1) * sizeof *kids);
  if (!kids) {
    b->oom = 1;
    return;
  }
  for (const cJSON *c = v->child; c; c = c->next) kids[i++] = c;
  qsort(kids, n, sizeof *kids, key_cmp);
  put(b, "{", 1);
  for (i = 0; i < n; i++) {
    if (i) put(b, ",", 1);
    put_string(b, kids[i]->string);
    put(b, ":", 1);
    put_value(b, kids[i]);
  }
  put(b, "}", 1);
  free(kids);
}

char *wrk_canon_print(const cJSON *v)
{
  buf b = {0};
  put_value(&b, v);
  if (b.oom) {
    free(b.s);
    return NULL;
  }
  return b.s;
}

void wrk_hash128_hex(const void *data, size_t len, char out[33])
{
  XXH128_canonical_t c;
  XXH128_canonicalFromHash(&c, XXH3_128bits(data, len));
  for (size_t i = 0; i < sizeof c.digest; i++) snprintf(out + 2 * i, 3, "%02x", c.digest[i]);
}

int wrk_canon_hash(const cJSON *v, char out[33])
{
  char *s = wrk_canon_print(v);
  if (!s) return -1;
  wrk_hash128_hex(s, strlen(s), out);
  free(s);
  return 0;
}
