/* The bound-particle series (worker/bound.h) on a scene with an analytic answer:
 * a rigid 4 x 3 x 2 block of touching unit spheres (s = 1 m, m = 1 kg) spins about its
 * short axis z at w = 2 pi / 1000 s, and two more spheres touching its +x face at t = 0
 * leave it along x at 1 m/s. The final LR is the block. Its particles' series must be the
 * block's at every output, the escapers excluded from the start:
 *   extent semi-axes (4, 3, 2) m (centres at +-1, +-3; +-2, 0; +-1, radii included), so
 *   alpha1 = c/a = 0.5, alpha2 = b/a = 0.75, eps = 1 - (0.5 + 0.75)/2 = 0.375 whatever the
 *   rotation angle; a rigid rotation about a principal axis with every sphere spinning at
 *   w too has L = I w exactly, so the period is 2 pi / w = 1000 s.
 * The largest clump at t = 0 holds the escapers (2 m apart from the block's spheres, inside
 * the friends-of-friends link 1.1 (s_i + s_j) = 2.2 m), so its series differs there: the
 * check that the test can fail. The tolerance, 1e-6, is float32 rounding of the records
 * (2^-24 of a distance of ~5 m, and of a velocity of ~0.03 m/s) with room for the sums.
 * Also: rows without a record stay have = 0; a truncation keeps the rows before it; a
 * record of a row beyond the series is ignored. */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "bound.h"
#include "../common/check.h"

#define NB 24 /* block */
#define NE 2  /* escapers */
#define NP (NB + NE)
static const double W = 2 * M_PI / 1000.0, VE = 1.0;

/* The scene at time t; particle ids reversed against memory order (records are by id). */
static void scene(eng_particles *p, double t)
{
  double c = cos(W * t), s = sin(W * t);
  size_t k = 0;
  for (int ix = 0; ix < 4; ix++)
    for (int iy = 0; iy < 3; iy++)
      for (int iz = 0; iz < 2; iz++, k++) {
        double x0 = -3 + 2 * ix, y0 = -2 + 2 * iy, z0 = -1 + 2 * iz;
        p->x[k] = c * x0 - s * y0, p->y[k] = s * x0 + c * y0, p->z[k] = z0;
        p->vx[k] = -W * p->y[k], p->vy[k] = W * p->x[k], p->vz[k] = 0;
        p->wx[k] = 0, p->wy[k] = 0, p->wz[k] = W;
      }
  for (int e = 0; e < NE; e++, k++) { /* touching block spheres (3, 0, +-1) at t = 0 */
    p->x[k] = 5 + VE * t, p->y[k] = 0, p->z[k] = e ? 1 : -1;
    p->vx[k] = VE, p->vy[k] = 0, p->vz[k] = 0;
    p->wx[k] = p->wy[k] = p->wz[k] = 0;
  }
  for (size_t i = 0; i < NP; i++) p->m[i] = 1, p->s[i] = 1, p->id[i] = NP - 1 - i;
}

static double rel(double a, double b) { return fabs(a - b) / fabs(b); }

int main(void)
{
  check_traps();
  char dir[] = "/tmp/rubble-bound-XXXXXX", path[256], err[512];
  if (!mkdtemp(dir)) check_bail("mkdtemp");
  snprintf(path, sizeof path, "%s/bound.rows", dir);
  eng_particles p = check_particles(NP);
  eng_analysis_params ap;
  eng_analysis_default(&ap);
  /* rows 0..9 at t = 100 r s; records at the even rows and the last (as the worker does
   * with bound_every = 2), each about the largest clump's centre of mass */
  enum { ROWS = 10 };
  double lc_alpha1_0 = 0;
  int ok = 1;
  for (int r = 0; r < ROWS; r++) {
    scene(&p, 100.0 * r);
    eng_clumps cl;
    eng_shape sh;
    if (eng_clumps_find(&p, ap.link, &cl, err, sizeof err) ||
        eng_shape_compute(&p, cl.member + cl.start[0], cl.start[1] - cl.start[0], &ap, &sh, err,
                          sizeof err))
      check_bail("analysis: %s", err);
    if (r == 0) {
      CHECK(sh.n == NP, "t = 0: the largest clump holds the block and the escapers (%zu)", sh.n);
      lc_alpha1_0 = sh.alpha1;
    }
    eng_clumps_free(&cl);
    double ref[6] = {sh.com[0], sh.com[1], sh.com[2], sh.vel[0], sh.vel[1], sh.vel[2]};
    if ((r % 2 == 0 || r == ROWS - 1) && wrk_bound_append(path, &p, ref, r, err, sizeof err))
      ok = 0;
  }
  CHECK(ok, "10 rows appended (%s)", ok ? "records at rows 0, 2, 4, 6, 8, 9" : err);
  /* the final state (t = 900 s): the escapers are 900 m out, the LR is the block */
  eng_clumps fin;
  if (eng_clumps_find(&p, ap.link, &fin, err, sizeof err)) check_bail("%s", err);
  CHECK(fin.start[1] - fin.start[0] == NB, "final LR: the block's %d spheres (%zu)", NB,
        fin.start[1] - fin.start[0]);
  wrk_bound_row b[ROWS + 2];
  long got = wrk_bound_series(path, &p, &fin, &ap, b, ROWS, err, sizeof err);
  CHECK(got == 6, "6 rows of the bound particles filled (%ld)", got);
  double worst = 0;
  int holes = 1;
  for (int r = 0; r < ROWS; r++) {
    int want = r % 2 == 0 || r == ROWS - 1;
    holes &= b[r].have == want;
    if (!b[r].have) continue;
    worst = fmax(worst, rel(b[r].alpha1, 0.5));
    worst = fmax(worst, rel(b[r].alpha2, 0.75));
    worst = fmax(worst, rel(b[r].eps, 0.375));
    worst = fmax(worst, rel(b[r].period, 1000.0));
  }
  CHECK(holes, "have = 1 exactly at the recorded rows");
  CHECK(worst < 1e-6,
        "bound particles at every recorded row: alpha1 0.5, alpha2 0.75, eps 0.375, P 1000 s "
        "(worst relative error %.2e < 1e-6)", worst);
  CHECK(rel(b[0].alpha1, 0.5) < 1e-6 && fabs(lc_alpha1_0 - 0.5) > 0.01,
        "t = 0: the bound series excludes the escapers (alpha1 %.6f), the largest clump does "
        "not (alpha1 %.4f)", b[0].alpha1, lc_alpha1_0);
  /* a resume at 5 series rows keeps the records of rows 0, 2, 4 */
  CHECK(wrk_bound_truncate(path, 5, err, sizeof err) == 0, "truncated to 5 rows");
  got = wrk_bound_series(path, &p, &fin, &ap, b, ROWS, err, sizeof err);
  CHECK(got == 3 && b[4].have && !b[6].have && !b[9].have, "after it: rows 0, 2, 4 (%ld)", got);
  /* a record beyond the series (nrows = 3) is not used */
  got = wrk_bound_series(path, &p, &fin, &ap, b, 3, err, sizeof err);
  CHECK(got == 2 && b[0].have && b[2].have, "nrows = 3: rows 0 and 2 only (%ld)", got);
  CHECK(wrk_bound_truncate(path, 0, err, sizeof err) == 0 && access(path, F_OK) != 0,
        "truncated to 0 rows: the file goes");
  CHECK(wrk_bound_series(path, &p, &fin, &ap, b, ROWS, err, sizeof err) == 0,
        "no file: no rows, no error");
  eng_clumps_free(&fin);
  check_particles_free(&p);
  rmdir(dir);
  return check_done();
}
