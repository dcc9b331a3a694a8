/* Clumps by friends-of-friends (docs/design.md section 7): i and j are friends when
 * |r_i - r_j| <= L (s_i + s_j). A cell grid of side 2 L max(s) guarantees that friends lie
 * in the same or adjacent cells; the grid is "hashed" by sorting the occupied cells' keys,
 * so memory is O(N) however far the fragments have spread. Union-find joins friends. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "engine.h"

typedef struct cell_item {
  int64_t k[3]; /* cell key */
  size_t i;     /* particle index */
} cell_item;

static size_t uf_find(size_t *parent, size_t i)
{
  while (parent[i] != i) {
    parent[i] = parent[parent[i]]; /* path halving keeps trees flat */
    i = parent[i];
  }
  return i;
}

static void uf_union(size_t *parent, size_t *size, size_t a, size_t b)
{
  a = uf_find(parent, a);
  b = uf_find(parent, b);
  if (a == b) return;
  if (size[a] < size[b]) {
    size_t t = a;
    a = b;
    b = t;
  }
  parent[b] = a;
  size[a] += size[b];
}

static int key_cmp(const int64_t *a, const int64_t *b)
{
  for (int d = 0; d < 3; d++) {
    if (a[d] != b[d]) return a[d] < b[d] ? -1 : 1;
  }
  return 0;
}

static int item_cmp(const void *pa, const void *pb)
{
  const cell_item *a = pa, *b = pb;
  int c = key_cmp(a->k, b->k);
  if (c) return c;
  return (a->i > b->i) - (a->i < b->i);
}

typedef struct id_item {
  uint64_t id;
  size_t i;
} id_item;

static int id_cmp(const void *pa, const void *pb)
{
  const id_item *a = pa, *b = pb;
  return (a->id > b->id) - (a->id < b->id);
}

typedef struct tmp_clump {
  double mass;
  size_t first; /* rank (in id order) of the first member: the smallest id */
  size_t count;
} tmp_clump;

static int tmp_cmp(const void *pa, const void *pb)
{
  const tmp_clump *a = pa, *b = pb;
  if (a->mass != b->mass) return a->mass > b->mass ? -1 : 1;
  return (a->first > b->first) - (a->first < b->first);
}

static eng_status nomem(eng_clumps *out, char *err, size_t errlen)
{
  eng_clumps_free(out);
  if (err) snprintf(err, errlen, "clumps: out of memory");
  return ENG_ERR_NOMEM;
}

/* From the union-find forest to the numbered partition: members in id order, clumps by
 * decreasing mass (summed in id order, so independent of the particle order), ties by the
 * smallest id. */
static eng_status number_clumps(const eng_particles *p, size_t *parent, eng_clumps *out, char *err,
                                size_t errlen)
{
  size_t n = p->n;
  id_item *order = malloc(n * sizeof *order);
  size_t *tmp_of_root = malloc(n * sizeof *tmp_of_root); /* later: per-clump cursor */
  tmp_clump *tc = malloc(n * sizeof *tc);
  size_t *rank = malloc(n * sizeof *rank);
  out->n = n;
  out->label = malloc(n * sizeof *out->label);
  out->member = malloc(n * sizeof *out->member);
  out->start = malloc((n + 1) * sizeof *out->start);
  out->mass = malloc(n * sizeof *out->mass);
  if (!order || !tmp_of_root || !tc || !rank || !out->label || !out->member || !out->start ||
      !out->mass) {
    free(order);
    free(tmp_of_root);
    free(tc);
    free(rank);
    return nomem(out, err, errlen);
  }
  for (size_t i = 0; i < n; i++) {
    order[i].id = p->id[i];
    order[i].i = i;
    tmp_of_root[i] = SIZE_MAX;
  }
  qsort(order, n, sizeof *order, id_cmp);
  /* temporary clumps are created in order of their smallest id: tc[t].first = t */
  size_t nt = 0;
  for (size_t r = 0; r < n; r++) {
    size_t i = order[r].i, root = uf_find(parent, i);
    if (tmp_of_root[root] == SIZE_MAX) {
      tmp_of_root[root] = nt;
      tc[nt].mass = 0.0;
      tc[nt].first = nt;
      tc[nt].count = 0;
      nt++;
    }
    tmp_clump *c = &tc[tmp_of_root[root]];
    c->mass += p->m[i];
    c->count++;
  }
  qsort(tc, nt, sizeof *tc, tmp_cmp);
  for (size_t k = 0; k < nt; k++) rank[tc[k].first] = k; /* temporary -> final index */
  out->nclumps = nt;
  out->start[0] = 0;
  for (size_t k = 0; k < nt; k++) {
    out->start[k + 1] = out->start[k] + tc[k].count;
    out->mass[k] = tc[k].mass;
  }
  for (size_t i = 0; i < n; i++) out->label[i] = rank[tmp_of_root[uf_find(parent, i)]];
  size_t *cursor = tmp_of_root;
  for (size_t k = 0; k < nt; k++) cursor[k] = out->start[k];
  for (size_t r = 0; r < n; r++) {
    size_t i = order[r].i;
    out->member[cursor[out->label[i]]++] = i;
  }
  free(order);
  free(tmp_of_root);
  free(tc);
  free(rank);
  return ENG_OK;
}

static eng_status check_input(const eng_particles *p, double link, eng_clumps *out, double *smax,
                              char *err, size_t errlen)
{
  memset(out, 0, sizeof *out);
  if (!(link > 0.0) || !isfinite(link)) {
    if (err) snprintf(err, errlen, "analysis.link: must be a finite number > 0, got %g", link);
    return ENG_ERR_CONFIG;
  }
  double sm = 0.0;
  for (size_t i = 0; i < p->n; i++) {
    if (!isfinite(p->x[i]) || !isfinite(p->y[i]) || !isfinite(p->z[i])) {
      if (err)
        snprintf(err, errlen, "clumps: particle %zu (id %llu) has a non-finite position", i,
                 (unsigned long long)p->id[i]);
      return ENG_ERR_NUMERICAL;
    }
    if (!(p->s[i] > 0.0) || !isfinite(p->s[i])) {
      if (err)
        snprintf(err, errlen, "clumps: particle %zu (id %llu) radius must be > 0, got %g", i,
                 (unsigned long long)p->id[i], p->s[i]);
      return ENG_ERR_CONFIG;
    }
    if (p->s[i] > sm) sm = p->s[i];
  }
  *smax = sm;
  return ENG_OK;
}

static int linked(const eng_particles *p, size_t i, size_t j, double link)
{
  double dx = p->x[i] - p->x[j], dy = p->y[i] - p->y[j], dz = p->z[i] - p->z[j];
  double l = link * (p->s[i] + p->s[j]);
  return dx * dx + dy * dy + dz * dz <= l * l;
}

/* Links the particles of cells c and o (o != c). */
static void link_cells(const eng_particles *p, const cell_item *it, const size_t *cstart, size_t c,
                       size_t o, double link, size_t *parent, size_t *size)
{
  for (size_t a = cstart[c]; a < cstart[c + 1]; a++) {
    for (size_t b = cstart[o]; b < cstart[o + 1]; b++) {
      if (linked(p, it[a].i, it[b].i, link)) uf_union(parent, size, it[a].i, it[b].i);
    }
  }
}

eng_status eng_clumps_find(const eng_particles *p, double link, eng_clumps *out, char *err,
                           size_t errlen)
{
  double smax;
  eng_status st = check_input(p, link, out, &smax, err, errlen);
  if (st != ENG_OK) return st;
  size_t n = p->n;
  if (n == 0) return ENG_OK;
  double side = 2.0 * link * smax, inv = 1.0 / side;
  cell_item *it = malloc(n * sizeof *it);
  size_t *cstart = malloc((n + 1) * sizeof *cstart);
  size_t *parent = malloc(n * sizeof *parent);
  size_t *size = malloc(n * sizeof *size);
  if (!it || !cstart || !parent || !size) {
    free(it);
    free(cstart);
    free(parent);
    free(size);
    return nomem(out, err, errlen);
  }
  for (size_t i = 0; i < n; i++) {
    double c[3] = {p->x[i] * inv, p->y[i] * inv, p->z[i] * inv};
    for (int d = 0; d < 3; d++) {
      if (fabs(c[d]) > 4.0e18) { /* beyond int64 cell keys: 4e18 cells of >= metres */
        free(it);
        free(cstart);
        free(parent);
        free(size);
        if (err)
          snprintf(err, errlen,
                   "clumps: particle %zu is %g m from the origin, "
                   "beyond the cell grid's range",
                   i, fabs(c[d]) * side);
        return ENG_ERR_NUMERICAL;
      }
      it[i].k[d] = (int64_t)floor(c[d]);
    }
    it[i].i = i;
    parent[i] = i;
    size[i] = 1;
  }
  qsort(it, n, sizeof *it, item_cmp);
  size_t ncell = 0;
  for (size_t a = 0; a < n; a++) {
    if (a == 0 || key_cmp(it[a].k, it[a - 1].k) != 0) cstart[ncell++] = a;
  }
  cstart[ncell] = n;
  /* Each adjacent pair of cells once: the same cell, (0, 0, +1), and the rows
   * (dx, dy) = (0, 1), (1, -1), (1, 0), (1, 1) with dz = -1..1. Cells are sorted
   * lexicographically, so the first cell at or after (kx + dx, ky + dy, kz - 1) only moves
   * forward as c does: one cursor per row makes the search O(cells) in all. */
  static const int row[4][2] = {{0, 1}, {1, -1}, {1, 0}, {1, 1}};
  size_t cur[4] = {0, 0, 0, 0};
  for (size_t c = 0; c < ncell; c++) {
    const int64_t *k = it[cstart[c]].k;
    for (size_t a = cstart[c]; a < cstart[c + 1]; a++) { /* pairs inside the cell */
      for (size_t b = a + 1; b < cstart[c + 1]; b++) {
        if (linked(p, it[a].i, it[b].i, link)) uf_union(parent, size, it[a].i, it[b].i);
      }
    }
    if (c + 1 < ncell) {
      const int64_t *k1 = it[cstart[c + 1]].k;
      if (k1[0] == k[0] && k1[1] == k[1] && k1[2] == k[2] + 1)
        link_cells(p, it, cstart, c, c + 1, link, parent, size);
    }
    for (int r = 0; r < 4; r++) {
      int64_t lo[3] = {k[0] + row[r][0], k[1] + row[r][1], k[2] - 1};
      while (cur[r] < ncell && key_cmp(it[cstart[cur[r]]].k, lo) < 0) cur[r]++;
      for (size_t o = cur[r]; o < ncell; o++) {
        const int64_t *ko = it[cstart[o]].k;
        if (ko[0] != lo[0] || ko[1] != lo[1] || ko[2] > k[2] + 1) break;
        link_cells(p, it, cstart, c, o, link, parent, size);
      }
    }
  }
  free(it);
  free(cstart);
  free(size);
  st = number_clumps(p, parent, out, err, errlen);
  free(parent);
  return st;
}

eng_status eng_clumps_find_direct(const eng_particles *p, double link, eng_clumps *out, char *err,
                                  size_t errlen)
{
  double smax;
  eng_status st = check_input(p, link, out, &smax, err, errlen);
  if (st != ENG_OK) return st;
  size_t n = p->n;
  if (n == 0) return ENG_OK;
  size_t *parent = malloc(n * sizeof *parent);
  size_t *size = malloc(n * sizeof *size);
  if (!parent || !size) {
    free(parent);
    free(size);
    return nomem(out, err, errlen);
  }
  for (size_t i = 0; i < n; i++) {
    parent[i] = i;
    size[i] = 1;
  }
  for (size_t i = 0; i < n; i++) {
    for (size_t j = i + 1; j < n; j++) {
      if (linked(p, i, j, link)) uf_union(parent, size, i, j);
    }
  }
  free(size);
  st = number_clumps(p, parent, out, err, errlen);
  free(parent);
  return st;
}

void eng_clumps_free(eng_clumps *c)
{
  if (!c) return;
  free(c->label);
  free(c->start);
  free(c->member);
  free(c->mass);
  memset(c, 0, sizeof *c);
}
