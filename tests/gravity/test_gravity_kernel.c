/* The softened pair kernel (eng_gravity.h: cubic spline, support hs = s_i + s_j).
 *
 * Expected values, all from the kernel's definition:
 * - r >= hs: exactly Newtonian, fac = 1/r^3 and pot = -1/r (to 2 ulp: one sqrt, one
 *   division, two multiplications);
 * - the two spline pieces and the Newtonian tail join continuously at u = 1/2 and
 *   u = 1: values 1e-9 apart in u may differ by |f'| 1e-9 ~ 1e-8 relative at most;
 * - force is minus the potential's gradient: a_i = -grad_i (G m pot(|x_i - x_j|))
 *   = G m (pot'/r) (x_j - x_i), so fac = (1/r) dpot/dr, checked by a
 *   central difference with step 1e-5 hs, whose truncation error is
 *   pot''' dr^2/6 ~ 1e-10 relative: tolerance 1e-7;
 * - r -> 0: pot = -14/5 / hs (i.e. -1.4/eps with eps = hs/2), fac = 32/3 / hs^3: a
 *   finite force constant, the density of the spline being finite at the centre;
 * - two particles with m = 1e9 kg at d = 2.5 s, s = 1 m, through direct summation and
 *   the tree: a = G m / d^2 each, equal and opposite, W = -G m^2/d (1e-14 relative);
 *   at d = 1.2 s (overlap) both give the spline value G m fac d. The tree's kernels
 *   may be single precision (eng_tree_kernel_eps): 8 eps for the chain of operations,
 *   times 2^5 because the spline's outer piece cancels terms of ~20 down to ~1. */
#include "../common/check.h"

static int close_rel(double a, double b, double tol) { return fabs(a - b) <= tol * fabs(b); }

int main(void)
{
  check_traps();
  const double hs = 2.0;
  double fac, pot, f2, p2;
  int ok = 1;
  const double rs[] = {2.0, 2.0000001, 3.0, 20.0, 1e4};
  for (int k = 0; k < 5; k++) {
    double r = rs[k];
    eng_gravity_kernel(r * r, hs, &fac, &pot);
    ok &= close_rel(fac, 1.0 / (r * r * r), 5e-16) && close_rel(pot, -1.0 / r, 5e-16);
  }
  CHECK(ok, "Newtonian for r >= hs");

  ok = 1;
  const double joins[] = {0.5, 1.0};
  for (int k = 0; k < 2; k++) {
    double ra = joins[k] * hs * (1.0 - 1e-9), rb = joins[k] * hs * (1.0 + 1e-9);
    eng_gravity_kernel(ra * ra, hs, &fac, &pot);
    eng_gravity_kernel(rb * rb, hs, &f2, &p2);
    ok &= close_rel(fac, f2, 1e-7) && close_rel(pot, p2, 1e-7);
  }
  CHECK(ok, "continuous at u = 1/2 and u = 1");

  double worst = 0.0;
  for (int k = 1; k < 200; k++) {
    double r = hs * k / 200.0, dr = 1e-5 * hs;
    double pa, pb, fa;
    eng_gravity_kernel((r - dr) * (r - dr), hs, &fa, &pa);
    eng_gravity_kernel((r + dr) * (r + dr), hs, &fa, &pb);
    eng_gravity_kernel(r * r, hs, &fac, &pot);
    double fd = (pb - pa) / (2.0 * dr) / r;
    worst = fmax(worst, fabs(fd - fac) / fac);
  }
  CHECK(worst < 1e-7, "fac = (1/r) dpot/dr inside the support (worst %.1e < 1e-7)", worst);

  eng_gravity_kernel(0.0, hs, &fac, &pot);
  CHECK(close_rel(pot, -2.8 / hs, 1e-15) && close_rel(fac, 32.0 / 3.0 / (hs * hs * hs), 1e-15),
        "r = 0: pot = -2.8/hs, fac = (32/3)/hs^3");

  eng_particles p;
  p = check_particles(2);
  const double m = 1e9, s = 1.0, G = ENG_G;
  const double ds[] = {2.5, 1.2};
  for (int k = 0; k < 2; k++) {
    double d = ds[k] * s;
    p.x[1] = d;
    p.m[0] = p.m[1] = m;
    p.s[0] = p.s[1] = s;
    double ax[2], ay[2], az[2], w, tx[2], ty[2], tz[2], wt;
    char err[200];
    eng_gravity_direct(&p, G, ax, ay, az, &w, err, sizeof err);
    eng_gravity_tree(&p, G, 0.5, tx, ty, tz, &wt, err, sizeof err);
    eng_gravity_kernel(d * d, 2 * s, &fac, &pot);
    double a = G * m * fac * d;
    if (k == 0) CHECK(close_rel(a, G * m / (d * d), 1e-15), "d = 2.5 s: kernel is G m / d^2");
    CHECK(close_rel(ax[0], a, 1e-14) && close_rel(ax[1], -a, 1e-14) && ay[0] == 0.0 &&
              close_rel(w, G * m * m * pot, 1e-14),
          "direct, d = %.1f s: a = %.6e, W = %.6e", ds[k], ax[0], w);
    double tt = fmax(1e-14, 32.0 * 8.0 * eng_tree_kernel_eps());
    CHECK(close_rel(tx[0], a, tt) && close_rel(tx[1], -a, tt) && close_rel(wt, G * m * m * pot, tt),
          "tree, d = %.1f s: a = %.6e, W = %.6e", ds[k], tx[0], wt);
  }
  check_particles_free(&p);
  return check_done();
}
