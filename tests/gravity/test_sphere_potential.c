/* Potential energy of N points uniform in a ball of radius R and mass M.
 *
 * W = -G m^2 sum_{i<j} f(r_ij), m = M/N, f = -pot the softened kernel (1/r beyond the
 * support hs = 2s). For two independent uniform points in the ball the separation has
 * density p(r) = (3 r^2/R^3)(1 - 3r/(4R) + r^3/(16 R^3)) on [0, 2R], so
 *   E[1/r] = 6/(5R),  E[1/r^2] = 9/(4R^2),
 *   E[f]   = 6/(5R) - I_s,  I_s = int_0^hs p(r) (1/r - f(r)) dr   (softening),
 * and with N(N-1)/2 pairs
 *   E[W] = -(3/5) G M^2/R (1 - 1/N) (1 - I_s 5R/6):
 * the continuum value, less the N self-pairs a discrete set lacks (1 - 1/N), less the
 * softening inside hs (I_s, by Simpson's rule on 2000 intervals: error ~1e-12
 * relative). Sampling error: sum_{i<j} f is a U-statistic, so
 *   Var = C(N,2) [2 (N-2) z1 + z2],  z1 = Var_x(E_y f) = 3/(175 R^2),
 *   z2 = Var f = 9/(4R^2) - 36/(25R^2) = 81/(100 R^2)
 * (E_y[1/|x-y|] = (3R^2 - |x|^2)/(2R^3), the potential inside a uniform ball; the
 * softening changes z1, z2 by O((hs/R)^2) < 2e-3 of themselves: neglected), i.e. a
 * relative standard deviation ~0.218/sqrt(N) for one sphere.
 * (a) N = 100, 400 spheres by direct summation: the mean's relative sd is 1.2e-3 while
 *     1/N = 1e-2, so the mean must agree with (1 - 1/N)(...) within 4 sd and must
 *     differ from the continuum value by more than 4 sd (the 1/N term is resolved).
 * (b) N = 10,000 by the tree at theta = 0.5, one sphere: within 4 sd (8.7e-3) plus
 *     1e-3 for the tree (test_tree_vs_direct measures its W error at ~1e-5). */
#include "../common/check.h"

static double pair_density(double r, double R)
{
  double x = r / R;
  return 3.0 * r * r / (R * R * R) * (1.0 - 0.75 * x + x * x * x / 16.0);
}

static double softening_integral(double hs, double R)
{
  const int n = 2000;
  double h = hs / n, sum = 0.0;
  for (int k = 0; k <= n; k++) {
    double r = k * h, g = 0.0;
    if (k > 0) {
      double fac, pot;
      eng_gravity_kernel(r * r, hs, &fac, &pot);
      g = pair_density(r, R) * (1.0 / r + pot);
    }
    sum += g * (k == 0 || k == n ? 1.0 : (k % 2 ? 4.0 : 2.0));
  }
  return sum * h / 3.0;
}

/* Expected W / (-(3/5) G M^2 / R) and the relative sd of one realisation. */
static void expect(size_t N, double R, double s, double *ratio, double *sd)
{
  double n = (double)N, pairs = n * (n - 1.0) / 2.0;
  double is = softening_integral(2.0 * s, R);
  *ratio = (1.0 - 1.0 / n) * (1.0 - is * 5.0 * R / 6.0);
  double z1 = 3.0 / 175.0 / (R * R), z2 = 81.0 / 100.0 / (R * R);
  *sd = sqrt(pairs * (2.0 * (n - 2.0) * z1 + z2)) / (pairs * 6.0 / (5.0 * R));
}

int main(void)
{
  check_traps();
  const double R = 1000.0, M = 1e13, G = ENG_G, W0 = -0.6 * G * M * M / R;
  char err[256];

  /* (a) */
  const size_t n1 = 100;
  const int reps = 400;
  double ratio, sd, mean = 0.0;
  expect(n1, R, 1.0, &ratio, &sd);
  double *ax = malloc(10000 * sizeof *ax), *ay = malloc(10000 * sizeof *ay),
         *az = malloc(10000 * sizeof *az);
  for (int k = 0; k < reps; k++) {
    eng_particles p;
    check_uniform_ball(&p, n1, R, M, 1.0, 1000 + (uint64_t)k);
    double w;
    eng_gravity_direct(&p, G, ax, ay, az, &w, err, sizeof err);
    mean += w / W0 / reps;
    check_particles_free(&p);
  }
  double sdm = sd / sqrt((double)reps);
  double cont = ratio / (1.0 - 1.0 / n1);
  printf("# N = %zu, %d spheres: W/W0 = %.5f, expected %.5f +- %.5f (continuum %.5f)\n", n1, reps,
         mean, ratio, sdm, cont);
  CHECK(fabs(mean - ratio) < 4.0 * sdm,
        "N = 100: mean W/W0 %.5f = (1 - 1/N)(soft) %.5f "
        "within 4 sd (%.1e)",
        mean, ratio, 4.0 * sdm);
  CHECK(fabs(mean - cont) > 4.0 * sdm,
        "N = 100: the 1/N deficit is resolved (%.1f sd "
        "from the continuum value)",
        fabs(mean - cont) / sdm);

  /* (b) */
  const size_t n2 = 10000;
  const double s2 = 20.0;
  expect(n2, R, s2, &ratio, &sd);
  eng_particles p;
  check_uniform_ball(&p, n2, R, M, s2, 777);
  double w;
  eng_status st = eng_gravity_tree(&p, G, 0.5, ax, ay, az, &w, err, sizeof err);
  double tol = 4.0 * sd + 1e-3;
  printf("# N = %zu tree: W/W0 = %.5f, expected %.5f (sd %.1e)\n", n2, w / W0, ratio, sd);
  CHECK(st == ENG_OK && fabs(w / W0 - ratio) < tol, "N = 1e4, tree: W/W0 %.5f = %.5f within %.1e",
        w / W0, ratio, tol);
  check_particles_free(&p);
  free(ax);
  free(ay);
  free(az);
  return check_done();
}
