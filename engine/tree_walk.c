/* Tree walk: one interaction list per target group, then the kernels.
 *
 * For each group (consecutive sibling cells, up to ENG_TREE_GROUP particles) the walk
 * (hierarchical: see classify below)
 * collects accepted cells (quadrupole, M2P) and opened leaves (exact softened P2P),
 * gathers them into contiguous SoA buffers, and every target of the group loops over
 * both buffers. Acceptance (eng_gravity.h): d > l/theta + delta (Barnes 1994's form of
 * the Barnes-Hut rule l/d < theta, l the cell box's longest side, delta the offset of
 * its centre of mass from the box centre, which guards lopsided cells), with d the
 * distance from the cell's centre of mass to the group's box, and d - bmax >=
 * smax_group + smax_cell so that no pair inside a multipole is within the spline's
 * support (the multipole is the Newtonian expansion, the pair sum the softened kernel).
 * Accepted cells of at most ENG_TREE_P2P_CELL particles are summed exactly instead.
 *
 * Quadrupole about the cell's centre of mass, for r = x_target - com:
 *   phi = -G [M/r + (1/2) r.Q.r / r^5]
 *   a   = -G [M/r^3 + (5/2) r.Q.r / r^7] r + G Q.r / r^5
 * (Q traceless, Q = sum m (3 d d - d^2 1); the dipole vanishes about the centre of mass).
 *
 * Kernels. Plain C in double precision by default. When the compiler targets AVX-512
 * (-march=native, build-bench) the kernels run in single precision, 16 lanes, as
 * pkdgrav3 does: coordinates are taken relative to the group's box centre before the
 * conversion, so for a group ~100 m across and sources within ~1 km the position
 * error is ~6e-5 m; each interaction then carries a relative error ~1e-6, three
 * orders below the truncation error the opening angle allows, and the sums are
 * finished in double. In the pair sum rsqrt14 plus one Newton step gives 2^-24
 * relative, the float limit. The multipole kernel uses rsqrt14 as it is (2^-14 = 6e-5
 * relative in 1/r, 2e-4 in 1/r^3 per accepted cell): below the truncation error each
 * accepted cell may carry (~1e-2 at the opening limit), and measured to leave the RMS
 * error unchanged (3.5e-4 vs 3.6e-4 at theta 0.5, N = 1e4) while the walk gets ~15 %
 * faster (bench_gravity). The quadrupole term is formed as (Q n) r^-4 with n = r/|r|
 * so that nothing underflows single precision out to r ~ 1e9 m. The spline
 * (overlapping pairs) is evaluated for whole vectors, both pieces blended, only in
 * vectors that hold such a pair. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "engine.h"
#include "tree_internal.h"
#include "gravity_kernel.h"
#if defined(__AVX512F__)
#include <immintrin.h>
#define WALK_FLOAT 1
#else
#define WALK_FLOAT 0
#endif

typedef struct walk_lists {
  size_t nlp, nlc; /* cells in t->lp (P2P) and t->lc (M2P) */
  size_t np, nc;   /* particles gathered for P2P, cells gathered for M2P */
} walk_lists;

void eng_tree_walk_free(eng_tree *t)
{
  free(t->lp);
  free(t->lc);
  free(t->pend);
  t->lp = t->lc = t->pend = NULL;
  t->pendcap = 0;
  double **d[] = {&t->bx, &t->by,    &t->bz,    &t->bm,    &t->bs,    &t->cx,    &t->cy,   &t->cz,
                  &t->cm, &t->cq[0], &t->cq[1], &t->cq[2], &t->cq[3], &t->cq[4], &t->cq[5]};
  for (size_t k = 0; k < sizeof d / sizeof d[0]; k++) {
    free(*d[k]);
    *d[k] = NULL;
  }
  for (int k = 0; k < 5; k++) {
    free(t->fb[k]);
    t->fb[k] = NULL;
  }
  for (int k = 0; k < 10; k++) {
    free(t->fc[k]);
    t->fc[k] = NULL;
  }
  t->lpcap = t->bufcap = t->cbufcap = 0;
}

static int grow(void **p, size_t n, size_t size)
{
  void *v = realloc(*p, n * size);
  if (!v) return -1;
  *p = v;
  return 0;
}

/* Worst cases: every cell in one list, every particle in the P2P buffer. */
static int reserve(eng_tree *t)
{
  int bad = 0;
  if (t->lpcap < t->ncell) {
    bad |= grow((void **)&t->lp, t->ncell, sizeof *t->lp);
    bad |= grow((void **)&t->lc, t->ncell, sizeof *t->lc);
    if (!bad) t->lpcap = t->ncell;
  }
  /* a level's undecided cells are distinct cells, and there are at most
   * ENG_TREE_LEVELS + 1 levels */
  size_t pc = (ENG_TREE_LEVELS + 2) * t->ncell;
  if (t->pendcap < pc) {
    bad |= grow((void **)&t->pend, pc, sizeof *t->pend);
    if (!bad) t->pendcap = pc;
  }
  if (t->bufcap < t->n) {
    if (WALK_FLOAT)
      for (int k = 0; k < 5; k++) bad |= grow((void **)&t->fb[k], t->n, sizeof(float));
    else {
      double **d[] = {&t->bx, &t->by, &t->bz, &t->bm, &t->bs};
      for (int k = 0; k < 5; k++) bad |= grow((void **)d[k], t->n, sizeof(double));
    }
    if (!bad) t->bufcap = t->n;
  }
  if (t->cbufcap < t->ncell) {
    if (WALK_FLOAT)
      for (int k = 0; k < 10; k++) bad |= grow((void **)&t->fc[k], t->ncell, sizeof(float));
    else {
      double **d[] = {&t->cx,    &t->cy,    &t->cz,    &t->cm,    &t->cq[0],
                      &t->cq[1], &t->cq[2], &t->cq[3], &t->cq[4], &t->cq[5]};
      for (int k = 0; k < 10; k++) bad |= grow((void **)d[k], t->ncell, sizeof(double));
    }
    if (!bad) t->cbufcap = t->ncell;
  }
  return bad ? -1 : 0;
}

/* The walk is hierarchical (the "check list" of pkdgrav): a big target cell T
 * classifies the cells handed down by its parent against its own box. Accepted for T
 * means accepted for every group inside T (a group's box is inside T's, so its distance
 * is larger, and its smax is not larger): the cell joins the lists every group below T
 * inherits. Failing even at T's farthest corner means failing for every group inside T:
 * the cell is opened at once. Anything else stays undecided and is handed down. At a
 * group every cell is decided (accepted, or opened down to leaves, which are summed
 * exactly), so the lists are exactly those of a walk from the root for each group,
 * found with a fraction of the visits. */
typedef struct box_t {
  double lo[3], hi[3], smax;
} box_t;

#if defined(__AVX512F__) && defined(__AVX512VL__)
/* The same decisions as below, for all children of a cell at once (at most 8: one
 * vector of doubles); the work list holds blocks of consecutive cells. */
static void classify(eng_tree *t, const box_t *b, double inv_t, int final, const uint32_t *in,
                     size_t nin, uint32_t *out, size_t *nout, walk_lists *L)
{
  uint32_t sf[8 * (ENG_TREE_LEVELS + 2)], sn[8 * (ENG_TREE_LEVELS + 2)];
  size_t next = 0, no = 0;
  int sp = 0;
  const __m512d zero = _mm512_setzero_pd(), vt = _mm512_set1_pd(inv_t);
  const __m512d lx = _mm512_set1_pd(b->lo[0]), ly = _mm512_set1_pd(b->lo[1]),
                lz = _mm512_set1_pd(b->lo[2]), hx = _mm512_set1_pd(b->hi[0]),
                hy = _mm512_set1_pd(b->hi[1]), hz = _mm512_set1_pd(b->hi[2]);
  const __m512d sm = _mm512_set1_pd(b->smax);
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i p2pc = _mm256_set1_epi32(ENG_TREE_P2P_CELL), izero = _mm256_setzero_si256();
  for (;;) {
    uint32_t f, n;
    if (sp > 0) {
      sp--;
      f = sf[sp];
      n = sn[sp];
    } else if (next < nin) {
      f = in[next++];
      n = 1;
    } else
      break;
    __mmask8 k = (__mmask8)((1u << n) - 1);
    __m512d cx = _mm512_maskz_loadu_pd(k, t->wv[0] + f),
            cy = _mm512_maskz_loadu_pd(k, t->wv[1] + f);
    __m512d cz = _mm512_maskz_loadu_pd(k, t->wv[2] + f),
            ln = _mm512_maskz_loadu_pd(k, t->wv[3] + f);
    __m512d dl = _mm512_maskz_loadu_pd(k, t->wv[4] + f),
            re = _mm512_maskz_loadu_pd(k, t->wv[5] + f);
    __m512d nx = _mm512_max_pd(zero, _mm512_max_pd(_mm512_sub_pd(lx, cx), _mm512_sub_pd(cx, hx)));
    __m512d ny = _mm512_max_pd(zero, _mm512_max_pd(_mm512_sub_pd(ly, cy), _mm512_sub_pd(cy, hy)));
    __m512d nz = _mm512_max_pd(zero, _mm512_max_pd(_mm512_sub_pd(lz, cz), _mm512_sub_pd(cz, hz)));
    __m512d d2 = _mm512_fmadd_pd(nz, nz, _mm512_fmadd_pd(ny, ny, _mm512_mul_pd(nx, nx)));
    __m512d rc = _mm512_fmadd_pd(ln, vt, dl), sep = _mm512_add_pd(re, sm);
    __mmask8 acc = _mm512_mask_cmp_pd_mask(k, d2, _mm512_mul_pd(rc, rc), _CMP_GT_OQ) &
                   _mm512_mask_cmp_pd_mask(k, d2, _mm512_mul_pd(sep, sep), _CMP_GE_OQ);
    __m256i idx = _mm256_add_epi32(_mm256_set1_epi32((int)f), lane);
    __m256i cnt = _mm256_maskz_loadu_epi32(k, t->wcount + f);
    __m256i nch = _mm256_maskz_loadu_epi32(k, t->wnchild + f);
    __mmask8 big = acc & _mm256_cmpgt_epu32_mask(cnt, p2pc);
    __mmask8 small = acc & (__mmask8)~big;
    _mm256_mask_compressstoreu_epi32(t->lc + L->nlc, big, idx);
    L->nlc += (size_t)__builtin_popcount(big);
    _mm256_mask_compressstoreu_epi32(t->lp + L->nlp, small, idx);
    L->nlp += (size_t)__builtin_popcount(small);
    __mmask8 fail = k & (__mmask8)~acc;
    if (!fail) continue;
    if (!final) {
      /* the opening rule fails at T's farthest corner: it fails for every group
       * inside T (the softening rule depends on the group's smax: not used here) */
      __m512d fx = _mm512_max_pd(_mm512_sub_pd(cx, lx), _mm512_sub_pd(hx, cx));
      __m512d fy = _mm512_max_pd(_mm512_sub_pd(cy, ly), _mm512_sub_pd(hy, cy));
      __m512d fz = _mm512_max_pd(_mm512_sub_pd(cz, lz), _mm512_sub_pd(hz, cz));
      __m512d far2 = _mm512_fmadd_pd(fz, fz, _mm512_fmadd_pd(fy, fy, _mm512_mul_pd(fx, fx)));
      __mmask8 all = _mm512_mask_cmp_pd_mask(fail, far2, _mm512_mul_pd(rc, rc), _CMP_LE_OQ);
      __mmask8 undec = fail & (__mmask8)~all;
      _mm256_mask_compressstoreu_epi32(out + no, undec, idx);
      no += (size_t)__builtin_popcount(undec);
      fail = all;
    }
    __mmask8 leaf = fail & _mm256_cmpeq_epu32_mask(nch, izero);
    _mm256_mask_compressstoreu_epi32(t->lp + L->nlp, leaf, idx);
    L->nlp += (size_t)__builtin_popcount(leaf);
    for (unsigned open = fail & (__mmask8)~leaf; open; open &= open - 1) {
      uint32_t ci = f + (uint32_t)__builtin_ctz(open);
      sf[sp] = t->wchild[ci];
      sn[sp] = t->wnchild[ci];
      sp++;
    }
  }
  *nout = no;
}
#else
static void classify(eng_tree *t, const box_t *b, double inv_t, int final, const uint32_t *in,
                     size_t nin, uint32_t *out, size_t *nout, walk_lists *L)
{
  uint32_t stack[8 * (ENG_TREE_LEVELS + 2)];
  size_t next = 0, no = 0;
  int sp = 0;
  for (;;) {
    uint32_t ci;
    if (sp > 0)
      ci = stack[--sp];
    else if (next < nin)
      ci = in[next++];
    else
      break;
    const eng_tree_wcell *c = &t->wc[ci];
    double nx = eng_tree_max(0.0, eng_tree_max(b->lo[0] - c->cx, c->cx - b->hi[0]));
    double ny = eng_tree_max(0.0, eng_tree_max(b->lo[1] - c->cy, c->cy - b->hi[1]));
    double nz = eng_tree_max(0.0, eng_tree_max(b->lo[2] - c->cz, c->cz - b->hi[2]));
    double d2 = nx * nx + ny * ny + nz * nz;
    double rc = c->len * inv_t + c->delta, sep = c->reach + b->smax;
    if (d2 > rc * rc && d2 >= sep * sep) {
      if (c->count > ENG_TREE_P2P_CELL)
        t->lc[L->nlc++] = ci;
      else
        t->lp[L->nlp++] = ci;
      continue;
    }
    if (!final) {
      /* the opening rule fails at T's farthest corner: it fails for every group
       * inside T (the softening rule depends on the group's smax: not used here) */
      double fx = eng_tree_max(c->cx - b->lo[0], b->hi[0] - c->cx);
      double fy = eng_tree_max(c->cy - b->lo[1], b->hi[1] - c->cy);
      double fz = eng_tree_max(c->cz - b->lo[2], b->hi[2] - c->cz);
      int fails_all = fx * fx + fy * fy + fz * fz <= rc * rc;
      if (!fails_all) {
        out[no++] = ci;
        continue;
      } /* undecided */
    }
    if (c->nchild == 0) {
      t->lp[L->nlp++] = ci;
      continue;
    }
    for (uint32_t k = 0; k < c->nchild; k++) stack[sp++] = c->child + k;
  }
  *nout = no;
}
#endif
#if WALK_FLOAT
/* Gathers the lists into float buffers relative to (ox, oy, oz). */
static void gather(eng_tree *t, walk_lists *L, double ox, double oy, double oz)
{
  size_t o = 0;
  float *bx = t->fb[0], *by = t->fb[1], *bz = t->fb[2], *bm = t->fb[3], *bs = t->fb[4];
  for (size_t k = 0; k < L->nlp;) {
    /* sibling leaves are often listed one after the other: convert whole runs */
    uint32_t a = t->wc[t->lp[k]].first, e = a + t->wc[t->lp[k]].count;
    for (k++; k < L->nlp && t->wc[t->lp[k]].first == e; k++) e += t->wc[t->lp[k]].count;
    const double *x = t->x + a, *y = t->y + a, *z = t->z + a, *m = t->m + a, *s = t->s + a;
    float *px = bx + o, *py = by + o, *pz = bz + o, *pm = bm + o, *ps = bs + o;
    uint32_t n = e - a;
    for (uint32_t i = 0; i < n; i++) {
      px[i] = (float)(x[i] - ox);
      py[i] = (float)(y[i] - oy);
      pz[i] = (float)(z[i] - oz);
      pm[i] = (float)m[i];
      ps[i] = (float)s[i];
    }
    o += n;
  }
  L->np = o;
  const double *wx = t->wv[0], *wy = t->wv[1], *wz = t->wv[2];
  for (size_t k = 0; k < L->nlc; k++) {
    uint32_t ci = t->lc[k];
    t->fc[0][k] = (float)(wx[ci] - ox);
    t->fc[1][k] = (float)(wy[ci] - oy);
    t->fc[2][k] = (float)(wz[ci] - oz);
    for (int q = 0; q < 7; q++) t->fc[3 + q][k] = t->fmq[q][ci];
  }
  L->nc = L->nlc;
}

static inline __m512 rsqrt_nr(__m512 x)
{
  __m512 y = _mm512_rsqrt14_ps(x);
  __m512 hx = _mm512_mul_ps(_mm512_set1_ps(0.5f), x);
  return _mm512_mul_ps(y, _mm512_fnmadd_ps(hx, _mm512_mul_ps(y, y), _mm512_set1_ps(1.5f)));
}

/* Lane sum in double: the float lanes hold partial sums of ~1/16 of the terms each. */
static inline double hsum(__m512 v)
{
  __m512d lo = _mm512_cvtps_pd(_mm512_castps512_ps256(v));
  __m512d hi = _mm512_cvtps_pd(_mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(v), 1)));
  return _mm512_reduce_add_pd(_mm512_add_pd(lo, hi));
}

static inline __mmask16 tail(size_t n, size_t j)
{
  return n - j >= 16 ? (__mmask16)0xffff : (__mmask16)((1u << (n - j)) - 1);
}

/* Overwrites fac and pot in the lanes `near` with the spline of gravity_kernel.h,
 * both pieces evaluated and blended (single precision: the outer piece's terms of
 * size ~20 cancel to ~1, so ~1e-6 relative, far below the tree's error). */
static inline void spline_lanes(__mmask16 near, __m512 r2, __m512 rinv, __m512 hs, __m512 *fac,
                                __m512 *pot)
{
#define C(v) _mm512_set1_ps((float)(v))
  __m512 hinv = _mm512_div_ps(C(1.0), hs);
  __m512 r = _mm512_mul_ps(r2, rinv), u = _mm512_mul_ps(r, hinv), u2 = _mm512_mul_ps(u, u);
  __m512 h3 = _mm512_mul_ps(hinv, _mm512_mul_ps(hinv, hinv));
  __m512 ri3 = _mm512_mul_ps(rinv, _mm512_mul_ps(rinv, rinv));
  /* u < 1/2 */
  __m512 f1 = _mm512_mul_ps(
      h3, _mm512_fmadd_ps(u2, _mm512_fmsub_ps(C(32.0), u, C(192.0 / 5.0)), C(32.0 / 3.0)));
  __m512 p1 = _mm512_mul_ps(
      hinv,
      _mm512_fmadd_ps(
          u2, _mm512_fmadd_ps(u2, _mm512_fmsub_ps(C(32.0 / 5.0), u, C(48.0 / 5.0)), C(16.0 / 3.0)),
          C(-14.0 / 5.0)));
  /* 1/2 <= u < 1 */
  __m512 f2 = _mm512_fmadd_ps(
      u, _mm512_fmadd_ps(u, _mm512_fmadd_ps(u, C(-32.0 / 3.0), C(192.0 / 5.0)), C(-48.0)),
      C(64.0 / 3.0));
  f2 = _mm512_fmsub_ps(h3, f2, _mm512_mul_ps(C(1.0 / 15.0), ri3));
  __m512 p2 = _mm512_fmadd_ps(u, _mm512_fmadd_ps(u, C(-32.0 / 15.0), C(48.0 / 5.0)), C(-16.0));
  p2 = _mm512_fmadd_ps(u2, _mm512_fmadd_ps(u, p2, C(32.0 / 3.0)), C(-16.0 / 5.0));
  p2 = _mm512_fmadd_ps(hinv, p2, _mm512_mul_ps(C(1.0 / 15.0), rinv));
#undef C
  __mmask16 inner = _mm512_mask_cmp_ps_mask(near, u, _mm512_set1_ps(0.5f), _CMP_LT_OQ);
  __mmask16 outer = near & (__mmask16)~inner;
  *fac = _mm512_mask_mov_ps(_mm512_mask_mov_ps(*fac, inner, f1), outer, f2);
  *pot = _mm512_mask_mov_ps(_mm512_mask_mov_ps(*pot, inner, p1), outer, p2);
}

typedef struct vacc {
  __m512 x, y, z, p;
} vacc;

static inline void p2p(const eng_tree *t, size_t np, float xi, float yi, float zi, float si,
                       vacc *acc)
{
  const float *bx = t->fb[0], *by = t->fb[1], *bz = t->fb[2], *bm = t->fb[3], *bs = t->fb[4];
  const __m512 vx = _mm512_set1_ps(xi), vy = _mm512_set1_ps(yi), vz = _mm512_set1_ps(zi);
  const __m512 vs = _mm512_set1_ps(si), one = _mm512_set1_ps(1.0f), zero = _mm512_setzero_ps();
  __m512 ax = acc->x, ay = acc->y, az = acc->z, ph = acc->p;
  for (size_t j = 0; j < np; j += 16) {
    __mmask16 k = tail(np, j);
    __m512 dx = _mm512_sub_ps(_mm512_maskz_loadu_ps(k, bx + j), vx);
    __m512 dy = _mm512_sub_ps(_mm512_maskz_loadu_ps(k, by + j), vy);
    __m512 dz = _mm512_sub_ps(_mm512_maskz_loadu_ps(k, bz + j), vz);
    __m512 r2 = _mm512_fmadd_ps(dz, dz, _mm512_fmadd_ps(dy, dy, _mm512_mul_ps(dx, dx)));
    /* r2 = 0: the target itself (or a padding lane): no contribution */
    __mmask16 ok = _mm512_mask_cmp_ps_mask(k, r2, zero, _CMP_GT_OQ);
    __m512 m = _mm512_maskz_loadu_ps(ok, bm + j);
    r2 = _mm512_mask_blend_ps(ok, one, r2);
    __m512 rinv = rsqrt_nr(r2);
    __m512 fac = _mm512_mul_ps(rinv, _mm512_mul_ps(rinv, rinv));
    __m512 pot = _mm512_sub_ps(zero, rinv);
    __m512 hs = _mm512_add_ps(vs, _mm512_maskz_loadu_ps(k, bs + j));
    __mmask16 near = _mm512_mask_cmp_ps_mask(ok, r2, _mm512_mul_ps(hs, hs), _CMP_LT_OQ);
    if (near) spline_lanes(near, r2, rinv, hs, &fac, &pot);
    __m512 mf = _mm512_mul_ps(m, fac);
    ax = _mm512_fmadd_ps(mf, dx, ax);
    ay = _mm512_fmadd_ps(mf, dy, ay);
    az = _mm512_fmadd_ps(mf, dz, az);
    ph = _mm512_fmadd_ps(m, pot, ph);
  }
  acc->x = ax;
  acc->y = ay;
  acc->z = az;
  acc->p = ph;
}

static inline void m2p(const eng_tree *t, size_t nc, float xi, float yi, float zi, vacc *acc)
{
  const float *const *c = (const float *const *)t->fc;
  const __m512 vx = _mm512_set1_ps(xi), vy = _mm512_set1_ps(yi), vz = _mm512_set1_ps(zi);
  const __m512 one = _mm512_set1_ps(1.0f), zero = _mm512_setzero_ps();
  const __m512 half = _mm512_set1_ps(0.5f), five_half = _mm512_set1_ps(2.5f);
  (void)zero;
  __m512 ax = acc->x, ay = acc->y, az = acc->z, ph = acc->p;
  for (size_t j = 0; j < nc; j += 16) {
    __mmask16 k = tail(nc, j);
    __m512 dx = _mm512_sub_ps(vx, _mm512_maskz_loadu_ps(k, c[0] + j));
    __m512 dy = _mm512_sub_ps(vy, _mm512_maskz_loadu_ps(k, c[1] + j));
    __m512 dz = _mm512_sub_ps(vz, _mm512_maskz_loadu_ps(k, c[2] + j));
    __m512 m = _mm512_maskz_loadu_ps(k, c[3] + j);
    __m512 r2 = _mm512_fmadd_ps(dz, dz, _mm512_fmadd_ps(dy, dy, _mm512_mul_ps(dx, dx)));
    r2 = _mm512_mask_blend_ps(k, one, r2);
    __m512 rinv = _mm512_rsqrt14_ps(r2), ri2 = _mm512_mul_ps(rinv, rinv);
    __m512 nx = _mm512_mul_ps(dx, rinv), ny = _mm512_mul_ps(dy, rinv), nz = _mm512_mul_ps(dz, rinv);
    __m512 qxx = _mm512_maskz_loadu_ps(k, c[4] + j), qxy = _mm512_maskz_loadu_ps(k, c[5] + j);
    __m512 qxz = _mm512_maskz_loadu_ps(k, c[6] + j), qyy = _mm512_maskz_loadu_ps(k, c[7] + j);
    __m512 qyz = _mm512_maskz_loadu_ps(k, c[8] + j), qzz = _mm512_maskz_loadu_ps(k, c[9] + j);
    /* Q n r^-2, scaled early so that it stays in single-precision range */
    __m512 qx = _mm512_mul_ps(
        ri2, _mm512_fmadd_ps(qxz, nz, _mm512_fmadd_ps(qxy, ny, _mm512_mul_ps(qxx, nx))));
    __m512 qy = _mm512_mul_ps(
        ri2, _mm512_fmadd_ps(qyz, nz, _mm512_fmadd_ps(qyy, ny, _mm512_mul_ps(qxy, nx))));
    __m512 qz = _mm512_mul_ps(
        ri2, _mm512_fmadd_ps(qzz, nz, _mm512_fmadd_ps(qyz, ny, _mm512_mul_ps(qxz, nx))));
    __m512 nqn =
        _mm512_fmadd_ps(qz, nz, _mm512_fmadd_ps(qy, ny, _mm512_mul_ps(qx, nx))); /* nQn/r^2 */
    /* a = -(M + 5/2 nQn/r^2) n/r^2 + (Q n/r^2)/r^2;  phi = -(M + nQn/(2 r^2))/r */
    __m512 fr = _mm512_fmadd_ps(five_half, nqn, m);
    ax = _mm512_fmadd_ps(ri2, _mm512_fnmadd_ps(fr, nx, qx), ax);
    ay = _mm512_fmadd_ps(ri2, _mm512_fnmadd_ps(fr, ny, qy), ay);
    az = _mm512_fmadd_ps(ri2, _mm512_fnmadd_ps(fr, nz, qz), az);
    ph = _mm512_fnmadd_ps(rinv, _mm512_fmadd_ps(half, nqn, m), ph);
  }
  acc->x = ax;
  acc->y = ay;
  acc->z = az;
  acc->p = ph;
}

static void eval_group(eng_tree *t, const eng_tree_group *g, walk_lists *L)
{
  double ox = 0.5 * (g->lo[0] + g->hi[0]), oy = 0.5 * (g->lo[1] + g->hi[1]),
         oz = 0.5 * (g->lo[2] + g->hi[2]);
  gather(t, L, ox, oy, oz);
  for (uint32_t i = g->first; i < g->first + g->count; i++) {
    vacc acc = {_mm512_setzero_ps(), _mm512_setzero_ps(), _mm512_setzero_ps(), _mm512_setzero_ps()};
    float xi = (float)(t->x[i] - ox), yi = (float)(t->y[i] - oy), zi = (float)(t->z[i] - oz);
    p2p(t, L->np, xi, yi, zi, (float)t->s[i], &acc);
    m2p(t, L->nc, xi, yi, zi, &acc);
    t->ax[i] = hsum(acc.x);
    t->ay[i] = hsum(acc.y);
    t->az[i] = hsum(acc.z);
    t->phi[i] = hsum(acc.p);
  }
}
#else
static void gather(eng_tree *t, walk_lists *L)
{
  size_t o = 0;
  for (size_t k = 0; k < L->nlp; k++) {
    const eng_tree_cell *c = &t->cell[t->lp[k]];
    size_t a = c->first, n = c->count;
    memcpy(t->bx + o, t->x + a, n * sizeof(double));
    memcpy(t->by + o, t->y + a, n * sizeof(double));
    memcpy(t->bz + o, t->z + a, n * sizeof(double));
    memcpy(t->bm + o, t->m + a, n * sizeof(double));
    memcpy(t->bs + o, t->s + a, n * sizeof(double));
    o += n;
  }
  L->np = o;
  for (size_t k = 0; k < L->nlc; k++) {
    const eng_tree_cell *c = &t->cell[t->lc[k]];
    t->cx[k] = c->cx;
    t->cy[k] = c->cy;
    t->cz[k] = c->cz;
    t->cm[k] = c->m;
    for (int q = 0; q < 6; q++) t->cq[q][k] = c->q[q];
  }
  L->nc = L->nlc;
}

static void p2p(const eng_tree *t, size_t np, double xi, double yi, double zi, double si,
                double acc[4])
{
  double ax = 0.0, ay = 0.0, az = 0.0, ph = 0.0;
  for (size_t j = 0; j < np; j++) {
    double dx = t->bx[j] - xi, dy = t->by[j] - yi, dz = t->bz[j] - zi;
    double r2 = dx * dx + dy * dy + dz * dz, fac, pot;
    if (r2 == 0.0) continue; /* the target itself */
    eng_grav_pair(r2, si + t->bs[j], &fac, &pot);
    double mf = t->bm[j] * fac;
    ax += mf * dx;
    ay += mf * dy;
    az += mf * dz;
    ph += t->bm[j] * pot;
  }
  acc[0] += ax;
  acc[1] += ay;
  acc[2] += az;
  acc[3] += ph;
}

static void m2p(const eng_tree *t, size_t nc, double xi, double yi, double zi, double acc[4])
{
  double ax = 0.0, ay = 0.0, az = 0.0, ph = 0.0;
  const double *q0 = t->cq[0], *q1 = t->cq[1], *q2 = t->cq[2];
  const double *q3 = t->cq[3], *q4 = t->cq[4], *q5 = t->cq[5];
  for (size_t j = 0; j < nc; j++) {
    double dx = xi - t->cx[j], dy = yi - t->cy[j], dz = zi - t->cz[j];
    double r2 = dx * dx + dy * dy + dz * dz;
    double rinv = 1.0 / sqrt(r2), ri2 = rinv * rinv, ri3 = ri2 * rinv, ri5 = ri3 * ri2;
    double qx = q0[j] * dx + q1[j] * dy + q2[j] * dz;
    double qy = q1[j] * dx + q3[j] * dy + q4[j] * dz;
    double qz = q2[j] * dx + q4[j] * dy + q5[j] * dz;
    double rqr5 = (qx * dx + qy * dy + qz * dz) * ri5;
    double fr = t->cm[j] * ri3 + 2.5 * rqr5 * ri2;
    ax += qx * ri5 - fr * dx;
    ay += qy * ri5 - fr * dy;
    az += qz * ri5 - fr * dz;
    ph -= t->cm[j] * rinv + 0.5 * rqr5;
  }
  acc[0] += ax;
  acc[1] += ay;
  acc[2] += az;
  acc[3] += ph;
}

static void eval_group(eng_tree *t, const eng_tree_group *g, walk_lists *L)
{
  gather(t, L);
  for (uint32_t i = g->first; i < g->first + g->count; i++) {
    double acc[4] = {0.0, 0.0, 0.0, 0.0};
    p2p(t, L->np, t->x[i], t->y[i], t->z[i], t->s[i], acc);
    m2p(t, L->nc, t->x[i], t->y[i], t->z[i], acc);
    t->ax[i] = acc[0];
    t->ay[i] = acc[1];
    t->az[i] = acc[2];
    t->phi[i] = acc[3];
  }
}
#endif

typedef struct hwalk {
  size_t gi; /* next group, in the order find_groups made them */
  double inv_t;
  double p2p, m2p; /* interaction counts */
} hwalk;

static void finish_group(eng_tree *t, hwalk *H, walk_lists *L, const uint32_t *in, size_t nin)
{
  const eng_tree_group *g = &t->group[H->gi++];
  box_t b = {{g->lo[0], g->lo[1], g->lo[2]}, {g->hi[0], g->hi[1], g->hi[2]}, g->smax};
  size_t lp0 = L->nlp, lc0 = L->nlc, dummy;
  classify(t, &b, H->inv_t, 1, in, nin, NULL, &dummy, L);
  eval_group(t, g, L);
  H->p2p += (double)g->count * (double)L->np;
  H->m2p += (double)g->count * (double)L->nc;
  L->nlp = lp0;
  L->nlc = lc0;
}

/* Mirrors find_groups (tree.c): a cell with at most ENG_TREE_GROUP particles, or an
 * oversized leaf, is one group; a bigger cell classifies the cells handed down and
 * passes the undecided ones to its big children and to the groups made of runs of its
 * small children. `in` lives in t->pend below `top`. */
static void descend(eng_tree *t, hwalk *H, walk_lists *L, uint32_t ci, const uint32_t *in,
                    size_t nin, size_t top)
{
  const eng_tree_cell *c = &t->cell[ci];
  if (c->count <= ENG_TREE_GROUP || c->nchild == 0) {
    finish_group(t, H, L, in, nin);
    return;
  }
  box_t b = {{c->lo[0], c->lo[1], c->lo[2]}, {c->hi[0], c->hi[1], c->hi[2]}, c->smax};
  size_t lp0 = L->nlp, lc0 = L->nlc, nout;
  uint32_t *out = t->pend + top;
  classify(t, &b, H->inv_t, 0, in, nin, out, &nout, L);
  uint32_t run = 0;
  for (uint32_t k = 0; k < c->nchild; k++) {
    const eng_tree_cell *ch = &t->cell[c->child + k];
    if (ch->count > ENG_TREE_GROUP) {
      if (run) finish_group(t, H, L, out, nout);
      run = 0;
      descend(t, H, L, c->child + k, out, nout, top + nout);
      continue;
    }
    if (run + ch->count > ENG_TREE_GROUP) {
      finish_group(t, H, L, out, nout);
      run = 0;
    }
    run += ch->count;
  }
  if (run) finish_group(t, H, L, out, nout);
  L->nlp = lp0;
  L->nlc = lc0;
}

double eng_tree_kernel_eps(void) { return WALK_FLOAT ? 0x1.0p-24 : 0x1.0p-53; }

eng_status eng_tree_accel(eng_tree *t, const eng_particles *p, double G, double theta, double *ax,
                          double *ay, double *az, double *pot, char *err, size_t errlen)
{
  if (!(isfinite(G) && G > 0.0)) {
    if (err) snprintf(err, errlen, "G: must be > 0 and finite, got %g", G);
    return ENG_ERR_CONFIG;
  }
  if (!isfinite(theta) || theta <= 0.0 || theta > 1.5) {
    if (err)
      snprintf(err, errlen,
               "theta: the tree opening angle must be in (0, 1.5], "
               "got %g",
               theta);
    return ENG_ERR_CONFIG;
  }
  if (t->ncell == 0 || p->n != t->n) {
    if (err)
      snprintf(err, errlen,
               "tree accel: built for %zu particles, given %zu "
               "(build first)",
               t->n, p->n);
    return ENG_ERR_STATE;
  }
  if (reserve(t)) {
    if (err) snprintf(err, errlen, "tree accel: out of memory");
    return ENG_ERR_NOMEM;
  }
  hwalk H = {0, 1.0 / theta, 0.0, 0.0};
  walk_lists L = {0, 0, 0, 0};
  uint32_t root = 0;
  descend(t, &H, &L, 0, &root, 1, 0);
  double p2p_n = H.p2p, m2p_n = H.m2p;
  t->p2p = p2p_n;
  t->m2p = m2p_n;
  double w = 0.0;
  for (size_t k = 0; k < t->n; k++) {
    uint32_t i = t->perm[k];
    ax[i] = G * t->ax[k];
    ay[i] = G * t->ay[k];
    az[i] = G * t->az[k];
    w += t->m[k] * t->phi[k];
  }
  if (pot) *pot = 0.5 * G * w;
  return ENG_OK;
}
