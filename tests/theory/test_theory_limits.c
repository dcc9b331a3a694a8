/* Holsapple's static Drucker-Prager theory (engine/theory.c,
 * engine/ellipsoid.c).
 *
 * a. Gravity coefficients. Sphere: A = 2/3 each (Chandrasekhar), checked to 4 eps.
 *    Identity A_x + A_y + A_z = 2 for any shape, to 16 eps (three R_D values, each good
 *    to a few eps). Prolate spheroid 1 : a : a, e^2 = 1 - a^2:
 *    A_x = (1 - e^2)/e^3 (ln((1 + e)/(1 - e)) - 2e) (Chandrasekhar 1969, ch. 3), to 1e-13
 *    (the closed form itself cancels by ~e^3 at e = 0.6). A triaxial shape against
 *    composite Simpson quadrature of the defining integral (u = 1/w^2 - 1 maps it to a
 *    smooth integrand on (0, 1]); Simpson's error is estimated by the n vs 2n
 *    difference (h^4 error: difference/15), the check allows 1e-11.
 * b. Sphere spin limit, by hand: sigma = (W - 1, W - 1, -1) (units rho a^2 k/5), so
 *    p = (2W - 3)/3, J2 = W^2/3 and sqrt(J2) = -3 s p gives W = 3 sqrt3 s/(1 + 2 sqrt3 s);
 *    at phi = 90 deg, s = 1/sqrt3 and W = Omega_hat^2 = 1 exactly (checked to 1e-14).
 * c. Spinning sphere in a planet's field, by hand: the tide (2 tau, -tau, -tau) is
 *    traceless, p = (2W - 3)/3 again and J2 = W^2/3 + W tau + 3 tau^2, so the failure is at
 *    tau = (-W + sqrt(12 s^2 (3 - 2W)^2 - 3 W^2))/6, d = (G M_p/(k tau))^(1/3),
 *    k = 4 pi G rho/3: code and closed form agree to 1e-12. The paper's reference body
 *    (2.47 g/cm^3, P = 4.3 h, Earth 5.97e24 kg, 6378 km) must give 2.5, 2.1 and 1.9 R_E
 *    for phi = 18, 27, 32 deg within 0.05 R_E (the paper quotes two digits).
 * d. Fluid limit. Roche's sequence (equal stresses, synchronous spin) has its most
 *    critical member at about 1 : 0.51 : 0.48 (within 0.01) and there the classical
 *    distance 2.455 (rho_p/rho)^(1/3) R_p; the Drucker-Prager d_limit of that shape with
 *    synchronous spin at phi = 0.001 deg must approach it: the permitted range around the
 *    fluid solution has width O(s) ~ 7e-6 relative, and 2.455 is quoted to +-0.0005, so
 *    the check is |d/((rho_p/rho)^(1/3) R_p) - 2.455| <= 0.001. Other members of the
 *    sequence (c/a = 0.3, 0.7) fail farther out (they are less critical).
 * e. Bad input names the field. */
#define _GNU_SOURCE
#include <fenv.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "../common/check.h"

/* the defining integral alpha beta int du / ((u + ax^2) Delta(u)), axis squares sq[3] */
static double integrand(double w, const double sq[3], int axis)
{
  if (w <= 0.0) return 0.0; /* the integrand vanishes like 2 w^2 */
  double u = 1.0 / (w * w) - 1.0;
  double D = sqrt((u + sq[0]) * (u + sq[1]) * (u + sq[2]));
  return sqrt(sq[1] * sq[2]) / ((u + sq[axis]) * D) * 2.0 / (w * w * w);
}

static double simpson(const double sq[3], int axis, int n)
{
  double h = 1.0 / n, sum = integrand(0.0, sq, axis) + integrand(1.0, sq, axis);
  for (int i = 1; i < n; i++) sum += (i % 2 ? 4.0 : 2.0) * integrand(i * h, sq, axis);
  return sum * h / 3.0;
}

static void test_coeffs(void)
{
  double A[3];
  eng_ellipsoid_coeffs(1.0, 1.0, A);
  for (int k = 0; k < 3; k++)
    CHECK(fabs(A[k] - 2.0 / 3.0) <= 4 * DBL_EPSILON, "sphere A[%d] = %.17g", k, A[k]);
  const double shapes[4][2] = {{0.7, 0.5}, {0.4, 0.4}, {0.9, 0.2}, {0.51, 0.48}};
  for (int j = 0; j < 4; j++) {
    eng_ellipsoid_coeffs(shapes[j][0], shapes[j][1], A);
    CHECK(fabs(A[0] + A[1] + A[2] - 2.0) <= 16 * DBL_EPSILON, "sum of A = %.17g",
          A[0] + A[1] + A[2]);
  }
  for (double a = 0.2; a < 0.95; a += 0.1) {
    double e = sqrt(1.0 - a * a);
    double ax = (1.0 - e * e) / (e * e * e) * (log((1.0 + e) / (1.0 - e)) - 2.0 * e);
    eng_ellipsoid_coeffs(a, a, A);
    CHECK(fabs(A[0] - ax) <= 1e-13, "prolate 1:%g: A_x %.17g vs closed form %.17g", a, A[0], ax);
  }
  const double sq[3] = {1.0, 0.49, 0.25}; /* 1 : 0.7 : 0.5 */
  eng_ellipsoid_coeffs(0.7, 0.5, A);
  for (int k = 0; k < 3; k++) {
    double s1 = simpson(sq, k, 4000), s2 = simpson(sq, k, 8000);
    printf("# 1:0.7:0.5 A[%d] = %.15f, Simpson %.15f (n vs 2n diff %.1e)\n", k, A[k], s2, s1 - s2);
    CHECK(fabs(s1 - s2) <= 1e-10 && fabs(A[k] - s2) <= 1e-11,
          "A[%d] = %.15g vs quadrature "
          "%.15g",
          k, A[k], s2);
  }
}

static void test_sphere_spin(void)
{
  double lo, hi;
  char err[256] = "";
  CHECK(eng_theory_spin_limits(90.0, 1.0, 1.0, &lo, &hi, err, sizeof err) == ENG_OK, "%s", err);
  printf("# sphere, phi = 90: Omega_hat in [%.17g, %.17g]\n", lo, hi);
  CHECK(lo == 0.0 && fabs(hi - 1.0) <= 1e-14, "sphere at phi = 90: limit %.17g = 1", hi);
  const double phis[3] = {18.0, 27.0, 32.0};
  for (int j = 0; j < 3; j++) {
    double s = eng_theory_dp_slope(phis[j]);
    double sp = sin(phis[j] * M_PI / 180.0);
    CHECK(fabs(s - 2.0 * sp / (sqrt(3.0) * (3.0 - sp))) <= 4 * DBL_EPSILON, "s(phi)");
    double W = 3.0 * sqrt(3.0) * s / (1.0 + 2.0 * sqrt(3.0) * s);
    eng_theory_spin_limits(phis[j], 1.0, 1.0, &lo, &hi, err, sizeof err);
    CHECK(fabs(hi - sqrt(W)) <= 1e-13, "sphere phi=%g: %.15g vs %.15g", phis[j], hi, sqrt(W));
  }
  /* prolate bodies: the upper limit falls with elongation (Holsapple 2001 Fig.), and
   * a lower limit appears for elongated shapes at low phi */
  double prev = 2.0;
  for (double a = 1.0; a > 0.25; a -= 0.1) {
    eng_status st = eng_theory_spin_limits(27.0, a, a, &lo, &hi, err, sizeof err);
    CHECK(st == ENG_OK && hi <= prev + 1e-9 && lo <= hi, "prolate 1:%g at 27 deg", a);
    prev = hi;
  }
  eng_theory_spin_limits(18.0, 0.3, 0.3, &lo, &hi, err, sizeof err);
  CHECK(lo > 0.0, "prolate 1:0.3 at 18 deg needs spin to stand: lower limit %g > 0", lo);
}

static void test_d_limit(void)
{
  const double RE = ENG_EARTH_RADIUS, M = ENG_EARTH_MASS, rho = 2470.0, P = 4.3 * 3600.0;
  const double phis[3] = {18.0, 27.0, 32.0}, paper[3] = {2.5, 2.1, 1.9};
  const double k = 4.0 * M_PI * ENG_G * rho / 3.0, w = 2.0 * M_PI / P, W = w * w / k;
  char err[256] = "";
  for (int j = 0; j < 3; j++) {
    double d, s = eng_theory_dp_slope(phis[j]);
    CHECK(eng_theory_d_limit(phis[j], P, rho, M, RE, &d, err, sizeof err) == ENG_OK, "%s", err);
    double tau = (-W + sqrt(12.0 * s * s * (3.0 - 2.0 * W) * (3.0 - 2.0 * W) - 3.0 * W * W)) / 6.0;
    double dh = cbrt(ENG_G * M / (k * tau));
    printf("# phi = %g: d_limit = %.4f R_E (closed form %.4f, paper %.1f)\n", phis[j], d / RE,
           dh / RE, paper[j]);
    CHECK(fabs(d - dh) <= 1e-12 * dh, "phi=%g: d_limit %.15g vs closed form %.15g", phis[j], d, dh);
    CHECK(fabs(d / RE - paper[j]) <= 0.05, "phi=%g: d_limit %.3f R_E, paper %.1f", phis[j], d / RE,
          paper[j]);
  }
  /* no spin: tau = sqrt3 s; the spin makes the body weaker (d_limit grows) */
  double d0, d1;
  eng_theory_d_limit(27.0, 0.0, rho, M, RE, &d0, err, sizeof err);
  eng_theory_d_limit(27.0, P, rho, M, RE, &d1, err, sizeof err);
  double dh0 = cbrt(ENG_G * M / (k * sqrt(3.0) * eng_theory_dp_slope(27.0)));
  CHECK(fabs(d0 - dh0) <= 1e-12 * dh0 && d1 > d0, "no-spin d_limit %g vs %g", d0, dh0);
}

static void test_roche(void)
{
  double b, c, mu, d;
  char err[256] = "";
  CHECK(eng_theory_roche_critical(&b, &c, &mu, err, sizeof err) == ENG_OK, "%s", err);
  /* planet of density rho_p = rho: the distance unit (rho_p/rho)^(1/3) R_p = R_p */
  const double rho = 1000.0, Rp = 1.0e7, Mp = rho * 4.0 / 3.0 * M_PI * Rp * Rp * Rp;
  printf("# Roche critical 1 : %.4f : %.4f, mu = %.6f, d = %.5f R_p\n", b, c, mu,
         cbrt(4.0 / (3.0 * mu)));
  CHECK(fabs(b - 0.51) <= 0.01 && fabs(c - 0.48) <= 0.01, "critical shape 1:%g:%g", b, c);
  CHECK(fabs(cbrt(4.0 / (3.0 * mu)) - 2.455) <= 0.001, "fluid Roche distance %g",
        cbrt(4.0 / (3.0 * mu)));
  CHECK(eng_theory_d_limit_ellipsoid(0.001, b, c, ENG_THEORY_SYNCHRONOUS, rho, Mp, &d, err,
                                     sizeof err) == ENG_OK,
        "%s", err);
  printf("# Drucker-Prager, phi = 0.001 deg, synchronous, critical shape: d = %.5f R_p\n", d / Rp);
  CHECK(fabs(d / Rp - 2.455) <= 0.001, "DP fluid limit d = %.5f R_p, want 2.455", d / Rp);
  const double others[2] = {0.3, 0.7};
  for (int j = 0; j < 2; j++) {
    double bo, muo, dd;
    eng_theory_roche_member(others[j], &bo, &muo, err, sizeof err);
    CHECK(eng_theory_d_limit_ellipsoid(0.001, bo, others[j], ENG_THEORY_SYNCHRONOUS, rho, Mp, &dd,
                                       err, sizeof err) == ENG_OK,
          "%s", err);
    CHECK(dd > d, "member c/a=%g fails at %g R_p, outside the critical %g", others[j], dd / Rp,
          d / Rp);
  }
}

static void expect_bad(eng_status st, const char *err, const char *field)
{
  CHECK(st == ENG_ERR_CONFIG && strstr(err, field), "bad input named %s: \"%s\"", field, err);
  printf("# %s\n", err);
}

static void test_bad_input(void)
{
  char err[256] = "";
  double d, lo, hi;
  expect_bad(eng_theory_d_limit(0.0, 1e4, 2470, 6e24, 6e6, &d, err, sizeof err), err, "phi");
  expect_bad(eng_theory_d_limit(95.0, 1e4, 2470, 6e24, 6e6, &d, err, sizeof err), err, "phi");
  expect_bad(eng_theory_d_limit(30.0, -5.0, 2470, 6e24, 6e6, &d, err, sizeof err), err, "period");
  expect_bad(eng_theory_d_limit(30.0, 1e4, 0.0, 6e24, 6e6, &d, err, sizeof err), err,
             "bulk_density");
  expect_bad(eng_theory_d_limit(30.0, 1e4, 2470, -1.0, 6e6, &d, err, sizeof err), err,
             "planet.mass");
  expect_bad(eng_theory_d_limit(30.0, 1e4, 2470, 6e24, 0.0, &d, err, sizeof err), err,
             "planet.radius");
  expect_bad(eng_theory_spin_limits(30.0, 1.2, 0.5, &lo, &hi, err, sizeof err), err, "b_over_a");
  expect_bad(eng_theory_spin_limits(30.0, 0.5, 0.6, &lo, &hi, err, sizeof err), err, "c_over_a");
  /* near the fluid limit only figures of equilibrium stand; a prolate spheroid spinning
   * about a short axis is none (its b and c stresses differ by the centrifugal term),
   * so at phi = 0.1 deg no spin holds 1 : 0.5 : 0.5 */
  expect_bad(eng_theory_spin_limits(0.1, 0.5, 0.5, &lo, &hi, err, sizeof err), err,
             "no permitted spin");
  /* a sphere spinning faster than its own spin limit cannot stand even far away */
  expect_bad(eng_theory_d_limit(18.0, 2.0 * 3600.0, 2470, 6e24, 6e6, &d, err, sizeof err), err,
             "no permitted distance");
}

int main(void)
{
  check_traps();
  test_coeffs();
  test_sphere_spin();
  test_d_limit();
  test_roche();
  test_bad_input();
  return check_done();
}
