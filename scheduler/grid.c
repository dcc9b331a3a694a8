/* Grid ordering. The default "interleaved" order dispatches a coarse sub-grid first and
 * refines it level by level (binary subdivision of every axis), so that a campaign cut
 * short still gives a map that spans the whole (q, V_inf) plane. */
#define _GNU_SOURCE
#include <stdlib.h>
#include <string.h>

#include "sch.h"

/* Level of each index of an axis of size d under binary subdivision: the two ends are
 * level 0, the midpoint of each interval of level k is level k + 1. rank[] is the BFS
 * position, the tie-break inside a level. */
static void axis_levels(size_t d, int *level, size_t *rank)
{
  for (size_t i = 0; i < d; i++) level[i] = -1;
  size_t(*q)[2] = malloc((2 * d + 2) * sizeof *q);
  if (!q) abort();
  size_t head = 0, tail = 0, r = 0;
  level[0] = 0;
  rank[0] = r++;
  if (d > 1) {
    level[d - 1] = 0;
    rank[d - 1] = r++;
    q[tail][0] = 0;
    q[tail++][1] = d - 1;
  }
  while (head < tail) {
    size_t a = q[head][0], b = q[head][1];
    head++;
    if (b - a < 2) continue;
    size_t m = (a + b) / 2;
    int lv = (level[a] > level[b] ? level[a] : level[b]) + 1;
    if (level[m] < 0) {
      level[m] = lv;
      rank[m] = r++;
    }
    q[tail][0] = a;
    q[tail++][1] = m;
    q[tail][0] = m;
    q[tail++][1] = b;
  }
  free(q);
}

typedef struct key {
  size_t point;
  int maxlv, sumlv;
  size_t *ranks; /* na entries */
} key;

static size_t g_na;

static int key_cmp(const void *a, const void *b)
{
  const key *x = a, *y = b;
  if (x->maxlv != y->maxlv) return x->maxlv < y->maxlv ? -1 : 1;
  if (x->sumlv != y->sumlv) return x->sumlv < y->sumlv ? -1 : 1;
  for (size_t i = 0; i < g_na; i++)
    if (x->ranks[i] != y->ranks[i]) return x->ranks[i] < y->ranks[i] ? -1 : 1;
  return x->point < y->point ? -1 : x->point > y->point;
}

void sch_grid_interleave(size_t n, size_t na, const size_t *idx, const size_t *dims, size_t *perm)
{
  int **lv = calloc(na + 1, sizeof *lv);
  size_t **rk = calloc(na + 1, sizeof *rk);
  key *k = calloc(n + 1, sizeof *k);
  size_t *ranks = calloc(n * na + 1, sizeof *ranks);
  if (!lv || !rk || !k || !ranks) abort();
  for (size_t a = 0; a < na; a++) {
    lv[a] = calloc(dims[a], sizeof **lv);
    rk[a] = calloc(dims[a], sizeof **rk);
    if (!lv[a] || !rk[a]) abort();
    axis_levels(dims[a], lv[a], rk[a]);
  }
  for (size_t p = 0; p < n; p++) {
    k[p].point = p;
    k[p].ranks = ranks + p * na;
    for (size_t a = 0; a < na; a++) {
      size_t i = idx[p * na + a];
      int l = lv[a][i];
      if (l > k[p].maxlv) k[p].maxlv = l;
      k[p].sumlv += l;
      k[p].ranks[a] = rk[a][i];
    }
  }
  g_na = na;
  qsort(k, n, sizeof *k, key_cmp);
  for (size_t p = 0; p < n; p++) perm[p] = k[p].point;
  for (size_t a = 0; a < na; a++) {
    free(lv[a]);
    free(rk[a]);
  }
  free(lv);
  free(rk);
  free(k);
  free(ranks);
}
