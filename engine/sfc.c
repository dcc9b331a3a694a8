/* Space-filling-curve order (Morton, 21 bits per axis over the bounding box) so that
 * neighbours in space are neighbours in memory (docs/design.md section 3.1). Ties are broken by
 * particle id, so the order depends only on the particle set, not on the previous order. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "sim_internal.h"
#include "morton.h"

static uint32_t quant(double x, double lo, double scale)
{
  double q = (x - lo) * scale;
  if (!(q > 0)) return 0;
  if (q > 2097151.0) return 2097151u;
  return (uint32_t)q;
}

typedef struct {
  uint64_t key, id;
  uint32_t idx;
} sfc_item;

static int cmp_item(const void *a, const void *b)
{
  const sfc_item *x = a, *y = b;
  if (x->key != y->key) return x->key < y->key ? -1 : 1;
  if (x->id != y->id) return x->id < y->id ? -1 : 1;
  return 0;
}

size_t eng_sfc_scratch_bytes(size_t n) { return n * sizeof(sfc_item); }

void eng_sfc_order(const eng_particles *p, void *scratch, uint32_t *perm, uint32_t *iperm)
{
  sfc_item *it = scratch;
  size_t n = p->n;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  const double *c[3] = {p->x, p->y, p->z};
  for (int a = 0; a < 3; a++)
    for (size_t i = 0; i < n; i++) {
      lo[a] = fmin(lo[a], c[a][i]);
      hi[a] = fmax(hi[a], c[a][i]);
    }
  double ext = fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
  double scale = ext > 0 ? 2097151.0 / ext : 0.0;
  for (size_t i = 0; i < n; i++) {
    uint64_t key = eng_morton_spread3(quant(p->x[i], lo[0], scale)) |
                   eng_morton_spread3(quant(p->y[i], lo[1], scale)) << 1 |
                   eng_morton_spread3(quant(p->z[i], lo[2], scale)) << 2;
    it[i] = (sfc_item){key, p->id[i], (uint32_t)i};
  }
  qsort(it, n, sizeof *it, cmp_item);
  for (size_t k = 0; k < n; k++) {
    perm[k] = it[k].idx;
    iperm[it[k].idx] = (uint32_t)k;
  }
}

static void permute_d(double *a, const uint32_t *perm, double *tmp, size_t n)
{
  for (size_t k = 0; k < n; k++) tmp[k] = a[perm[k]];
  memcpy(a, tmp, n * sizeof *a);
}

void eng_sfc_apply(eng_sim *sim)
{
  eng_particles *p = &sim->p;
  size_t n = p->n;
  double *arr[] = {p->x,  p->y,    p->z,    p->vx,    p->vy,    p->vz,    p->wx,   p->wy,
                   p->wz, p->fx,   p->fy,   p->fz,    p->tx,    p->ty,    p->tz,   p->m,
                   p->s,  sim->im, sim->iI, sim->mob, sim->asx, sim->asy, sim->asz};
  for (size_t a = 0; a < sizeof arr / sizeof arr[0]; a++) permute_d(arr[a], sim->perm, sim->tmp, n);
  uint64_t *ids = (uint64_t *)(void *)sim->tmp; /* same size as double */
  for (size_t k = 0; k < n; k++) ids[k] = p->id[sim->perm[k]];
  memcpy(p->id, ids, n * sizeof *ids);
  uint8_t *fx = (uint8_t *)(void *)sim->tmp;
  for (size_t k = 0; k < n; k++) fx[k] = p->fixed[sim->perm[k]];
  memcpy(p->fixed, fx, n);
}
