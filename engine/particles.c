/* Particle state: allocation and validation (docs/design.md section 3.1). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "engine.h"

void eng_particles_free(eng_particles *p)
{
  double **d[] = {&p->x,  &p->y,  &p->z,  &p->vx, &p->vy, &p->vz, &p->wx, &p->wy, &p->wz,
                  &p->fx, &p->fy, &p->fz, &p->tx, &p->ty, &p->tz, &p->m,  &p->s};
  for (size_t k = 0; k < sizeof d / sizeof d[0]; k++) {
    free(*d[k]);
    *d[k] = NULL;
  }
  free(p->fixed);
  free(p->id);
  p->fixed = NULL;
  p->id = NULL;
  p->n = p->cap = 0;
}

/* All arrays zeroed; ids default to 0..n-1 so that a caller who never sets them still
 * gets unique ids (contact history is keyed by id). */
eng_status eng_particles_alloc(eng_particles *p, size_t n, char *err, size_t errlen)
{
  memset(p, 0, sizeof *p);
  size_t c = n ? n : 1;
  double **d[] = {&p->x,  &p->y,  &p->z,  &p->vx, &p->vy, &p->vz, &p->wx, &p->wy, &p->wz,
                  &p->fx, &p->fy, &p->fz, &p->tx, &p->ty, &p->tz, &p->m,  &p->s};
  int bad = 0;
  for (size_t k = 0; k < sizeof d / sizeof d[0]; k++) {
    *d[k] = calloc(c, sizeof(double));
    bad |= *d[k] == NULL;
  }
  p->fixed = calloc(c, 1);
  p->id = calloc(c, sizeof *p->id);
  if (bad || !p->fixed || !p->id) {
    eng_particles_free(p);
    if (err) snprintf(err, errlen, "particles: cannot allocate %zu particles", n);
    return ENG_ERR_NOMEM;
  }
  for (size_t i = 0; i < n; i++) p->id[i] = i;
  p->n = n;
  p->cap = c;
  return ENG_OK;
}

eng_status eng_particles_copy(const eng_particles *p, eng_particles *q, char *err, size_t errlen)
{
  eng_status st = eng_particles_alloc(q, p->n, err, errlen);
  if (st) return st;
  size_t nd = p->n * sizeof(double);
  double *const src[] = {p->x,  p->y,  p->z,  p->vx, p->vy, p->vz, p->wx, p->wy, p->wz,
                         p->fx, p->fy, p->fz, p->tx, p->ty, p->tz, p->m,  p->s};
  double *const dst[] = {q->x,  q->y,  q->z,  q->vx, q->vy, q->vz, q->wx, q->wy, q->wz,
                         q->fx, q->fy, q->fz, q->tx, q->ty, q->tz, q->m,  q->s};
  for (size_t k = 0; k < sizeof src / sizeof src[0]; k++) memcpy(dst[k], src[k], nd);
  memcpy(q->fixed, p->fixed, p->n * sizeof *p->fixed);
  memcpy(q->id, p->id, p->n * sizeof *p->id);
  return ENG_OK;
}

static int cmp_id(const void *a, const void *b)
{
  uint64_t x = ((const eng_id_index *)a)->id, y = ((const eng_id_index *)b)->id;
  return x < y ? -1 : x > y;
}

eng_id_index *eng_id_index_build(const eng_particles *p)
{
  eng_id_index *t = malloc((p->n ? p->n : 1) * sizeof *t);
  if (!t) return NULL;
  for (size_t i = 0; i < p->n; i++) t[i] = (eng_id_index){p->id[i], (uint32_t)i};
  qsort(t, p->n, sizeof *t, cmp_id);
  return t;
}

long eng_id_lookup(const eng_id_index *t, size_t n, uint64_t id)
{
  size_t lo = 0, hi = n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (t[mid].id < id)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo < n && t[lo].id == id ? (long)t[lo].idx : -1;
}

static int check_finite(const double *a, size_t n, const char *name, const eng_particles *p,
                        char *err, size_t errlen)
{
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(a[i])) {
      if (err)
        snprintf(err, errlen, "particle %zu (id %llu): %s must be finite, got %g", i,
                 (unsigned long long)p->id[i], name, a[i]);
      return 1;
    }
  }
  return 0;
}

eng_status eng_particles_check(const eng_particles *p, char *err, size_t errlen)
{
  if (p->n == 0) {
    if (err) snprintf(err, errlen, "particles: n must be >= 1, got 0");
    return ENG_ERR_CONFIG;
  }
  if (p->n > (size_t)UINT32_MAX - 1) {
    if (err) snprintf(err, errlen, "particles: n must be < 2^32, got %zu", p->n);
    return ENG_ERR_CONFIG;
  }
  const double *arr[] = {p->x,  p->y,  p->z,  p->vx, p->vy, p->vz, p->wx, p->wy, p->wz,
                         p->fx, p->fy, p->fz, p->tx, p->ty, p->tz, p->m,  p->s};
  const char *name[] = {"x",  "y",  "z",  "vx", "vy", "vz", "wx", "wy", "wz",
                        "fx", "fy", "fz", "tx", "ty", "tz", "m",  "s"};
  for (size_t k = 0; k < sizeof arr / sizeof arr[0]; k++)
    if (check_finite(arr[k], p->n, name[k], p, err, errlen)) return ENG_ERR_CONFIG;
  for (size_t i = 0; i < p->n; i++) {
    if (!(p->m[i] > 0)) {
      if (err)
        snprintf(err, errlen, "particle %zu (id %llu): mass m must be > 0 kg, got %g", i,
                 (unsigned long long)p->id[i], p->m[i]);
      return ENG_ERR_CONFIG;
    }
    if (!(p->s[i] > 0)) {
      if (err)
        snprintf(err, errlen, "particle %zu (id %llu): radius s must be > 0 m, got %g", i,
                 (unsigned long long)p->id[i], p->s[i]);
      return ENG_ERR_CONFIG;
    }
    if (p->fixed[i] > 1) {
      if (err)
        snprintf(err, errlen, "particle %zu (id %llu): fixed must be 0 or 1, got %u", i,
                 (unsigned long long)p->id[i], (unsigned)p->fixed[i]);
      return ENG_ERR_CONFIG;
    }
  }
  return ENG_OK;
}
