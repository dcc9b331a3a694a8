/* Holsapple's static Drucker-Prager limits (see eng_theory.h for the stresses).
 *
 * Every question here fixes the shape and varies one load parameter lam (the squared
 * scaled spin, or the tidal parameter): the volume-averaged stresses are then linear in
 * lam, sigma = s0 + lam s1, so the mean stress p is linear and J2 is quadratic in lam.
 * The criterion sqrt(J2) <= -3 s p is p <= 0 together with
 *   g(lam) = 9 s^2 p(lam)^2 - J2(lam) >= 0,
 * a quadratic inequality: the permitted loads are found in closed form, no scanning.
 * Stresses are in units of rho a^2 k/5, k = 4 pi G rho/3, loads in units of k:
 *   sigma_x = W + 2 tau - 1.5 A_x,  sigma_y = beta^2 (W - tau - 1.5 A_y),
 *   sigma_z = alpha^2 (-tau - 1.5 A_z),   W = Omega_hat^2,  tau = T/k. */
#include <math.h>
#include <stdio.h>
#include "engine.h"

double eng_theory_dp_slope(double phi_deg)
{
  double sp = sin(phi_deg * M_PI / 180.0);
  return 2.0 * sp / (sqrt(3.0) * (3.0 - sp));
}

/* Permitted lam >= 0 for sigma = s0 + lam s1: the lowest permitted interval [lo, hi]
 * (hi may be INFINITY). Returns 0 when no lam >= 0 is permitted. */
static int permitted(double s, const double s0[3], const double s1[3], double *lo, double *hi)
{
  double p0 = (s0[0] + s0[1] + s0[2]) / 3.0, p1 = (s1[0] + s1[1] + s1[2]) / 3.0;
  double d0[3], d1[3], dd00 = 0.0, dd01 = 0.0, dd11 = 0.0;
  for (int k = 0; k < 3; k++) {
    d0[k] = s0[k] - p0;
    d1[k] = s1[k] - p1; /* deviator, J2 = |D|^2 / 2 */
    dd00 += d0[k] * d0[k];
    dd01 += d0[k] * d1[k];
    dd11 += d1[k] * d1[k];
  }
  double k9 = 9.0 * s * s;
  double c2 = k9 * p1 * p1 - 0.5 * dd11, c1 = 2.0 * k9 * p0 * p1 - dd01,
         c0 = k9 * p0 * p0 - 0.5 * dd00;
  /* g >= 0 as up to two intervals [a0, b0], [a1, b1] */
  double a[2], b[2];
  int n = 0;
  double scale = fabs(c2) + fabs(c1) + fabs(c0);
  if (fabs(c2) <= 1e-14 * scale) { /* linear */
    if (fabs(c1) <= 1e-14 * scale) {
      if (c0 >= 0.0) {
        a[0] = -INFINITY;
        b[0] = INFINITY;
        n = 1;
      }
    } else if (c1 > 0.0) {
      a[0] = -c0 / c1;
      b[0] = INFINITY;
      n = 1;
    } else {
      a[0] = -INFINITY;
      b[0] = -c0 / c1;
      n = 1;
    }
  } else {
    double disc = c1 * c1 - 4.0 * c2 * c0;
    if (disc < 0.0) {
      if (c2 > 0.0) {
        a[0] = -INFINITY;
        b[0] = INFINITY;
        n = 1;
      }
    } else {
      /* stable roots: q = -(c1 + sign(c1) sqrt(disc))/2, r = q/c2 and c0/q */
      double sq = sqrt(disc), qq = -0.5 * (c1 + copysign(sq, c1));
      double r1 = qq / c2, r2 = (qq != 0.0) ? c0 / qq : r1;
      double rl = fmin(r1, r2), rh = fmax(r1, r2);
      if (c2 < 0.0) {
        a[0] = rl;
        b[0] = rh;
        n = 1;
      } else {
        a[0] = -INFINITY;
        b[0] = rl;
        a[1] = rh;
        b[1] = INFINITY;
        n = 2;
      }
    }
  }
  /* p <= 0 and lam >= 0 as [plo, phi] */
  double plo = 0.0, phi = INFINITY;
  if (p1 > 0.0)
    phi = -p0 / p1;
  else if (p1 < 0.0)
    plo = fmax(0.0, -p0 / p1);
  else if (p0 > 0.0)
    return 0;
  for (int k = 0; k < n; k++) {
    double l = fmax(a[k], plo), h = fmin(b[k], phi);
    if (l <= h) {
      *lo = l;
      *hi = h;
      return 1;
    }
  }
  return 0;
}

static eng_status check_phi(double phi_deg, char *err, size_t errlen)
{
  if (!(isfinite(phi_deg) && phi_deg > 0.0 && phi_deg <= 90.0)) {
    if (err) snprintf(err, errlen, "phi: must be in (0, 90] deg, got %g", phi_deg);
    return ENG_ERR_CONFIG;
  }
  return ENG_OK;
}

static eng_status check_shape(double b_over_a, double c_over_a, char *err, size_t errlen)
{
  if (!(isfinite(b_over_a) && b_over_a > 0.0 && b_over_a <= 1.0)) {
    if (err) snprintf(err, errlen, "b_over_a: must be in (0, 1], got %g", b_over_a);
    return ENG_ERR_CONFIG;
  }
  if (!(isfinite(c_over_a) && c_over_a > 0.0 && c_over_a <= b_over_a)) {
    if (err)
      snprintf(err, errlen, "c_over_a: must be in (0, b_over_a = %g], got %g", b_over_a, c_over_a);
    return ENG_ERR_CONFIG;
  }
  return ENG_OK;
}

eng_status eng_theory_spin_limits(double phi_deg, double b_over_a, double c_over_a,
                                  double *omega_min, double *omega_max, char *err, size_t errlen)
{
  *omega_min = *omega_max = 0.0;
  eng_status st = check_phi(phi_deg, err, errlen);
  if (st == ENG_OK) st = check_shape(b_over_a, c_over_a, err, errlen);
  if (st != ENG_OK) return st;
  double A[3], b2 = b_over_a * b_over_a, c2 = c_over_a * c_over_a;
  eng_ellipsoid_coeffs(b_over_a, c_over_a, A);
  /* lam = W = Omega_hat^2, no tide */
  double s0[3] = {-1.5 * A[0], -1.5 * b2 * A[1], -1.5 * c2 * A[2]}, s1[3] = {1.0, b2, 0.0};
  double lo, hi;
  if (!permitted(eng_theory_dp_slope(phi_deg), s0, s1, &lo, &hi) || !isfinite(hi)) {
    if (err)
      snprintf(err, errlen, "shape 1 : %g : %g has no permitted spin at phi = %g deg", b_over_a,
               c_over_a, phi_deg);
    return ENG_ERR_CONFIG;
  }
  *omega_min = sqrt(lo);
  *omega_max = sqrt(hi);
  return ENG_OK;
}

static eng_status check_body(double period_s, double rho, double mp, char *err, size_t errlen)
{
  if (!(isfinite(period_s) && (period_s >= 0.0 || period_s == ENG_THEORY_SYNCHRONOUS))) {
    if (err)
      snprintf(err, errlen, "period: must be > 0 s, 0 (no spin) or synchronous, got %g", period_s);
    return ENG_ERR_CONFIG;
  }
  if (!(isfinite(rho) && rho > 0.0)) {
    if (err) snprintf(err, errlen, "bulk_density: must be > 0 kg/m^3, got %g", rho);
    return ENG_ERR_CONFIG;
  }
  if (!(isfinite(mp) && mp > 0.0)) {
    if (err) snprintf(err, errlen, "planet.mass: must be > 0 kg, got %g", mp);
    return ENG_ERR_CONFIG;
  }
  return ENG_OK;
}

eng_status eng_theory_d_limit_ellipsoid(double phi_deg, double b_over_a, double c_over_a,
                                        double period_s, double bulk_density, double planet_mass,
                                        double *d_limit_m, char *err, size_t errlen)
{
  *d_limit_m = 0.0;
  eng_status st = check_phi(phi_deg, err, errlen);
  if (st == ENG_OK) st = check_shape(b_over_a, c_over_a, err, errlen);
  if (st == ENG_OK) st = check_body(period_s, bulk_density, planet_mass, err, errlen);
  if (st != ENG_OK) return st;
  double k = 4.0 * M_PI * ENG_G * bulk_density / 3.0;
  double A[3], b2 = b_over_a * b_over_a, c2 = c_over_a * c_over_a;
  eng_ellipsoid_coeffs(b_over_a, c_over_a, A);
  /* lam = tau = T/k; a fixed spin adds W to x and y, a synchronous one W = tau */
  double s0[3] = {-1.5 * A[0], -1.5 * b2 * A[1], -1.5 * c2 * A[2]};
  double s1[3] = {2.0, -b2, -c2};
  if (period_s == ENG_THEORY_SYNCHRONOUS) {
    s1[0] += 1.0;
    s1[1] += b2;
  } else if (period_s > 0.0) {
    double w = 2.0 * M_PI / period_s, W = w * w / k;
    s0[0] += W;
    s0[1] += b2 * W;
  }
  double lo, hi;
  if (!permitted(eng_theory_dp_slope(phi_deg), s0, s1, &lo, &hi) || !(hi > 0.0) || !isfinite(hi)) {
    if (err)
      snprintf(err, errlen,
               "shape 1 : %g : %g has no permitted distance at phi = "
               "%g deg for this spin",
               b_over_a, c_over_a, phi_deg);
    return ENG_ERR_CONFIG;
  }
  /* tau = G M_p / (d^3 k) */
  *d_limit_m = cbrt(ENG_G * planet_mass / (hi * k));
  return ENG_OK;
}

eng_status eng_theory_d_limit(double phi_deg, double period_s, double bulk_density,
                              double planet_mass, double planet_radius, double *d_limit_m,
                              char *err, size_t errlen)
{
  *d_limit_m = 0.0;
  if (!(isfinite(planet_radius) && planet_radius > 0.0)) {
    if (err) snprintf(err, errlen, "planet.radius: must be > 0 m, got %g", planet_radius);
    return ENG_ERR_CONFIG;
  }
  return eng_theory_d_limit_ellipsoid(phi_deg, 1.0, 1.0, period_s, bulk_density, planet_mass,
                                      d_limit_m, err, errlen);
}
