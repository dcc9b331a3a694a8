/* Gravity of a homogeneous ellipsoid (Chandrasekhar 1969, Ellipsoidal Figures of
 * Equilibrium, ch. 3) in closed form through Carlson's R_D, and the fluid limit of the
 * tidal problem: Roche's sequence of synchronous equilibrium ellipsoids. */
#include <math.h>
#include <stdio.h>
#include "engine.h"

/* Carlson (1995, Numer. Algorithms 10, 13): duplication x <- (x + l)/4, ... shrinks the
 * spread of the arguments by 4 per step; stop when it is below 1e-3, where the
 * fifth-order series that closes the sum errs by ~(1e-3)^6 ~ 1e-18. */
double eng_carlson_rd(double x, double y, double z)
{
  double sum = 0.0, fac = 1.0, ave, dx, dy, dz;
  for (int it = 0; it < 100; it++) {
    ave = 0.2 * (x + y + 3.0 * z);
    dx = (ave - x) / ave;
    dy = (ave - y) / ave;
    dz = (ave - z) / ave;
    if (fmax(fmax(fabs(dx), fabs(dy)), fabs(dz)) < 1e-3) break;
    double sx = sqrt(x), sy = sqrt(y), sz = sqrt(z);
    double lam = sx * (sy + sz) + sy * sz;
    sum += fac / (sz * (z + lam));
    fac *= 0.25;
    x = 0.25 * (x + lam);
    y = 0.25 * (y + lam);
    z = 0.25 * (z + lam);
  }
  double ea = dx * dy, eb = dz * dz, ec = ea - eb, ed = ea - 6.0 * eb, ee = ed + 2.0 * ec;
  double ser = 1.0 + ed * (-3.0 / 14.0 + 9.0 / 88.0 * ed - 9.0 / 52.0 * dz * ee) +
               dz * (ee / 6.0 + dz * (-9.0 / 22.0 * ec + 3.0 / 26.0 * dz * ea));
  return 3.0 * sum + fac * ser / (ave * sqrt(ave));
}

void eng_ellipsoid_coeffs(double b_over_a, double c_over_a, double A[3])
{
  /* R_D(x, y, z) = (3/2) int dt / (sqrt(t + x) sqrt(t + y) (t + z)^(3/2)): the axis whose
   * coefficient is wanted goes last. */
  double ab = b_over_a * c_over_a, b2 = b_over_a * b_over_a, c2 = c_over_a * c_over_a;
  A[0] = (2.0 / 3.0) * ab * eng_carlson_rd(b2, c2, 1.0);
  A[1] = (2.0 / 3.0) * ab * eng_carlson_rd(1.0, c2, b2);
  A[2] = (2.0 / 3.0) * ab * eng_carlson_rd(1.0, b2, c2);
}

/* Synchronous fluid equilibrium, in units of 2 pi G rho with t = T/(2 pi G rho): the
 * stresses per rho a^2/5 are 3t - A_x, -beta^2 A_y, -alpha^2 (t + A_z); equal stresses
 * give t = (A_x - beta^2 A_y)/3 from x = y and t = beta^2 A_y/alpha^2 - A_z from y = z. */
static double roche_mismatch(double alpha, double beta, double *t)
{
  double A[3];
  eng_ellipsoid_coeffs(beta, alpha, A);
  double t1 = (A[0] - beta * beta * A[1]) / 3.0;
  double t2 = beta * beta * A[1] / (alpha * alpha) - A[2];
  if (t) *t = t1;
  return t1 - t2;
}

eng_status eng_theory_roche_member(double c_over_a, double *b_over_a, double *mu, char *err,
                                   size_t errlen)
{
  double alpha = c_over_a;
  if (!(isfinite(alpha) && alpha > 0.0 && alpha < 1.0)) {
    if (err) snprintf(err, errlen, "c_over_a: must be in (0, 1), got %g", alpha);
    return ENG_ERR_CONFIG;
  }
  /* beta in (alpha, 1): at beta = alpha (prolate) y = z needs t < 0 and the mismatch
   * is positive; towards beta = 1 it changes sign on the Roche branch. Bracket by a
   * scan, then bisect to round-off. */
  int nscan = 64;
  double lo = alpha, flo = roche_mismatch(alpha, alpha + 1e-12, NULL), hi = -1.0;
  for (int k = 1; k <= nscan; k++) {
    double b = alpha + (1.0 - alpha) * k / nscan * (1.0 - 1e-12);
    double f = roche_mismatch(alpha, b, NULL);
    if ((f < 0.0) != (flo < 0.0)) {
      hi = b;
      break;
    }
    lo = b;
    flo = f;
  }
  if (hi < 0.0) {
    if (err) snprintf(err, errlen, "c_over_a = %g: no Roche equilibrium with this c/a", alpha);
    return ENG_ERR_CONFIG;
  }
  for (int it = 0; it < 200 && hi - lo > 4e-16 * hi; it++) {
    double mid = 0.5 * (lo + hi), f = roche_mismatch(alpha, mid, NULL);
    if ((f < 0.0) == (flo < 0.0)) {
      lo = mid;
      flo = f;
    } else
      hi = mid;
  }
  double t;
  *b_over_a = 0.5 * (lo + hi);
  roche_mismatch(alpha, *b_over_a, &t);
  *mu = 2.0 * t; /* mu = T/(pi G rho) = 2 t */
  return ENG_OK;
}

eng_status eng_theory_roche_critical(double *b_over_a, double *c_over_a, double *mu_max, char *err,
                                     size_t errlen)
{
  /* golden-section search for the largest mu along the sequence; mu(alpha) is smooth
   * with one maximum near alpha = 0.48, so the bracket [0.3, 0.7] is safe */
  const double g = 0.5 * (sqrt(5.0) - 1.0);
  double a = 0.3, b = 0.7, x1 = b - g * (b - a), x2 = a + g * (b - a), beta, f1, f2;
  eng_status st = eng_theory_roche_member(x1, &beta, &f1, err, errlen);
  if (st == ENG_OK) st = eng_theory_roche_member(x2, &beta, &f2, err, errlen);
  for (int it = 0; st == ENG_OK && it < 200 && b - a > 1e-9; it++) {
    if (f1 > f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      st = eng_theory_roche_member(x1, &beta, &f1, err, errlen);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      st = eng_theory_roche_member(x2, &beta, &f2, err, errlen);
    }
  }
  if (st != ENG_OK) return st;
  *c_over_a = 0.5 * (a + b);
  return eng_theory_roche_member(*c_over_a, b_over_a, mu_max, err, errlen);
}
