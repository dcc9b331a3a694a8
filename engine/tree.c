/* Barnes-Hut octree: build (Morton sort, top-down split) and refit (moments only).
 *
 * Build: particles get 63-bit Morton keys in their bounding cube and are radix-sorted
 * (stable, so ties keep the caller's order and the build is deterministic); a cell
 * covers a contiguous key range and splits on the next 3 key bits until it holds at
 * most ENG_TREE_LEAF particles. Levels where all particles fall in one octant are
 * skipped, so no cell has a single child. Children are allocated after their parent,
 * so moments are computed by one reverse sweep over the cells (tree_moments below),
 * which is also all a refit does after re-gathering the positions. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "engine.h"
#include "tree_internal.h"
#include "morton.h"
#include "gravity_kernel.h"

eng_status eng_tree_new(eng_tree **out, char *err, size_t errlen)
{
  *out = calloc(1, sizeof **out);
  if (!*out) {
    if (err) snprintf(err, errlen, "tree: out of memory");
    return ENG_ERR_NOMEM;
  }
  return ENG_OK;
}

static void free_particle_arrays(eng_tree *t)
{
  double **d[] = {&t->x, &t->y, &t->z, &t->m, &t->s, &t->ax, &t->ay, &t->az, &t->phi};
  for (size_t k = 0; k < sizeof d / sizeof d[0]; k++) {
    free(*d[k]);
    *d[k] = NULL;
  }
  free(t->perm);
  free(t->key);
  free(t->key2);
  free(t->idx2);
  t->perm = NULL;
  t->key = t->key2 = NULL;
  t->idx2 = NULL;
  t->cap = 0;
}

void eng_tree_free(eng_tree *t)
{
  if (!t) return;
  free_particle_arrays(t);
  eng_tree_walk_free(t);
  free(t->cell);
  free(t->wc);
  for (int k = 0; k < 6; k++) free(t->wv[k]);
  free(t->wchild);
  free(t->wnchild);
  free(t->wcount);
  for (int k = 0; k < 7; k++) free(t->fmq[k]);
  free(t->group);
  free(t);
}

static int reserve_particles(eng_tree *t, size_t n)
{
  if (n <= t->cap) return 0;
  free_particle_arrays(t);
  double **d[] = {&t->x, &t->y, &t->z, &t->m, &t->s, &t->ax, &t->ay, &t->az, &t->phi};
  int bad = 0;
  for (size_t k = 0; k < sizeof d / sizeof d[0]; k++) bad |= !(*d[k] = malloc(n * sizeof(double)));
  t->perm = malloc(n * sizeof *t->perm);
  t->idx2 = malloc(n * sizeof *t->idx2);
  t->key = malloc(n * sizeof *t->key);
  t->key2 = malloc(n * sizeof *t->key2);
  bad |= !t->perm || !t->idx2 || !t->key || !t->key2;
  if (bad) {
    free_particle_arrays(t);
    return -1;
  }
  t->cap = n;
  return 0;
}

static int reserve_cells(eng_tree *t, size_t need)
{
  if (need <= t->cellcap) return 0;
  size_t cap = t->cellcap ? t->cellcap : 64;
  while (cap < need) cap *= 2;
  eng_tree_cell *c = realloc(t->cell, cap * sizeof *c);
  if (!c) return -1;
  t->cell = c;
  eng_tree_wcell *w = realloc(t->wc, cap * sizeof *w);
  if (!w) return -1;
  t->wc = w;
  for (int k = 0; k < 6; k++) {
    double *v = realloc(t->wv[k], cap * sizeof *v);
    if (!v) return -1;
    t->wv[k] = v;
  }
  for (int k = 0; k < 7; k++) {
    float *v = realloc(t->fmq[k], cap * sizeof *v);
    if (!v) return -1;
    t->fmq[k] = v;
  }
  uint32_t **u[] = {&t->wchild, &t->wnchild, &t->wcount};
  for (int k = 0; k < 3; k++) {
    uint32_t *v = realloc(*u[k], cap * sizeof *v);
    if (!v) return -1;
    *u[k] = v;
  }
  t->cellcap = cap;
  return 0;
}

static void morton_keys(eng_tree *t, const eng_particles *p)
{
  size_t n = p->n;
  double lo[3] = {p->x[0], p->y[0], p->z[0]}, hi[3] = {p->x[0], p->y[0], p->z[0]};
  for (size_t i = 1; i < n; i++) {
    lo[0] = eng_tree_min(lo[0], p->x[i]);
    hi[0] = eng_tree_max(hi[0], p->x[i]);
    lo[1] = eng_tree_min(lo[1], p->y[i]);
    hi[1] = eng_tree_max(hi[1], p->y[i]);
    lo[2] = eng_tree_min(lo[2], p->z[i]);
    hi[2] = eng_tree_max(hi[2], p->z[i]);
  }
  double side = eng_tree_max(hi[0] - lo[0], eng_tree_max(hi[1] - lo[1], hi[2] - lo[2]));
  if (!(side > 0.0)) side = 1.0;
  const double cells = (double)(1u << ENG_TREE_LEVELS);
  double scale = cells / side;
  const double top = cells - 1.0;
  for (size_t i = 0; i < n; i++) {
    double c[3] = {(p->x[i] - lo[0]) * scale, (p->y[i] - lo[1]) * scale, (p->z[i] - lo[2]) * scale};
    uint64_t k = 0;
    for (int d = 0; d < 3; d++) {
      double v = c[d] < top ? c[d] : top;
      k |= eng_morton_spread3((uint64_t)v) << (2 - d);
    }
    t->key[i] = k;
    t->perm[i] = (uint32_t)i;
  }
}

/* Stable LSD radix sort of (key, perm) on the 63 key bits, 8 bits per pass. */
static void radix_sort(eng_tree *t, size_t n)
{
  uint64_t *ka = t->key, *kb = t->key2;
  uint32_t *ia = t->perm, *ib = t->idx2;
  for (int shift = 0; shift < 64; shift += 8) {
    size_t cnt[257] = {0};
    for (size_t i = 0; i < n; i++) cnt[((ka[i] >> shift) & 0xff) + 1]++;
    if (cnt[((ka[0] >> shift) & 0xff) + 1] == n) continue; /* one bucket: no-op pass */
    for (int b = 0; b < 256; b++) cnt[b + 1] += cnt[b];
    for (size_t i = 0; i < n; i++) {
      size_t d = cnt[(ka[i] >> shift) & 0xff]++;
      kb[d] = ka[i];
      ib[d] = ia[i];
    }
    uint64_t *kt = ka;
    ka = kb;
    kb = kt;
    uint32_t *it = ia;
    ia = ib;
    ib = it;
  }
  t->key = ka;
  t->key2 = kb;
  t->perm = ia;
  t->idx2 = ib;
}

static void gather(eng_tree *t, const eng_particles *p)
{
  for (size_t k = 0; k < t->n; k++) {
    uint32_t i = t->perm[k];
    t->x[k] = p->x[i];
    t->y[k] = p->y[i];
    t->z[k] = p->z[i];
    t->m[k] = p->m[i];
    t->s[k] = p->s[i];
  }
}

/* Splits cell c (key range of its particles, first key bits above `level` shared). */
static int split(eng_tree *t, uint32_t c, int level)
{
  uint32_t first = t->cell[c].first, count = t->cell[c].count;
  t->cell[c].child = 0;
  t->cell[c].nchild = 0;
  if (count <= ENG_TREE_LEAF) return 0;
  const uint64_t *key = t->key;
  for (; level < ENG_TREE_LEVELS; level++) {
    int shift = 3 * (ENG_TREE_LEVELS - 1 - level);
    uint32_t d0 = (uint32_t)(key[first] >> shift) & 7;
    uint32_t d1 = (uint32_t)(key[first + count - 1] >> shift) & 7;
    if (d0 == d1) continue; /* all in one octant: skip the level */
    uint32_t start[9], nch = 0, i = first;
    for (uint32_t d = d0; d <= d1; d++) {
      uint32_t b = i;
      while (i < first + count && ((key[i] >> shift) & 7) == d) i++;
      if (i > b) start[nch++] = b;
    }
    start[nch] = first + count;
    if (reserve_cells(t, t->ncell + nch)) return -1;
    uint32_t ch = (uint32_t)t->ncell;
    t->ncell += nch;
    t->cell[c].child = ch;
    t->cell[c].nchild = nch;
    for (uint32_t k = 0; k < nch; k++) {
      t->cell[ch + k].first = start[k];
      t->cell[ch + k].count = start[k + 1] - start[k];
    }
    for (uint32_t k = 0; k < nch; k++)
      if (split(t, ch + k, level + 1)) return -1;
    return 0;
  }
  return 0; /* keys all equal at full depth: an oversized leaf */
}

/* Groups: cells of at most ENG_TREE_GROUP particles, with small siblings merged
 * (consecutive children of one parent are neighbours in space and hold consecutive
 * particles) so that groups are close to full; oversized leaves stand alone. */
static int push_group(eng_tree *t, uint32_t first, uint32_t count)
{
  if (count == 0) return 0;
  if (t->ngroup == t->groupcap) {
    size_t cap = t->groupcap ? 2 * t->groupcap : 64;
    eng_tree_group *g = realloc(t->group, cap * sizeof *g);
    if (!g) return -1;
    t->group = g;
    t->groupcap = cap;
  }
  t->group[t->ngroup].first = first;
  t->group[t->ngroup].count = count;
  t->ngroup++;
  return 0;
}

static int find_groups(eng_tree *t, uint32_t c)
{
  const eng_tree_cell *cl = &t->cell[c];
  if (cl->count <= ENG_TREE_GROUP || cl->nchild == 0) return push_group(t, cl->first, cl->count);
  uint32_t first = cl->first, count = 0;
  for (uint32_t k = 0; k < cl->nchild; k++) {
    const eng_tree_cell *ch = &t->cell[t->cell[c].child + k];
    if (ch->count > ENG_TREE_GROUP) {
      if (push_group(t, first, count) || find_groups(t, t->cell[c].child + k)) return -1;
      ch = &t->cell[t->cell[c].child + k];
      first = ch->first + ch->count;
      count = 0;
      continue;
    }
    if (count + ch->count > ENG_TREE_GROUP) {
      if (push_group(t, first, count)) return -1;
      first = ch->first;
      count = 0;
    }
    count += ch->count;
  }
  return push_group(t, first, count);
}

static void group_boxes(eng_tree *t)
{
  for (size_t g = 0; g < t->ngroup; g++) {
    eng_tree_group *gr = &t->group[g];
    uint32_t a = gr->first, b = gr->first + gr->count;
    double lo[3] = {t->x[a], t->y[a], t->z[a]}, hi[3] = {t->x[a], t->y[a], t->z[a]};
    double smax = 0.0;
    for (uint32_t k = a; k < b; k++) {
      lo[0] = eng_tree_min(lo[0], t->x[k]);
      hi[0] = eng_tree_max(hi[0], t->x[k]);
      lo[1] = eng_tree_min(lo[1], t->y[k]);
      hi[1] = eng_tree_max(hi[1], t->y[k]);
      lo[2] = eng_tree_min(lo[2], t->z[k]);
      hi[2] = eng_tree_max(hi[2], t->z[k]);
      smax = eng_tree_max(smax, t->s[k]);
    }
    memcpy(gr->lo, lo, sizeof lo);
    memcpy(gr->hi, hi, sizeof hi);
    gr->smax = smax;
  }
}

static eng_status check_input(const eng_particles *p, char *err, size_t errlen)
{
  if (p->n == 0 || p->n > UINT32_MAX / 2) {
    if (err) snprintf(err, errlen, "tree: particle count must be in [1, 2^31), got %zu", p->n);
    return ENG_ERR_STATE;
  }
  return ENG_OK;
}

eng_status eng_tree_build(eng_tree *t, const eng_particles *p, char *err, size_t errlen)
{
  eng_status st = check_input(p, err, errlen);
  if (st == ENG_OK) st = eng_gravity_check_particles(p, err, errlen);
  if (st != ENG_OK) return st;
  if (reserve_particles(t, p->n) || reserve_cells(t, 1)) {
    if (err) snprintf(err, errlen, "tree: out of memory for %zu particles", p->n);
    return ENG_ERR_NOMEM;
  }
  t->n = p->n;
  morton_keys(t, p);
  radix_sort(t, t->n);
  gather(t, p);
  t->ncell = 1;
  t->cell[0].first = 0;
  t->cell[0].count = (uint32_t)t->n;
  t->ngroup = 0;
  if (split(t, 0, 0) || find_groups(t, 0)) {
    if (err) snprintf(err, errlen, "tree: out of memory for the cells");
    return ENG_ERR_NOMEM;
  }
  eng_tree_moments(t);
  t->builds++;
  return ENG_OK;
}

eng_status eng_tree_refit(eng_tree *t, const eng_particles *p, char *err, size_t errlen)
{
  if (t->ncell == 0 || p->n != t->n) {
    if (err)
      snprintf(err, errlen,
               "tree refit: built for %zu particles, given %zu "
               "(build first)",
               t->n, p->n);
    return ENG_ERR_STATE;
  }
  eng_status st = eng_gravity_check_particles(p, err, errlen);
  if (st != ENG_OK) return st;
  gather(t, p);
  eng_tree_moments(t);
  t->refits++;
  return ENG_OK;
}

static void leaf_moments(eng_tree *t, eng_tree_cell *c)
{
  const uint32_t a = c->first, b = c->first + c->count;
  double m = 0.0, mx = 0.0, my = 0.0, mz = 0.0, smax = 0.0;
  double lo[3] = {t->x[a], t->y[a], t->z[a]}, hi[3] = {t->x[a], t->y[a], t->z[a]};
  for (uint32_t k = a; k < b; k++) {
    m += t->m[k];
    mx += t->m[k] * t->x[k];
    my += t->m[k] * t->y[k];
    mz += t->m[k] * t->z[k];
    smax = eng_tree_max(smax, t->s[k]);
    lo[0] = eng_tree_min(lo[0], t->x[k]);
    hi[0] = eng_tree_max(hi[0], t->x[k]);
    lo[1] = eng_tree_min(lo[1], t->y[k]);
    hi[1] = eng_tree_max(hi[1], t->y[k]);
    lo[2] = eng_tree_min(lo[2], t->z[k]);
    hi[2] = eng_tree_max(hi[2], t->z[k]);
  }
  if (m > 0.0) {
    c->cx = mx / m;
    c->cy = my / m;
    c->cz = mz / m;
  } else {
    c->cx = 0.5 * (lo[0] + hi[0]);
    c->cy = 0.5 * (lo[1] + hi[1]);
    c->cz = 0.5 * (lo[2] + hi[2]);
  }
  double q[6] = {0};
  for (uint32_t k = a; k < b; k++) {
    double dx = t->x[k] - c->cx, dy = t->y[k] - c->cy, dz = t->z[k] - c->cz;
    double d2 = dx * dx + dy * dy + dz * dz, mk = t->m[k];
    q[0] += mk * (3.0 * dx * dx - d2);
    q[1] += mk * 3.0 * dx * dy;
    q[2] += mk * 3.0 * dx * dz;
    q[3] += mk * (3.0 * dy * dy - d2);
    q[4] += mk * 3.0 * dy * dz;
    q[5] += mk * (3.0 * dz * dz - d2);
  }
  c->m = m;
  c->smax = smax;
  memcpy(c->q, q, sizeof q);
  memcpy(c->lo, lo, sizeof lo);
  memcpy(c->hi, hi, sizeof hi);
}

/* Parallel-axis sum of the children's moments about the new centre of mass: exact. */
static void node_moments(eng_tree *t, eng_tree_cell *c)
{
  const eng_tree_cell *ch = &t->cell[c->child];
  double m = 0.0, mx = 0.0, my = 0.0, mz = 0.0, smax = 0.0;
  double lo[3], hi[3];
  memcpy(lo, ch[0].lo, sizeof lo);
  memcpy(hi, ch[0].hi, sizeof hi);
  for (uint32_t k = 0; k < c->nchild; k++) {
    m += ch[k].m;
    mx += ch[k].m * ch[k].cx;
    my += ch[k].m * ch[k].cy;
    mz += ch[k].m * ch[k].cz;
    smax = eng_tree_max(smax, ch[k].smax);
    for (int d = 0; d < 3; d++) {
      lo[d] = eng_tree_min(lo[d], ch[k].lo[d]);
      hi[d] = eng_tree_max(hi[d], ch[k].hi[d]);
    }
  }
  if (m > 0.0) {
    c->cx = mx / m;
    c->cy = my / m;
    c->cz = mz / m;
  } else {
    c->cx = 0.5 * (lo[0] + hi[0]);
    c->cy = 0.5 * (lo[1] + hi[1]);
    c->cz = 0.5 * (lo[2] + hi[2]);
  }
  double q[6] = {0};
  for (uint32_t k = 0; k < c->nchild; k++) {
    double dx = ch[k].cx - c->cx, dy = ch[k].cy - c->cy, dz = ch[k].cz - c->cz;
    double d2 = dx * dx + dy * dy + dz * dz, mk = ch[k].m;
    q[0] += ch[k].q[0] + mk * (3.0 * dx * dx - d2);
    q[1] += ch[k].q[1] + mk * 3.0 * dx * dy;
    q[2] += ch[k].q[2] + mk * 3.0 * dx * dz;
    q[3] += ch[k].q[3] + mk * (3.0 * dy * dy - d2);
    q[4] += ch[k].q[4] + mk * 3.0 * dy * dz;
    q[5] += ch[k].q[5] + mk * (3.0 * dz * dz - d2);
  }
  c->m = m;
  c->smax = smax;
  memcpy(c->q, q, sizeof q);
  memcpy(c->lo, lo, sizeof lo);
  memcpy(c->hi, hi, sizeof hi);
}

void eng_tree_moments(eng_tree *t)
{
  group_boxes(t);
  for (size_t k = t->ncell; k-- > 0;) {
    eng_tree_cell *c = &t->cell[k];
    if (c->nchild == 0)
      leaf_moments(t, c);
    else
      node_moments(t, c);
    double b2 = 0.0, o2 = 0.0, l = 0.0;
    const double com[3] = {c->cx, c->cy, c->cz};
    for (int d = 0; d < 3; d++) {
      double e = eng_tree_max(com[d] - c->lo[d], c->hi[d] - com[d]);
      double o = com[d] - 0.5 * (c->lo[d] + c->hi[d]);
      b2 += e * e;
      o2 += o * o;
      l = eng_tree_max(l, c->hi[d] - c->lo[d]);
    }
    c->bmax = sqrt(b2);
    c->len = l;
    c->delta = sqrt(o2);
    eng_tree_wcell *w = &t->wc[k];
    w->cx = c->cx;
    w->cy = c->cy;
    w->cz = c->cz;
    w->len = c->len;
    w->delta = c->delta;
    w->reach = c->bmax + c->smax;
    w->child = c->child;
    w->nchild = c->nchild;
    w->count = c->count;
    w->first = c->first;
    t->wv[0][k] = w->cx;
    t->wv[1][k] = w->cy;
    t->wv[2][k] = w->cz;
    t->wv[3][k] = w->len;
    t->wv[4][k] = w->delta;
    t->wv[5][k] = w->reach;
    t->wchild[k] = w->child;
    t->wnchild[k] = w->nchild;
    t->wcount[k] = w->count;
    t->fmq[0][k] = (float)c->m;
    for (int q = 0; q < 6; q++) t->fmq[1 + q][k] = (float)c->q[q];
  }
}

void eng_tree_get_stats(const eng_tree *t, eng_tree_stats *st)
{
  memset(st, 0, sizeof *st);
  st->n = t->n;
  st->cells = t->ncell;
  for (size_t k = 0; k < t->ncell; k++) st->leaves += t->cell[k].nchild == 0;
  st->groups = t->ngroup;
  if (t->n) {
    st->p2p_per_particle = t->p2p / (double)t->n;
    st->m2p_per_particle = t->m2p / (double)t->n;
  }
  st->builds = t->builds;
  st->refits = t->refits;
}

double eng_tree_work(const eng_tree *t) { return t->p2p + 2.0 * t->m2p; }
