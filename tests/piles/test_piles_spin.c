/* Rubble piles (spin-up and hold, reduced N): a settled body spinning at P0 = 4.3 h with
 * (mu_S, beta) = (0.2, 0.3) keeps its shape (eps change < 0.01) and its period (< 1 %)
 * over one hour of simulated time, and loses no particle.
 *
 * Why it must hold: at P0 = 4.3 h and bulk 2.47 g/cm^3 the scaled spin is
 * Omega_hat = (2 pi/P0) / sqrt(4 pi rho G/3) ~ 0.49-0.55, below the spin limit of a
 * cohesionless sphere at phi = 18 deg (Holsapple 2007: ~0.6), so the settled pile is in
 * static equilibrium: nothing flows, the inertia tensor stays put, and L = I w is conserved
 * (the integrator conserves it to rounding plus the tree's small torque errors), so the
 * period stays within the 1 % allowed (the acceptance thresholds).
 * The spin-up itself conserves L from the rigid start, so the settled period must also be
 * within 1 % of P0 (deformation during settling changes I by far less).
 * Reduced N (r = 150 m: N ~ 150-200) keeps the hour at ~14,000 steps of h = t_c/30.
 * A spin no cohesionless body holds is a physical outcome, not a numerical failure: at
 * P0 = 1.5 h, Omega_hat ~ 1.4, above 1 (the surface's orbital rate for a sphere, every
 * friction angle's limit), the pile sheds and never settles: eng_pile_build returns
 * ENG_ERR_PHYSICAL and says "does not hold P0 = 1.5 h". */
#include "../common/check.h"

static void hold(eng_packing packing, double r, const char *name)
{
  eng_pile_params pp;
  eng_pile_default(&pp, packing);
  pp.particle_radius = r;
  eng_particles p;
  eng_pile_report rep;
  char err[256];
  eng_status st = eng_pile_build(&pp, &p, &rep, NULL, NULL, err, sizeof err);
  CHECK(st == ENG_OK, "%s: built %s", name, st == ENG_OK ? "" : err);
  if (st != ENG_OK) return;
  printf("# %s: N = %zu, packing %.4f, settled after %.0f s: P = %.4f h, eps = %.4f, "
         "Omega_hat = %.3f, KE_rel = %.2e G M^2/R\n",
         name, rep.n, rep.packing_fraction, rep.settle_time, rep.shape.period / 3600, rep.shape.eps,
         rep.shape.omega_hat, rep.ke_rel);
  CHECK(fabs(rep.shape.period / pp.period - 1) < 0.01,
        "%s: settled period %.4f h within 1 %% "
        "of 4.3 h",
        name, rep.shape.period / 3600);
  CHECK(rep.ke_rel < pp.settle_frac, "%s: settled below %.0e G M^2/R", name, pp.settle_frac);

  eng_config cfg;
  eng_config_default(&cfg);
  cfg.mat = pp.mat; /* (0.2, 0.3): the default material */
  cfg.h = eng_sim_default_h(&cfg.mat, &p);
  cfg.gravity = ENG_GRAVITY_TREE;
  cfg.grav_every = pp.grav_every;
  eng_sim *sim;
  st = eng_sim_new(&sim, &cfg, &p, err, sizeof err);
  CHECK(st == ENG_OK, "%s: sim %s", name, st == ENG_OK ? "" : err);
  if (st != ENG_OK) return;
  long steps = (long)ceil(3600.0 / cfg.h);
  st = eng_sim_run(sim, steps, NULL, 0, NULL, err, sizeof err);
  CHECK(st == ENG_OK, "%s: one hour (%ld steps of %.3f s) %s", name, steps, cfg.h,
        st == ENG_OK ? "" : err);
  eng_analysis_params ap;
  eng_analysis_default(&ap);
  eng_outcome o;
  st = eng_outcome_compute(eng_sim_particles(sim), &ap, &o, err, sizeof err);
  if (st == ENG_OK) {
    const eng_shape *e = &o.shape[0];
    printf("# %s after 1 h: P = %.4f h, eps = %.4f, clumps %zu\n", name, e->period / 3600, e->eps,
           o.clumps.nclumps);
    CHECK(o.clumps.nclumps == 1 && o.n_lost == 0, "%s: no particle lost", name);
    CHECK(fabs(e->eps - rep.shape.eps) < 0.01, "%s: eps change %.2e < 0.01", name,
          e->eps - rep.shape.eps);
    CHECK(fabs(e->period / rep.shape.period - 1) < 0.01, "%s: period change %.2e < 1 %%", name,
          e->period / rep.shape.period - 1);
    eng_outcome_free(&o);
  }
  eng_sim_free(sim);
  eng_particles_free(&p);
}

static void too_fast(void)
{
  eng_pile_params pp;
  eng_pile_default(&pp, ENG_PACK_RCP);
  pp.particle_radius = 150;
  pp.period = 1.5 * 3600;
  eng_particles p;
  eng_pile_report rep;
  char err[512] = "";
  eng_status st = eng_pile_build(&pp, &p, &rep, NULL, NULL, err, sizeof err);
  check_note("P0 = 1.5 h: %s: %s", eng_status_name(st), err);
  CHECK(st == ENG_ERR_PHYSICAL && strstr(err, "does not hold P0 = 1.5 h"),
        "P0 = 1.5 h: a physical outcome that says so");
  if (st == ENG_OK) eng_particles_free(&p);
}

int main(void)
{
  check_traps();
  too_fast();
  hold(ENG_PACK_HCP, 150, "HCP r = 150 m");
  hold(ENG_PACK_RCP, 150, "RCP r = 150 m");
  return check_done();
}
