/* Bound-particle tracking (docs/design.md section 3.6): the particles that end in the LR, followed
 * by id through the run's earlier states (the paper's time series of elongation and spin). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "engine.h"

static int u64_cmp(const void *pa, const void *pb)
{
  uint64_t a = *(const uint64_t *)pa, b = *(const uint64_t *)pb;
  return (a > b) - (a < b);
}

eng_status eng_track_new(eng_track *t, const uint64_t *ids, size_t n, char *err, size_t errlen)
{
  memset(t, 0, sizeof *t);
  if (n == 0) {
    if (err) snprintf(err, errlen, "track: the set of ids is empty");
    return ENG_ERR_CONFIG;
  }
  t->ids = malloc(n * sizeof *t->ids);
  t->idx = malloc(n * sizeof *t->idx);
  if (!t->ids || !t->idx) {
    eng_track_free(t);
    if (err) snprintf(err, errlen, "track: out of memory");
    return ENG_ERR_NOMEM;
  }
  memcpy(t->ids, ids, n * sizeof *ids);
  qsort(t->ids, n, sizeof *t->ids, u64_cmp);
  for (size_t k = 1; k < n; k++) {
    if (t->ids[k] == t->ids[k - 1]) {
      if (err) snprintf(err, errlen, "track: id %llu appears twice", (unsigned long long)t->ids[k]);
      eng_track_free(t);
      return ENG_ERR_CONFIG;
    }
  }
  t->n = n;
  return ENG_OK;
}

eng_status eng_track_from_clump(eng_track *t, const eng_particles *p, const eng_clumps *c, size_t k,
                                char *err, size_t errlen)
{
  memset(t, 0, sizeof *t);
  if (k >= c->nclumps || c->n != p->n) {
    if (err)
      snprintf(err, errlen,
               "track: clump %zu of %zu (analysis of %zu particles, "
               "state has %zu)",
               k, c->nclumps, c->n, p->n);
    return ENG_ERR_STATE;
  }
  size_t n = c->start[k + 1] - c->start[k];
  uint64_t *ids = malloc(n * sizeof *ids);
  if (!ids) {
    if (err) snprintf(err, errlen, "track: out of memory");
    return ENG_ERR_NOMEM;
  }
  for (size_t j = 0; j < n; j++) ids[j] = p->id[c->member[c->start[k] + j]];
  eng_status st = eng_track_new(t, ids, n, err, errlen);
  free(ids);
  return st;
}

static size_t find_id(const uint64_t *ids, size_t n, uint64_t id)
{
  size_t lo = 0, hi = n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (ids[mid] == id) return mid;
    if (ids[mid] < id)
      lo = mid + 1;
    else
      hi = mid;
  }
  return SIZE_MAX;
}

eng_status eng_track_shape(eng_track *t, const eng_particles *p, const eng_analysis_params *ap,
                           eng_shape *out, char *err, size_t errlen)
{
  /* idx[r] is the particle holding the r-th smallest tracked id: sums then run in id
   * order whatever the particle order in memory */
  for (size_t r = 0; r < t->n; r++) t->idx[r] = SIZE_MAX;
  for (size_t i = 0; i < p->n; i++) {
    size_t r = find_id(t->ids, t->n, p->id[i]);
    if (r != SIZE_MAX) t->idx[r] = i;
  }
  size_t missing = 0;
  for (size_t r = 0; r < t->n; r++) missing += t->idx[r] == SIZE_MAX;
  if (missing) {
    memset(out, 0, sizeof *out);
    if (err)
      snprintf(err, errlen, "track: %zu of the %zu tracked ids are not in this state", missing,
               t->n);
    return ENG_ERR_STATE;
  }
  return eng_shape_compute(p, t->idx, t->n, ap, out, err, errlen);
}

void eng_track_free(eng_track *t)
{
  if (!t) return;
  free(t->ids);
  free(t->idx);
  memset(t, 0, sizeof *t);
}
