/* demo_settle: the engine demo scene run by tools/demo.sh until the scheduler exists.
 * A dense pile of 400 spheres (r = 0.5 m, 2.5 t each) in a loose lattice drops onto a
 * floor of fixed spheres under g = 9.81 m/s^2 (the reference material of docs/design.md section 8
 * with k_N chosen by its rule for these masses: the larger of m (v_max/x_max)^2 with
 * x_max = 5 % of r for impacts and the static load over 1 % of r) and settles; prints the kinetic energy decay, the largest
 * overlap and the contacts per particle as it goes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "engine.h"

typedef struct {
  double ke0;
} demo_state;

static int report(const eng_sim *sim, void *user)
{
  demo_state *d = user;
  eng_energy e;
  eng_sim_energy(sim, &e);
  double ke = e.kin_trans + e.kin_rot;
  const eng_particles *p = eng_sim_particles(sim);
  size_t nfree = 0;
  for (size_t i = 0; i < p->n; i++) nfree += !p->fixed[i];
  printf("t = %7.3f s  step %6ld  KE = %10.4g J (%.2e of start)  max overlap %.4f r  "
         "contacts/particle %.2f\n",
         eng_sim_time(sim), eng_sim_step_count(sim), ke, d->ke0 > 0 ? ke / d->ke0 : 0,
         eng_sim_max_overlap(sim), 2.0 * (double)e.contacts / (double)nfree);
  return 0;
}

int main(void)
{
  const int nf = 40, nx = 8, nz = 6;
  const double r = 0.5, rho = 3850, m = 4.0 / 3.0 * M_PI * r * r * r * rho;
  size_t nfloor = (size_t)nf * nf, nfree = (size_t)nx * nx * nz;
  eng_particles p;
  char err[512];
  if (eng_particles_alloc(&p, nfloor + nfree, err, sizeof err)) {
    fprintf(stderr, "demo: %s\n", err);
    return 70;
  }
  size_t k = 0;
  for (int i = 0; i < nf; i++)
    for (int j = 0; j < nf; j++, k++) {
      p.x[k] = 2 * r * (i - nf / 2);
      p.y[k] = 2 * r * (j - nf / 2);
      p.s[k] = r;
      p.m[k] = m;
      p.fixed[k] = 1;
    }
  uint64_t seed = 12345;
  for (int l = 0; l < nz; l++)
    for (int i = 0; i < nx; i++)
      for (int j = 0; j < nx; j++, k++) {
        seed = seed * 6364136223846793005ull + 1442695040888963407ull;
        double jit = (double)(seed >> 11) / 9007199254740992.0 - 0.5;
        p.x[k] = 2.1 * r * (i - nx / 2) + 0.1 * r * jit;
        p.y[k] = 2.1 * r * (j - nx / 2) - 0.1 * r * jit;
        p.z[k] = 2.2 * r * (l + 1);
        p.s[k] = r;
        p.m[k] = m;
      }
  eng_config cfg;
  eng_config_default(&cfg);
  /* docs/design.md section 7: k_N = max(m (v_max/x_max)^2, static load/x_max); v_max = sqrt(2 g H)
   * for a fall from the top layer, static load = the column's weight */
  double H = 2.2 * r * nz, vmax = sqrt(2 * 9.81 * H), xdyn = 0.05 * r, xst = 0.01 * r;
  cfg.mat.k_n = fmax(m * (vmax / xdyn) * (vmax / xdyn), nz * m * 9.81 / xst);
  cfg.mat.k_s = 2.0 / 7.0 * cfg.mat.k_n;
  cfg.g[2] = -9.81;
  cfg.h = eng_sim_default_h(&cfg.mat, &p);
  eng_sim *sim;
  eng_status st = eng_sim_new(&sim, &cfg, &p, err, sizeof err);
  if (st) {
    fprintf(stderr, "demo: %s\n", err);
    return 65;
  }
  printf("demo_settle: %zu spheres (r = %.2f m) settling on a floor of %zu fixed spheres, "
         "h = %.3g s (t_c/30), k_N = %.3g N/m\n",
         nfree, r, nfloor, cfg.h, cfg.mat.k_n);
  /* a short first step sets the reference kinetic energy after the drop begins */
  demo_state d = {0};
  long every = (long)(0.25 / cfg.h);
  st = eng_sim_run(sim, every, NULL, 0, NULL, err, sizeof err);
  eng_energy e;
  eng_sim_energy(sim, &e);
  d.ke0 = e.kin_trans + e.kin_rot;
  report(sim, &d);
  if (st == ENG_OK) st = eng_sim_run(sim, (long)(6.0 / cfg.h), report, every, &d, err, sizeof err);
  if (st) {
    fprintf(stderr, "demo: %s: %s\n", eng_status_name(st), err);
    eng_sim_free(sim);
    return 70;
  }
  double tn, tc, ti;
  eng_sim_timers(sim, &tn, &tc, &ti);
  printf("demo_settle: done, %ld steps, wall %.2f s (neighbours %.2f, contacts %.2f, rest %.2f), "
         "%ld overlap warnings (> 3 %%)\n",
         eng_sim_step_count(sim), tn + tc + ti, tn, tc, ti, eng_sim_overlap_warnings(sim));
  eng_sim_free(sim);
  eng_particles_free(&p);
  return 0;
}
