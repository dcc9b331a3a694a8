/* A body alone for a long time: 1e4 steps in 'unit', 1e6 with -DISOLATED_LONG
 * in 'slow'. An HCP cluster (docs/design.md section 7 lattice, centres within 6.3 s of the
 * origin, s = 40 m, 3.85 g/cm^3, paper material) held by its own gravity (direct
 * summation: exactly pairwise antisymmetric, like the contacts, whose forces act at the
 * contact point and whose rolling/twisting torques are equal and opposite), spinning
 * rigidly with P = 4.3 h about z.
 * - Angular momentum about the centre of mass: every internal force and torque cancels
 *   in pairs, so L is conserved to round-off: relative drift < 1e-9 (n steps of ~1e-16
 *   rounding each, random-walk growth sqrt(n) 1e-16 N-fold: far below).
 * - Energy (kinetic + springs + gravity): eps_n = 0.55 < 1 dissipates, so E never rises
 *   above its running minimum by more than leapfrog's bounded energy oscillation: for a
 *   mode of frequency w it has amplitude (w h)^2/4 of the mode's energy; the fastest
 *   mode of a close-packed pile is at most ~3 times a pair's, w h <= 3 pi/30, so
 *   (w h)^2/4 = 0.025 of the largest spring energy stored so far (which bounds every
 *   mode's energy); allowed that plus 1e-9 |E|. Also E_end < E_start (it dissipated).
 * - No drift of the settled state: over the second half of the run (after 5000 steps of
 *   the unit run, 5e5 long, it has settled) the mean radius of the particles changes by
 *   less than 1e-3 of itself (the static compression is ~1e-3 s; drift would be a
 *   steady creep).
 * Each new worst energy rise is printed (step, E - min E, spring, kinetic, gravity) so a
 * failure shows whether it is an oscillation or a steady gain; -DNSTEPS=... sets the
 * length for a by-hand run. */
#include "st.h"

#ifndef NSTEPS
#ifdef ISOLATED_LONG
#define NSTEPS 1000000L
#else
#define NSTEPS 10000L
#endif
#endif

static double mean_radius(const eng_particles *p)
{
  double c[3] = {0, 0, 0}, m = 0, r = 0;
  for (size_t i = 0; i < p->n; i++) {
    m += p->m[i];
    c[0] += p->m[i] * p->x[i];
    c[1] += p->m[i] * p->y[i];
    c[2] += p->m[i] * p->z[i];
  }
  for (size_t i = 0; i < p->n; i++) {
    double dx = p->x[i] - c[0] / m, dy = p->y[i] - c[1] / m, dz = p->z[i] - c[2] / m;
    r += sqrt(dx * dx + dy * dy + dz * dz);
  }
  return r / (double)p->n;
}

int main(void)
{
  check_traps();
  const double s = 40, m = 4.0 / 3.0 * M_PI * s * s * s * 3850;
  const double dx = 2 * s, dy = sqrt(3.0) * s, dz = 2.0 / 3.0 * sqrt(6.0) * s;
  double X[3000][3];
  size_t n = 0;
  for (int k = -9; k <= 9; k++)
    for (int j = -9; j <= 9; j++)
      for (int i = -9; i <= 9; i++) {
        double x = i * dx + (((j + k) % 2 + 2) % 2) * dx / 2,
               y = j * dy + ((k % 2 + 2) % 2) * dy / 3, z = k * dz;
        if (x * x + y * y + z * z <= (6.3 * s) * (6.3 * s) && n < 3000) {
          X[n][0] = x;
          X[n][1] = y;
          X[n][2] = z;
          n++;
        }
      }
  eng_particles p;
  st_alloc(&p, n);
  double w = 2 * M_PI / (4.3 * 3600);
  for (size_t i = 0; i < n; i++) {
    p.x[i] = X[i][0];
    p.y[i] = X[i][1];
    p.z[i] = X[i][2];
    p.vx[i] = -w * p.y[i];
    p.vy[i] = w * p.x[i];
    p.wz[i] = w;
    p.m[i] = m;
    p.s[i] = s;
  }
  eng_config cfg;
  eng_config_default(&cfg);
  cfg.gravity = ENG_GRAVITY_DIRECT;
  cfg.h = eng_sim_default_h(&cfg.mat, &p);
  eng_sim *sim = st_new(&cfg, &p);
  char err[512];
  eng_energy e0, e;
  eng_sim_energy(sim, &e0);
  double Ln0 =
      sqrt(e0.l_com[0] * e0.l_com[0] + e0.l_com[1] * e0.l_com[1] + e0.l_com[2] * e0.l_com[2]);
  double emin = e0.total, worst_rise = 0, spring_max = e0.spring, worst_dl = 0, r_half = 0;
  const long every = NSTEPS / 200;
  for (long k = every; k <= NSTEPS; k += every) {
    eng_status st = eng_sim_run(sim, every, NULL, 0, NULL, err, sizeof err);
    if (st) check_bail("run: %s", err);
    eng_sim_energy(sim, &e);
    spring_max = fmax(spring_max, e.spring);
    double rise = (e.total - emin) / (0.025 * spring_max + 1e-9 * fabs(e.total));
    if (rise > worst_rise)
      printf("# step %ld: E - min(E) = %.4g J, spring %.4g J (max %.4g), kinetic %.4g J, grav %.6g "
             "J\n",
             k, e.total - emin, e.spring, spring_max, e.kin_trans + e.kin_rot, e.grav);
    worst_rise = fmax(worst_rise, rise);
    emin = fmin(emin, e.total);
    double d[3] = {e.l_com[0] - e0.l_com[0], e.l_com[1] - e0.l_com[1], e.l_com[2] - e0.l_com[2]};
    worst_dl = fmax(worst_dl, sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) / Ln0);
    if (k == NSTEPS / 2) r_half = mean_radius(eng_sim_particles(sim));
  }
  double r_end = mean_radius(eng_sim_particles(sim));
  printf("# N = %zu, %ld steps of h = %.4g s (%.3g h of sim time)\n", n, NSTEPS, cfg.h,
         NSTEPS * cfg.h / 3600);
  check(worst_dl < 1e-9,
        "angular momentum about the centre of mass: max relative drift %.3g (< 1e-9)", worst_dl);
  check(worst_rise <= 1,
        "energy never rises above its running minimum by more than the bound (worst %.3g of it)",
        worst_rise);
  check(e.total < e0.total, "energy dissipated: %.6g J -> %.6g J", e0.total, e.total);
  check(fabs(r_end / r_half - 1) < 1e-3,
        "settled state: mean radius %.6g m at half, %.6g m at end (|rel| %.2g < 1e-3)", r_half,
        r_end, fabs(r_end / r_half - 1));
  eng_sim_free(sim);
  eng_particles_free(&p);
  return check_done();
}
