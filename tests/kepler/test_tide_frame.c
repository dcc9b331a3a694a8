/* The encounter frame is exact. A massless particle at an offset r in
 * the frame that rides R(t), with eng_tide_accel as its only force, must trace its own
 * planetocentric Kepler orbit minus R(t).
 *
 * Oracle: the particle's own orbit is the reference orbit rotated by a small angle
 * alpha about a tilted axis n through the planet and shifted in time by tau,
 * P(t) = Rot(n, alpha) R(t + tau): a rotation and a time shift of a Kepler solution
 * are Kepler solutions. Its offset r(t) = P(t) - R(t) starts at ~3 km (alpha |R| + V tau)
 * and has all three components. Initial conditions r(0) = P(0) - R(0), v(0) = Pdot(0) -
 * V(0); then r'' = a_tide(r, t) is integrated by Gragg-Bulirsch-Stoer (bs.h, per-step
 * tolerance 1e-14 relative: eng_tide_accel is double, so its round-off ~1e-16 of the tide
 * sets the floor) from the start at 25 R_E through periapse to the same distance out.
 *
 * Tolerance 1e-8 relative to |r| (the required accuracy). Budget: the oracle subtracts two
 * vectors of size |R| <= 1.6e8 m, each accurate to ~1e-15 relative (test 3), so ~2e-7 m
 * absolute on |r| >= 3e3 m: ~1e-10; the integrator's global error ~1e-12. A tide with the
 * frame acceleration left out, or a tidal (quadrupole) expansion in place of the exact
 * difference, is wrong at ~|r|/|R| ~ 1e-5 relative and fails.
 * Cases: q = 1.1 R_E with V_inf = 0 (parabola) and 20 km/s (hyperbola, e = 8.04).
 *
 * Part two, cancellation: for offsets |r| = 1 m .. 100 km at |R| = 25 R_E the naive
 * difference of the two GM/R^2 terms loses log10(|R|/|r|) digits (8 at 1 m). The result
 * is compared with the same exact formula in __float128 (113-bit mantissa, its own
 * cancellation leaves ~1e-34 |R|/|r| ~ 1e-26 relative): eng_tide_accel must agree to
 * 64 eps of |a| (its rewritten form has ~20 roundings and no cancellation beyond the
 * factor ~3 between r/s^3 and the R term), which the naive form misses by 1e5 at 1 m. */
#define _GNU_SOURCE
#include <fenv.h>
#include <math.h>
#include <stdio.h>
#include "../common/check.h"
#include "bs.h"

static void rot(const double n[3], double al, const double v[3], double out[3])
{
  /* Rodrigues: v cos a + (n x v) sin a + n (n.v)(1 - cos a) */
  double c = cos(al), s = sin(al), d = n[0] * v[0] + n[1] * v[1] + n[2] * v[2];
  double x[3] = {n[1] * v[2] - n[2] * v[1], n[2] * v[0] - n[0] * v[2], n[0] * v[1] - n[1] * v[0]};
  for (int k = 0; k < 3; k++) out[k] = v[k] * c + x[k] * s + n[k] * d * (1.0 - c);
}

typedef struct ctx {
  const eng_orbit *o;
} ctx;

static void frame_rhs(long double t, const long double *y, long double *dy, void *u)
{
  const ctx *c = u;
  double x = (double)y[0], yy = (double)y[1], z = (double)y[2];
  double ax = 0.0, ay = 0.0, az = 0.0;
  eng_particles p = {0};
  p.n = 1;
  p.x = &x;
  p.y = &yy;
  p.z = &z;
  eng_tide_accel(c->o, (double)t, &p, &ax, &ay, &az);
  dy[0] = y[3];
  dy[1] = y[4];
  dy[2] = y[5];
  dy[3] = ax;
  dy[4] = ay;
  dy[5] = az;
}

static void oracle(const eng_orbit *o, const double n[3], double al, double tau, double t,
                   double r[3], double v[3])
{
  double R[3], V[3], Rs[3], Vs[3], P[3], Pd[3];
  eng_orbit_state(o, t, R, V);
  eng_orbit_state(o, t + tau, Rs, Vs);
  rot(n, al, Rs, P);
  rot(n, al, Vs, Pd);
  for (int k = 0; k < 3; k++) {
    r[k] = P[k] - R[k];
    v[k] = Pd[k] - V[k];
  }
}

static void run_case(double v_inf)
{
  char err[256];
  eng_encounter_spec s;
  eng_encounter_spec_default(&s);
  s.q = 1.1 * ENG_EARTH_RADIUS;
  s.v_inf = v_inf;
  eng_encounter enc;
  if (eng_encounter_setup(&s, &enc, err, sizeof err) != ENG_OK) {
    check(0, "v_inf=%g: setup: %s", v_inf, err);
    return;
  }
  const double n[3] = {0.267261241912424, 0.534522483824849,
                       0.801783725737273}; /* (1,2,3)/sqrt14 */
  const double al = 1e-5, tau = 0.3;
  double r[3], v[3];
  oracle(&enc.orbit, n, al, tau, 0.0, r, v);
  long double y[6] = {r[0], r[1], r[2], v[0], v[1], v[2]}, H = 10.0L;
  ctx c = {&enc.orbit};
  double t_end = 2.0 * enc.t_to_peri, worst = 0.0, at_peri = 0.0;
  const int nseg = 200;
  for (int k = 1; k <= nseg; k++) {
    long double ta = t_end * (k - 1) / nseg, tb = t_end * k / nseg;
    if (bs_integrate(frame_rhs, &c, 6, ta, tb, y, &H, 1e-14L) < 0) {
      check(0, "v_inf=%g: the reference integration converges", v_inf);
      return;
    }
    oracle(&enc.orbit, n, al, tau, (double)tb, r, v);
    double d = sqrt((double)((y[0] - r[0]) * (y[0] - r[0]) + (y[1] - r[1]) * (y[1] - r[1]) +
                             (y[2] - r[2]) * (y[2] - r[2])));
    double rel = d / sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    worst = fmax(worst, rel);
    if (k == nseg / 2) at_peri = rel;
  }
  printf("# v_inf=%g m/s e=%.6g: max relative offset error %.3g (at periapse %.3g)\n", v_inf,
         enc.orbit.e, worst, at_peri);
  check(worst <= 1e-8, "v_inf=%g: the frame offset follows the Kepler difference to %.3g <= 1e-8",
        v_inf, worst);
}

typedef __float128 f128;

static f128 sqrt128(f128 x)
{
  f128 r = sqrt((double)x); /* Newton doubles the digits: 53 -> 106+ */
  for (int k = 0; k < 3; k++) r = (f128)0.5 * (r + x / r);
  return r;
}

static void check_cancellation(void)
{
  eng_orbit o;
  char err[256];
  eng_orbit_from_vinf(&o, ENG_G * ENG_EARTH_MASS, 1.1 * ENG_EARTH_RADIUS, 0.0, 0.0, err,
                      sizeof err);
  /* R(t) on the parabola at the start distance 25 R_E */
  double dt, Rt[3];
  eng_orbit_time_to_peri(&o, 25.0 * ENG_EARTH_RADIUS, &dt, err, sizeof err);
  eng_orbit_state(&o, -dt, Rt, NULL);
  double worst = 0.0;
  for (int k = 0; k <= 5; k++) {
    double len = pow(10.0, k); /* 1 m .. 100 km */
    double off[3][3] = {
        {0.6 * len, 0.8 * len, 0.0}, {-0.48 * len, 0.36 * len, 0.8 * len}, {0.0, 0.0, len}};
    for (int j = 0; j < 3; j++) {
      double x = off[j][0], y = off[j][1], z = off[j][2], a[3] = {0, 0, 0};
      eng_particles p = {0};
      p.n = 1;
      p.x = &x;
      p.y = &y;
      p.z = &z;
      eng_tide_accel(&o, -dt, &p, &a[0], &a[1], &a[2]);
      f128 Rx = Rt[0], Ry = Rt[1], Rz = Rt[2], sx = Rx + x, sy = Ry + y, sz = Rz + z;
      f128 s = sqrt128(sx * sx + sy * sy + sz * sz), Rm = sqrt128(Rx * Rx + Ry * Ry + Rz * Rz);
      f128 gm = o.gm, is3 = 1 / (s * s * s), iR3 = 1 / (Rm * Rm * Rm);
      f128 b[3] = {-gm * (sx * is3 - Rx * iR3), -gm * (sy * is3 - Ry * iR3),
                   -gm * (sz * is3 - Rz * iR3)};
      double bn = sqrt((double)(b[0] * b[0] + b[1] * b[1] + b[2] * b[2])), d = 0.0;
      for (int c = 0; c < 3; c++) d = fmax(d, fabs((double)(a[c] - b[c])));
      worst = fmax(worst, d / bn);
    }
  }
  printf("# tide vs __float128: max error %.3g eps of |a| (offsets 1 m .. 100 km)\n",
         worst / 2.220446049250313e-16);
  check(worst <= 64 * 2.220446049250313e-16, "the tide keeps its digits: error %g of |a| <= 64 eps",
        worst);
}

int main(void)
{
  check_traps();
  run_case(0.0);
  run_case(2.0e4);
  check_cancellation();
  return check_done();
}
