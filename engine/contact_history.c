/* Contact history across neighbour-list rebuilds and re-sorts (docs/design.md section 3.2): the
 * springs of the live contacts move from the old list to the new one, matched by pair. */
#include <stdlib.h>
#include <string.h>
#include "sim_internal.h"

/* The first pair of the sorted list not before (a, b). */
static size_t lower_bound(const eng_pairs *pr, uint32_t a, uint32_t b)
{
  size_t lo = 0, hi = pr->n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (pr->i[mid] < a || (pr->i[mid] == a && pr->j[mid] < b))
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

long eng_pairs_find(const eng_pairs *pr, uint32_t a, uint32_t b)
{
  size_t lo = lower_bound(pr, a, b);
  if (lo < pr->n && pr->i[lo] == a && pr->j[lo] == b) return (long)lo;
  return -1;
}

static int live(const eng_pairs *pr, size_t k)
{
  return pr->h[ENG_H_NX][k] != 0 || pr->h[ENG_H_NY][k] != 0 || pr->h[ENG_H_NZ][k] != 0;
}

/* The history is stored in the frame p -> n of the pair (p the lower index). When the
 * re-sort swaps which of the two comes first, n, u and dW flip sign (docs/design.md section 7),
 * so n_old, S and theta_R flip; the twist rate n.dW does not, nor does theta_T. */
void eng_history_copy(const eng_pairs *old, size_t ko, eng_pairs *nw, size_t kn, int swap)
{
  double sg = swap ? -1.0 : 1.0;
  for (int c = 0; c < ENG_H_COUNT; c++)
    nw->h[c][kn] = c == ENG_H_TT ? old->h[c][ko] : sg * old->h[c][ko];
}

/* Each old pair's history goes to its own new pair, so the old list splits over the
 * threads (contiguous ranges) with no order between them. */
void eng_history_carry(const eng_pairs *old, eng_pairs *nw, const uint32_t *iperm, int nthreads)
{
  const int T = nthreads > 1 ? nthreads : 1;
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) num_threads(T) if (T > 1)
#endif
  for (int t = 0; t < T; t++) {
    size_t k0 = old->n * (size_t)t / (size_t)T, k1 = old->n * (size_t)(t + 1) / (size_t)T;
    if (!iperm) { /* same order: both lists sorted by (i, j), merge */
      size_t kn = k0 < k1 ? lower_bound(nw, old->i[k0], old->j[k0]) : 0;
      for (size_t ko = k0; ko < k1; ko++) {
        if (!live(old, ko)) continue;
        uint32_t a = old->i[ko], b = old->j[ko];
        while (kn < nw->n && (nw->i[kn] < a || (nw->i[kn] == a && nw->j[kn] < b))) kn++;
        if (kn < nw->n && nw->i[kn] == a && nw->j[kn] == b) eng_history_copy(old, ko, nw, kn, 0);
      }
      continue;
    }
    /* re-sorted: look every live pair up in the new list (a few per particle, log n) */
    for (size_t ko = k0; ko < k1; ko++) {
      if (!live(old, ko)) continue;
      uint32_t a = iperm[old->i[ko]], b = iperm[old->j[ko]];
      int swap = a > b;
      long kn = swap ? eng_pairs_find(nw, b, a) : eng_pairs_find(nw, a, b);
      if (kn >= 0) eng_history_copy(old, ko, nw, (size_t)kn, swap);
    }
  }
}
