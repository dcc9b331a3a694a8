/* Tree versus direct summation, N = 10,000 points uniform in a 1 km ball.
 *
 * Expected: the tree's only approximation is truncating each accepted cell's expansion
 * after the quadrupole; the first neglected (octupole) term is ~(b/d)^3 <= theta^3 of
 * the monopole, so the RMS relative error must fall monotonically as theta falls
 * (0.9 -> 0.3 is a factor ~27 in theta^3: far more than sampling noise between
 * thetas), and the acceptance bound is < 2e-3 at theta = 0.5. At theta = 0.01 no cell of a
 * 1 km ball passes (it would need d > 100 b), so the tree is the exact softened pair
 * sum in another order: equal to direct summation to the kernels' round-off. With
 * unit round-off eps (eng_tree_kernel_eps: 2^-53, or 2^-24 for the AVX-512 float
 * kernels) each term carries <= ~4 eps (coordinates, rsqrt, products), the sum's error
 * relative to |a| grows by sum|terms|/|sum| (~1.5 for the outer particles, R/r near
 * the centre: sqrt(mean (R/r)^2) = sqrt(3) as RMS over a uniform ball), i.e. ~10 eps:
 * tolerance max(50 eps, 1e-12) (1e-12: ~1e4 ulp of reordering in double). Direct summation visits each pair once and gives
 * both partners their share, so its momentum sum m a vanishes to round-off (1e-12 of
 * sum m|a|); the tree is not pairwise symmetric and its momentum drift is reported.
 * Radii s = 20 m put a few percent of the pairs (those closer than 2s = 40 m, the
 * spline's support) in the softened regime, so the softening of the tree's exact part
 * is compared against the reference too. */
#include "../common/check.h"

static double momentum(size_t n, const double *m, const double *ax, const double *ay,
                       const double *az)
{
  double px = 0.0, py = 0.0, pz = 0.0, s = 0.0;
  for (size_t i = 0; i < n; i++) {
    px += m[i] * ax[i];
    py += m[i] * ay[i];
    pz += m[i] * az[i];
    s += m[i] * sqrt(ax[i] * ax[i] + ay[i] * ay[i] + az[i] * az[i]);
  }
  return sqrt(px * px + py * py + pz * pz) / s;
}

int main(void)
{
  check_traps();
  const size_t n = 10000;
  const double G = ENG_G;
  eng_particles p;
  check_uniform_ball(&p, n, 1000.0, 1e13, 20.0, 12345);
  double *dx = malloc(n * sizeof *dx), *dy = malloc(n * sizeof *dy), *dz = malloc(n * sizeof *dz);
  double *tx = malloc(n * sizeof *tx), *ty = malloc(n * sizeof *ty), *tz = malloc(n * sizeof *tz);
  char err[256];
  double wd, wt;
  eng_status st = eng_gravity_direct(&p, G, dx, dy, dz, &wd, err, sizeof err);
  CHECK(st == ENG_OK, "direct summation runs (%s)", st == ENG_OK ? "ok" : err);
  double pd = momentum(n, p.m, dx, dy, dz);
  CHECK(pd < 1e-12, "direct momentum drift |sum m a|/sum m|a| = %.2e < 1e-12", pd);

  eng_tree *t;
  eng_tree_new(&t, err, sizeof err);
  st = eng_tree_build(t, &p, err, sizeof err);
  CHECK(st == ENG_OK, "tree builds (%s)", st == ENG_OK ? "ok" : err);

  st = eng_tree_accel(t, &p, G, 0.01, tx, ty, tz, &wt, err, sizeof err);
  double e0 = check_rms_rel(n, tx, ty, tz, dx, dy, dz);
  double tol0 = fmax(50.0 * eng_tree_kernel_eps(), 1e-12);
  CHECK(st == ENG_OK && e0 < tol0, "theta = 0.01: pure pair sum, rms rel err %.2e < %.1e", e0,
        tol0);
  /* W: all terms negative, no cancellation: ~4 eps */
  double tolw = fmax(10.0 * eng_tree_kernel_eps(), 1e-12);
  CHECK(fabs(wt - wd) < tolw * fabs(wd),
        "theta = 0.01: W tree %.15e = W direct %.15e "
        "(rel %.1e < %.1e)",
        wt, wd, fabs(wt - wd) / fabs(wd), tolw);

  const double thetas[] = {0.3, 0.5, 0.7, 0.9};
  double e[4];
  for (int k = 0; k < 4; k++) {
    st = eng_tree_accel(t, &p, G, thetas[k], tx, ty, tz, &wt, err, sizeof err);
    e[k] = check_rms_rel(n, tx, ty, tz, dx, dy, dz);
    eng_tree_stats ts;
    eng_tree_get_stats(t, &ts);
    printf("# theta %.1f: rms rel err %.3e, momentum drift %.2e, W rel err %.2e, "
           "p2p %.0f m2p %.0f per particle\n",
           thetas[k], e[k], momentum(n, p.m, tx, ty, tz), fabs(wt - wd) / fabs(wd),
           ts.p2p_per_particle, ts.m2p_per_particle);
    CHECK(st == ENG_OK, "theta = %.1f evaluates", thetas[k]);
  }
  CHECK(e[1] < 2e-3, "theta = 0.5: rms relative error %.3e < 2e-3", e[1]);
  CHECK(e[0] < e[1] && e[1] < e[2] && e[2] < e[3],
        "error falls as theta falls: %.2e < %.2e < %.2e < %.2e", e[0], e[1], e[2], e[3]);

  /* The refitted tree keeps exact moments and the same acceptance rule: after moving
   * every particle a little its error must stay at the rebuilt tree's level
   * (both < 2e-3 at theta 0.5; same rule, so same order). */
  uint64_t rs = 99;
  for (size_t i = 0; i < n; i++) {
    p.x[i] += 10.0 * (check_uniform(&rs) - 0.5);
    p.y[i] += 10.0 * (check_uniform(&rs) - 0.5);
    p.z[i] += 10.0 * (check_uniform(&rs) - 0.5);
  }
  eng_gravity_direct(&p, G, dx, dy, dz, NULL, err, sizeof err);
  st = eng_tree_refit(t, &p, err, sizeof err);
  if (st == ENG_OK) st = eng_tree_accel(t, &p, G, 0.5, tx, ty, tz, NULL, err, sizeof err);
  double er = check_rms_rel(n, tx, ty, tz, dx, dy, dz);
  CHECK(st == ENG_OK && er < 2e-3, "refitted tree after 5 m moves: rms rel err %.3e < 2e-3", er);

  /* After a disruption fragments string out over thousands of km (docs/design.md 3.2): two
   * 1 km clumps 1e4 km apart and one particle at 1e6 km. The tree's cube then spans
   * 1e9 m, the clumps sit ~14 levels down, and the far field spans 1e7-1e9 m, which
   * the single-precision kernels must carry without underflow: the same rule, so the
   * same < 2e-3, and the lone particle's pull (from two far cells) to 1e-3. */
  check_particles_free(&p);
  check_uniform_ball(&p, 3001, 1000.0, 1e13, 20.0, 9);
  for (size_t i = 1500; i < 3000; i++) p.x[i] += 1e7;
  p.x[3000] = 1e9;
  eng_gravity_direct(&p, G, dx, dy, dz, NULL, err, sizeof err);
  st = eng_tree_build(t, &p, err, sizeof err);
  if (st == ENG_OK) st = eng_tree_accel(t, &p, G, 0.5, tx, ty, tz, NULL, err, sizeof err);
  double es = check_rms_rel(p.n, tx, ty, tz, dx, dy, dz);
  CHECK(st == ENG_OK && es < 2e-3,
        "strung-out fragments (1e4 km, 1e6 km): rms rel err "
        "%.3e < 2e-3",
        es);
  CHECK(fabs(tx[3000] / dx[3000] - 1.0) < 1e-3,
        "the particle at 1e6 km: a = %.6e "
        "(direct %.6e)",
        tx[3000], dx[3000]);

  eng_tree_free(t);
  free(dx);
  free(dy);
  free(dz);
  free(tx);
  free(ty);
  free(tz);
  check_particles_free(&p);
  return check_done();
}
