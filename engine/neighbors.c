/* Neighbour search: a uniform cell grid hashed by integer cell coordinates (memory grows
 * with N, never with the bounding box: docs/design.md section 3.2) and a Verlet list with skin,
 * sorted by (i, j) so that the contact sum has one canonical order. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "sim_internal.h"

void eng_pairs_free(eng_pairs *pr)
{
  free(pr->i);
  free(pr->j);
  for (int c = 0; c < ENG_H_COUNT; c++) free(pr->h[c]);
  memset(pr, 0, sizeof *pr);
}

/* Grows to at least cap, keeping the first pr->n entries. */
eng_status eng_pairs_reserve(eng_pairs *pr, size_t cap)
{
  if (cap <= pr->cap) return ENG_OK;
  size_t nc = cap + cap / 2 + 64;
  uint32_t *ni = realloc(pr->i, nc * sizeof *ni);
  if (!ni) return ENG_ERR_NOMEM;
  pr->i = ni;
  uint32_t *nj = realloc(pr->j, nc * sizeof *nj);
  if (!nj) return ENG_ERR_NOMEM;
  pr->j = nj;
  for (int c = 0; c < ENG_H_COUNT; c++) {
    double *nh = realloc(pr->h[c], nc * sizeof *nh);
    if (!nh) return ENG_ERR_NOMEM;
    pr->h[c] = nh;
  }
  pr->cap = nc;
  return ENG_OK;
}

void eng_grid_free(eng_grid *g)
{
  free(g->cx);
  free(g->cy);
  free(g->cz);
  free(g->cell);
  free(g->order);
  free(g->cstart);
  free(g->cfill);
  free(g->ckey);
  free(g->slot);
  free(g->rowc);
  for (int t = 0; t < ENG_MAX_THREADS; t++) {
    free(g->buf[t].i);
    free(g->buf[t].j);
  }
  memset(g, 0, sizeof *g);
}

size_t eng_grid_bytes(const eng_grid *g)
{
  size_t b = g->ncap * (3 * sizeof(int64_t) + 4 * sizeof(uint32_t) + 3 * sizeof(int64_t) +
                        sizeof(uint32_t)) +
             g->hcap * sizeof(int32_t);
  for (int t = 0; t < ENG_MAX_THREADS; t++) b += 2 * g->buf[t].cap * sizeof(uint32_t);
  return b;
}

static eng_status grid_reserve(eng_grid *g, size_t n)
{
  if (n <= g->ncap) return ENG_OK;
  eng_grid_free(g);
  size_t h = 16;
  while (h < 2 * n) h *= 2;
  g->cx = malloc(n * sizeof *g->cx);
  g->cy = malloc(n * sizeof *g->cy);
  g->cz = malloc(n * sizeof *g->cz);
  g->cell = malloc(n * sizeof *g->cell);
  g->order = malloc(n * sizeof *g->order);
  g->cstart = malloc(n * sizeof *g->cstart);
  g->cfill = malloc(n * sizeof *g->cfill);
  g->ckey = malloc(3 * n * sizeof *g->ckey);
  g->slot = malloc(h * sizeof *g->slot);
  g->rowc = malloc((n + 1) * sizeof *g->rowc);
  if (!g->cx || !g->cy || !g->cz || !g->cell || !g->order || !g->cstart || !g->cfill || !g->ckey ||
      !g->slot || !g->rowc) {
    eng_grid_free(g);
    return ENG_ERR_NOMEM;
  }
  g->ncap = n;
  g->hcap = h;
  return ENG_OK;
}

static uint64_t cell_hash(int64_t a, int64_t b, int64_t c)
{
  uint64_t h = (uint64_t)a * 0x9E3779B97F4A7C15ull;
  h ^= (uint64_t)b * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
  h ^= (uint64_t)c * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
  return h ^ (h >> 29);
}

static int32_t cell_find(const eng_grid *g, int64_t a, int64_t b, int64_t c)
{
  size_t mask = g->hcap - 1, k = cell_hash(a, b, c) & mask;
  for (;;) {
    int32_t s = g->slot[k];
    if (s < 0) return -1;
    const int64_t *key = g->ckey + 3 * (size_t)s;
    if (key[0] == a && key[1] == b && key[2] == c) return s;
    k = (k + 1) & mask;
  }
}

/* Cell coordinate of a position: floor(x / cell), clamped (NaN included) so that absurd
 * positions cannot overflow int64, with room for the +-1 of the neighbour cells; the
 * numerical guard reports them at the end of the step. */
static int64_t cell_of(double x, double inv)
{
  double q = floor(x * inv);
  if (!(q >= -4e18)) q = -4e18;
  if (q > 4e18) q = 4e18;
  return (int64_t)q;
}

static eng_status push_pair(struct eng_pbuf *b, uint32_t i, uint32_t j)
{
  if (b->n == b->cap) {
    size_t nc = b->cap ? 2 * b->cap : 1024;
    uint32_t *a = realloc(b->i, nc * sizeof *a);
    if (!a) return ENG_ERR_NOMEM;
    b->i = a;
    uint32_t *c = realloc(b->j, nc * sizeof *c);
    if (!c) return ENG_ERR_NOMEM;
    b->j = c;
    b->cap = nc;
  }
  b->i[b->n] = i;
  b->j[b->n] = j;
  b->n++;
  return ENG_OK;
}

/* Bins the particles: cells numbered in order of first appearance (deterministic). */
static size_t bin_particles(eng_grid *g, const eng_particles *p, double cell)
{
  size_t n = p->n, ncell = 0, mask = g->hcap - 1;
  double inv = 1.0 / cell;
  for (size_t k = 0; k < g->hcap; k++) g->slot[k] = -1;
  for (size_t i = 0; i < n; i++) {
    int64_t a = cell_of(p->x[i], inv), b = cell_of(p->y[i], inv), c = cell_of(p->z[i], inv);
    g->cx[i] = a;
    g->cy[i] = b;
    g->cz[i] = c;
    size_t k = cell_hash(a, b, c) & mask;
    int32_t s;
    for (;;) {
      s = g->slot[k];
      if (s < 0) {
        s = (int32_t)ncell++;
        g->slot[k] = s;
        g->ckey[3 * (size_t)s] = a;
        g->ckey[3 * (size_t)s + 1] = b;
        g->ckey[3 * (size_t)s + 2] = c;
        g->cfill[s] = 0;
        break;
      }
      const int64_t *key = g->ckey + 3 * (size_t)s;
      if (key[0] == a && key[1] == b && key[2] == c) break;
      k = (k + 1) & mask;
    }
    g->cell[i] = (uint32_t)s;
    g->cfill[s]++;
  }
  uint32_t acc = 0;
  for (size_t c = 0; c < ncell; c++) {
    g->cstart[c] = acc;
    acc += g->cfill[c];
    g->cfill[c] = 0;
  }
  for (size_t i = 0; i < n; i++) {
    uint32_t c = g->cell[i];
    g->order[g->cstart[c] + g->cfill[c]++] = (uint32_t)i;
  }
  return ncell;
}

/* Candidate pairs of cell c: inside the cell, and with the 13 neighbours of the forward
 * half shell (each neighbouring pair of cells is visited once); emitted as (min, max). */
static eng_status cell_pairs(const eng_grid *g, const eng_particles *p, size_t c, double skin,
                             struct eng_pbuf *buf)
{
  static const int8_t off[14][3] = {{0, 0, 0},   {1, 0, 0},  {-1, 1, 0}, {0, 1, 0},  {1, 1, 0},
                                    {-1, -1, 1}, {0, -1, 1}, {1, -1, 1}, {-1, 0, 1}, {0, 0, 1},
                                    {1, 0, 1},   {-1, 1, 1}, {0, 1, 1},  {1, 1, 1}};
  const int64_t *key = g->ckey + 3 * c;
  const uint32_t *ci = g->order + g->cstart[c];
  uint32_t ni = g->cfill[c];
  for (int k = 0; k < 14; k++) {
    int32_t o = k == 0 ? (int32_t)c
                       : cell_find(g, key[0] + off[k][0], key[1] + off[k][1], key[2] + off[k][2]);
    if (o < 0) continue;
    const uint32_t *cj = g->order + g->cstart[o];
    uint32_t nj = g->cfill[o];
    for (uint32_t a = 0; a < ni; a++) {
      uint32_t i = ci[a];
      double xi = p->x[i], yi = p->y[i], zi = p->z[i], si = p->s[i] + skin;
      for (uint32_t b = k == 0 ? a + 1 : 0; b < nj; b++) {
        uint32_t j = cj[b];
        if (p->fixed[i] && p->fixed[j]) continue;
        double rx = p->x[j] - xi, ry = p->y[j] - yi, rz = p->z[j] - zi;
        double cut = si + p->s[j];
        if (rx * rx + ry * ry + rz * rz < cut * cut) {
          eng_status st = push_pair(buf, i < j ? i : j, i < j ? j : i);
          if (st) return st;
        }
      }
    }
  }
  return ENG_OK;
}

/* Counting sort by i (the threads' buffers in turn), insertion sort of each (short) row by
 * j: pairs are unique, so the result does not depend on how they were split. */
static eng_status sort_pairs(eng_grid *g, eng_pairs *pr, size_t n, int nbuf)
{
  size_t np = 0;
  for (int t = 0; t < nbuf; t++) np += g->buf[t].n;
  eng_status st = eng_pairs_reserve(pr, np ? np : 1); /* never NULL arrays */
  if (st) return st;
  uint32_t *rc = g->rowc;
  memset(rc, 0, (n + 1) * sizeof *rc);
  for (int t = 0; t < nbuf; t++)
    for (size_t k = 0; k < g->buf[t].n; k++) rc[g->buf[t].i[k] + 1]++;
  for (size_t i = 0; i < n; i++) rc[i + 1] += rc[i];
  for (int t = 0; t < nbuf; t++)
    for (size_t k = 0; k < g->buf[t].n; k++) {
      uint32_t i = g->buf[t].i[k], at = rc[i]++;
      pr->i[at] = i;
      pr->j[at] = g->buf[t].j[k];
    }
  /* rc[i] is now the end of row i */
  size_t start = 0;
  for (size_t i = 0; i < n; i++) {
    size_t end = rc[i];
    for (size_t a = start + 1; a < end; a++) {
      uint32_t v = pr->j[a];
      size_t b = a;
      while (b > start && pr->j[b - 1] > v) {
        pr->j[b] = pr->j[b - 1];
        b--;
      }
      pr->j[b] = v;
    }
    start = end;
  }
  pr->n = np;
  for (int c = 0; c < ENG_H_COUNT; c++) memset(pr->h[c], 0, np * sizeof(double));
  return ENG_OK;
}

eng_status eng_neighbors_build(eng_grid *g, eng_pairs *pr, const eng_particles *p, double skin,
                               double smax, int nthreads)
{
  eng_status st = grid_reserve(g, p->n);
  if (st) return st;
  /* any pair within s_i + s_j + skin <= 2 smax + skin lies in adjacent cells */
  size_t ncell = bin_particles(g, p, 2 * smax + skin);
  const int T = nthreads > 1 ? nthreads : 1;
  eng_status sts[ENG_MAX_THREADS];
  /* thread t takes the cells t ncell / T .. (t + 1) ncell / T - 1 into its buffer */
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) num_threads(T) if (T > 1)
#endif
  for (int t = 0; t < T; t++) {
    struct eng_pbuf *b = &g->buf[t];
    b->n = 0;
    sts[t] = ENG_OK;
    size_t c1 = ncell * (size_t)(t + 1) / (size_t)T;
    for (size_t c = ncell * (size_t)t / (size_t)T; c < c1 && !sts[t]; c++)
      sts[t] = cell_pairs(g, p, c, skin, b);
  }
  for (int t = 0; t < T; t++)
    if (sts[t]) return sts[t];
  return sort_pairs(g, pr, p->n, T);
}
