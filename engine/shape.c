/* Shape and spin of a set of particles (docs/design.md section 7, pkdgrav's analysis conventions):
 * inertia tensor with each sphere's own 0.4 m s^2, principal axes, extent and
 * equivalent-ellipsoid semi-axes, w = I^-1 L, rotation index and tumbling. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "engine.h"

void eng_analysis_default(eng_analysis_params *ap)
{
  memset(ap, 0, sizeof *ap);
  ap->link = ENG_FOF_LINK;
  ap->G = ENG_G;
  ap->tumble_tol = 0.02;
  ap->degenerate = 1e-6;
  ap->tumble_angle = 0.0175;
  ap->spin_degenerate = 0.03;
  ap->deform_max_lost = 0;
  ap->disrupt_frac = 0.9;
  ap->fragment_frac = 0.01;
}

static int bad(char *err, size_t errlen, const char *field, const char *want, double got)
{
  if (err) snprintf(err, errlen, "analysis.%s: must be %s, got %g", field, want, got);
  return 1;
}

eng_status eng_analysis_check(const eng_analysis_params *ap, char *err, size_t errlen)
{
  int b = 0;
  if (!(ap->link > 0.0) || !isfinite(ap->link))
    b = bad(err, errlen, "link", "> 0", ap->link);
  else if (!(ap->G > 0.0) || !isfinite(ap->G))
    b = bad(err, errlen, "G", "> 0", ap->G);
  else if (!(ap->tumble_tol >= 0.0 && ap->tumble_tol < 1.0))
    b = bad(err, errlen, "tumble_tol", "in [0, 1)", ap->tumble_tol);
  else if (!(ap->degenerate >= 0.0 && ap->degenerate < 1.0))
    b = bad(err, errlen, "degenerate", "in [0, 1)", ap->degenerate);
  else if (!(ap->tumble_angle >= 0.0 && ap->tumble_angle < M_PI / 2))
    b = bad(err, errlen, "tumble_angle", "in [0, pi/2) rad", ap->tumble_angle);
  else if (!(ap->spin_degenerate >= 0.0 && ap->spin_degenerate < 1.0))
    b = bad(err, errlen, "spin_degenerate", "in [0, 1)", ap->spin_degenerate);
  else if (!(ap->m0 >= 0.0) || !isfinite(ap->m0))
    b = bad(err, errlen, "m0", ">= 0", ap->m0);
  else if (!(ap->p0 >= 0.0) || !isfinite(ap->p0))
    b = bad(err, errlen, "p0", ">= 0", ap->p0);
  else if (ap->deform_max_lost < 0)
    b = bad(err, errlen, "deform_max_lost", ">= 0", (double)ap->deform_max_lost);
  else if (!(ap->disrupt_frac >= 0.0 && ap->disrupt_frac <= 1.0))
    b = bad(err, errlen, "disrupt_frac", "in [0, 1]", ap->disrupt_frac);
  else if (!(ap->fragment_frac >= 0.0 && ap->fragment_frac <= 1.0))
    b = bad(err, errlen, "fragment_frac", "in [0, 1]", ap->fragment_frac);
  return b ? ENG_ERR_CONFIG : ENG_OK;
}

/* Cyclic Jacobi: each rotation zeroes one off-diagonal element; the off-diagonal norm
 * falls quadratically once small, so a few sweeps reach rounding level. Works for
 * repeated eigenvalues, where closed-form cubic roots lose accuracy. */
void eng_sym3_eigen(double a_in[3][3], double val[3], double vec[3][3])
{
  double a[3][3], v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  memcpy(a, a_in, sizeof a);
  for (int sweep = 0; sweep < 60; sweep++) {
    double off = fabs(a[0][1]) + fabs(a[0][2]) + fabs(a[1][2]);
    double diag = fabs(a[0][0]) + fabs(a[1][1]) + fabs(a[2][2]);
    if (off <= 1e-300 || off <= 1e-17 * diag) break;
    for (int p = 0; p < 2; p++) {
      for (int q = p + 1; q < 3; q++) {
        if (a[p][q] == 0.0) continue;
        /* an element below rounding of both diagonals is zero (Numerical Recipes' guard,
         * which also keeps theta^2 from overflowing) */
        double g = 100.0 * fabs(a[p][q]), dd = a[q][q] - a[p][p], t;
        if (fabs(a[p][p]) + g == fabs(a[p][p]) && fabs(a[q][q]) + g == fabs(a[q][q])) {
          a[p][q] = a[q][p] = 0.0;
          continue;
        }
        if (fabs(dd) + g == fabs(dd)) {
          t = a[p][q] / dd; /* theta huge: t = 1/(2 theta) */
        } else {
          double theta = dd / (2.0 * a[p][q]);
          t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
        }
        double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < 3; k++) { /* A <- A J */
          double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; k++) { /* A <- J^T A */
          double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; k++) { /* columns of V are the eigenvectors */
          double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
    }
  }
  int ord[3] = {0, 1, 2};
  for (int i = 0; i < 2; i++) {
    for (int j = i + 1; j < 3; j++) {
      if (a[ord[j]][ord[j]] < a[ord[i]][ord[i]]) {
        int t = ord[i];
        ord[i] = ord[j];
        ord[j] = t;
      }
    }
  }
  for (int k = 0; k < 3; k++) {
    val[k] = a[ord[k]][ord[k]];
    for (int d = 0; d < 3; d++) vec[k][d] = v[d][ord[k]];
  }
  /* right-handed: vec[2] = vec[0] x vec[1] */
  double cx = vec[0][1] * vec[1][2] - vec[0][2] * vec[1][1];
  double cy = vec[0][2] * vec[1][0] - vec[0][0] * vec[1][2];
  double cz = vec[0][0] * vec[1][1] - vec[0][1] * vec[1][0];
  if (cx * vec[2][0] + cy * vec[2][1] + cz * vec[2][2] < 0.0) {
    for (int d = 0; d < 3; d++) vec[2][d] = -vec[2][d];
  }
}

/* Solves I w = L by the adjugate (I is symmetric positive definite). */
static void solve3(double m[3][3], const double b[3], double x[3])
{
  double c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1];
  double c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2];
  double c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
  double det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
  double inv[3][3] = {
      {c00, m[0][2] * m[2][1] - m[0][1] * m[2][2], m[0][1] * m[1][2] - m[0][2] * m[1][1]},
      {c01, m[0][0] * m[2][2] - m[0][2] * m[2][0], m[0][2] * m[1][0] - m[0][0] * m[1][2]},
      {c02, m[0][1] * m[2][0] - m[0][0] * m[2][1], m[0][0] * m[1][1] - m[0][1] * m[1][0]}};
  for (int i = 0; i < 3; i++) {
    x[i] = (inv[i][0] * b[0] + inv[i][1] * b[1] + inv[i][2] * b[2]) / det;
  }
}

/* docs/design.md section 7: I_d = |L|^2/(2T), T = w.L/2; with I1 <= I2 <= I3 the index is
 * (I_d - I2)/(I3 - I2) above I2 and (I_d - I2)/(I2 - I1) below. Moments that agree to
 * `degenerate` I3 are merged: the body is then a symmetric top, rotation in the degenerate
 * plane is principal (+1 for I2 ~ I3, -1 for I1 ~ I2) and the index runs linearly in I_d
 * from that plane (I_d at the pair) to the other axis (I_d at the third moment): +-1 at
 * the two principal states, in between for a precessing top. */
static double rotation_index(const double mom[3], double i_d, double degenerate)
{
  double tol = degenerate * mom[2];
  int eq12 = mom[1] - mom[0] <= tol, eq23 = mom[2] - mom[1] <= tol;
  if (eq12 && eq23) return 1.0; /* sphere-like: every axis is principal */
  /* I_d within tol of a merged pair is that pair (rounding puts it on either side) */
  if (eq23 && i_d >= mom[1] - tol) return 1.0;
  if (eq12 && i_d <= mom[1] + tol) return -1.0;
  double r;
  if (eq23)
    r = 2.0 * (i_d - mom[0]) / (mom[1] - mom[0]) - 1.0; /* prolate top */
  else if (eq12)
    r = 2.0 * (i_d - mom[1]) / (mom[2] - mom[1]) - 1.0; /* oblate top */
  else if (i_d >= mom[1])
    r = (i_d - mom[1]) / (mom[2] - mom[1]);
  else
    r = (i_d - mom[1]) / (mom[1] - mom[0]);
  return r > 1.0 ? 1.0 : r < -1.0 ? -1.0 : r;
}

static void moments_about_com(const eng_particles *p, const size_t *idx, size_t n, eng_shape *o)
{
  double m = 0, c[3] = {0, 0, 0}, v[3] = {0, 0, 0};
  for (size_t k = 0; k < n; k++) {
    size_t i = idx ? idx[k] : k;
    m += p->m[i];
    c[0] += p->m[i] * p->x[i];
    c[1] += p->m[i] * p->y[i];
    c[2] += p->m[i] * p->z[i];
    v[0] += p->m[i] * p->vx[i];
    v[1] += p->m[i] * p->vy[i];
    v[2] += p->m[i] * p->vz[i];
  }
  o->n = n;
  o->mass = m;
  for (int d = 0; d < 3; d++) {
    o->com[d] = c[d] / m;
    o->vel[d] = v[d] / m;
  }
  double I[3][3] = {{0}}, L[3] = {0, 0, 0};
  for (size_t k = 0; k < n; k++) {
    size_t i = idx ? idx[k] : k;
    double mi = p->m[i], si2 = 0.4 * p->s[i] * p->s[i];
    double r[3] = {p->x[i] - o->com[0], p->y[i] - o->com[1], p->z[i] - o->com[2]};
    double u[3] = {p->vx[i] - o->vel[0], p->vy[i] - o->vel[1], p->vz[i] - o->vel[2]};
    double r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    for (int a = 0; a < 3; a++) {
      for (int b = 0; b < 3; b++) I[a][b] -= mi * r[a] * r[b];
      I[a][a] += mi * (si2 + r2);
    }
    L[0] += mi * (r[1] * u[2] - r[2] * u[1] + si2 * p->wx[i]);
    L[1] += mi * (r[2] * u[0] - r[0] * u[2] + si2 * p->wy[i]);
    L[2] += mi * (r[0] * u[1] - r[1] * u[0] + si2 * p->wz[i]);
  }
  memcpy(o->inertia, I, sizeof I);
  memcpy(o->L, L, sizeof L);
}

/* Half the width of the set along the unit vector e, spheres' radii included. */
static double half_width(const eng_particles *p, const size_t *idx, size_t n, const double com[3],
                         const double e[3])
{
  double lo = INFINITY, hi = -INFINITY;
  for (size_t j = 0; j < n; j++) {
    size_t i = idx ? idx[j] : j;
    double pr = (p->x[i] - com[0]) * e[0] + (p->y[i] - com[1]) * e[1] + (p->z[i] - com[2]) * e[2];
    if (pr + p->s[i] > hi) hi = pr + p->s[i];
    if (pr - p->s[i] < lo) lo = pr - p->s[i];
  }
  return 0.5 * (hi - lo);
}

/* When two principal moments are equal (to `degenerate` I3), every direction in their
 * plane is principal and the eigen-solver's choice is rounding noise, yet the extent along
 * it is not (a hexagonal HCP body is wider across corners than across faces). We then
 * take, in that plane, the direction of largest extent (found to 0.125 degree, unless the
 * 5 degree scan misses a narrower, higher peak) and its perpendicular: rotation-invariant. */
static void fix_degenerate_plane(const eng_particles *p, const size_t *idx, size_t n, eng_shape *o,
                                 int k)
{
  double u[3], v[3], best = -1.0, bt = 0.0;
  memcpy(u, o->axis[k], sizeof u);
  memcpy(v, o->axis[k + 1], sizeof v);
  /* 5 degree steps over the half turn, then 0.25 degree steps within +-5 degrees of the
   * best: 76 widths instead of 720 for the same resolution */
  for (int pass = 0; pass < 2; pass++) {
    double t0 = pass ? bt - 5.0 : 0.0, step = pass ? 0.25 : 5.0;
    int steps = pass ? 41 : 36;
    for (int d = 0; d < steps; d++) {
      double t = (t0 + d * step) * M_PI / 180.0, c = cos(t), s = sin(t);
      double e[3] = {c * u[0] + s * v[0], c * u[1] + s * v[1], c * u[2] + s * v[2]};
      double w = half_width(p, idx, n, o->com, e);
      if (w > best) {
        best = w;
        bt = t0 + d * step;
      }
    }
  }
  double c = cos(bt * M_PI / 180.0), s = sin(bt * M_PI / 180.0);
  for (int d = 0; d < 3; d++) {
    o->axis[k][d] = c * u[d] + s * v[d];
    o->axis[k + 1][d] = -s * u[d] + c * v[d]; /* same orientation of the pair: right-handed */
  }
}

/* Half the extent along each principal axis, spheres' radii included. */
static void extent_axes(const eng_particles *p, const size_t *idx, size_t n, eng_shape *o,
                        double degenerate)
{
  double tol = degenerate * o->moments[2];
  int d01 = o->moments[1] - o->moments[0] <= tol, d12 = o->moments[2] - o->moments[1] <= tol;
  if (d01 != d12) fix_degenerate_plane(p, idx, n, o, d01 ? 0 : 1); /* all three: a sphere */
  double half[3];
  for (int k = 0; k < 3; k++) half[k] = half_width(p, idx, n, o->com, o->axis[k]);
  /* the smallest moment is the longest axis, but sort anyway: a >= b >= c by definition */
  for (int i = 0; i < 2; i++) {
    for (int j = i + 1; j < 3; j++) {
      if (half[j] > half[i]) {
        double t = half[i];
        half[i] = half[j];
        half[j] = t;
      }
    }
  }
  o->a = half[0];
  o->b = half[1];
  o->c = half[2];
}

eng_status eng_shape_compute(const eng_particles *p, const size_t *idx, size_t n,
                             const eng_analysis_params *ap, eng_shape *o, char *err, size_t errlen)
{
  memset(o, 0, sizeof *o);
  if (n == 0 || (!idx && n > p->n)) {
    if (err)
      snprintf(err, errlen, "shape: the particle set is empty or n = %zu exceeds %zu", n, p->n);
    return ENG_ERR_STATE;
  }
  for (size_t k = 0; idx && k < n; k++) {
    if (idx[k] >= p->n) {
      if (err) snprintf(err, errlen, "shape: index %zu out of range (n = %zu)", idx[k], p->n);
      return ENG_ERR_STATE;
    }
  }
  moments_about_com(p, idx, n, o);
  if (!(o->mass > 0.0)) {
    if (err) snprintf(err, errlen, "shape: total mass must be > 0, got %g", o->mass);
    return ENG_ERR_STATE;
  }
  eng_sym3_eigen(o->inertia, o->moments, o->axis);
  extent_axes(p, idx, n, o, ap->degenerate);
  /* equivalent uniform ellipsoid: A = M (b^2 + c^2)/5 etc., solved for the axes */
  const double *mo = o->moments;
  double k5 = 5.0 / (2.0 * o->mass);
  o->a_eq = sqrt(fmax(0.0, k5 * (mo[1] + mo[2] - mo[0])));
  o->b_eq = sqrt(fmax(0.0, k5 * (mo[0] + mo[2] - mo[1])));
  o->c_eq = sqrt(fmax(0.0, k5 * (mo[0] + mo[1] - mo[2])));
  o->alpha1 = o->c / o->a;
  o->alpha2 = o->b / o->a;
  o->eps = 1.0 - 0.5 * (o->alpha1 + o->alpha2);
  solve3(o->inertia, o->L, o->w);
  double wn = sqrt(o->w[0] * o->w[0] + o->w[1] * o->w[1] + o->w[2] * o->w[2]);
  double l2 = o->L[0] * o->L[0] + o->L[1] * o->L[1] + o->L[2] * o->L[2];
  double wl = o->w[0] * o->L[0] + o->w[1] * o->L[1] + o->w[2] * o->L[2];
  o->period = wn > 0.0 ? 2.0 * M_PI / wn : INFINITY;
  o->bulk_density = o->mass / (4.0 * M_PI / 3.0 * o->a * o->b * o->c);
  o->omega_hat = wn / sqrt(4.0 * M_PI * o->bulk_density * ap->G / 3.0);
  /* not spinning: no tumbling to speak of, index +1 by convention */
  o->rot_index = wl > 0.0 ? rotation_index(o->moments, l2 / wl, ap->spin_degenerate) : 1.0;
  double wxl[3] = {o->w[1] * o->L[2] - o->w[2] * o->L[1], o->w[2] * o->L[0] - o->w[0] * o->L[2],
                   o->w[0] * o->L[1] - o->w[1] * o->L[0]};
  o->spin_angle =
      wl > 0.0 ? atan2(sqrt(wxl[0] * wxl[0] + wxl[1] * wxl[1] + wxl[2] * wxl[2]), wl) : 0.0;
  /* both: the index alone is ill-conditioned for near-spheres (L off the principal axes
   * of an almost isotropic tensor), where w stays parallel to L */
  o->tumbling = fabs(o->rot_index) < 1.0 - ap->tumble_tol && o->spin_angle > ap->tumble_angle;
  return ENG_OK;
}
