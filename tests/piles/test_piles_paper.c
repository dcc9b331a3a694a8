/* Rubble piles at the paper's sizes (suite 'slow': the RCP progenitor takes minutes).
 *
 * HCP r = 40 m and 60 m (docs/design.md carving, wholly inside): N from the lattice, packing
 * N (r/R)^3, bulk 3.34 g/cm^3 x packing; settled period within 1 % of P0 (L is conserved
 * through the spin-up and the body barely deforms).
 * RCP r = 40 m: the target packing >= 0.62 (the paper: 0.641 at N = 10,011), so
 * N = packing (R/r)^3 >= 9,688; particle density 3.85 g/cm^3, bulk = 3.85 x packing;
 * settled period within 1 % of P0.
 * One hour at P0 with (mu_S, beta) = (0.2, 0.3) at the paper's N (RCP r = 40 m; ~92,000
 * steps, ~20 min of one core): eps change < 0.01, period change < 1 %, no particle lost
 * (see test_piles_spin.c for why this must hold). */
#include "../common/check.h"

static int progress(const char *stage, double f, void *user)
{
  (void)user;
  static const char *last;
  if (stage != last) {
    printf("#   %s ...\n", stage);
    fflush(stdout);
    last = stage;
  }
  (void)f;
  return 0;
}

static void built(eng_packing packing, double r, eng_particles *p, eng_pile_report *rep,
                  const char *name)
{
  eng_pile_params pp;
  eng_pile_default(&pp, packing);
  pp.particle_radius = r;
  char err[512];
  eng_status st = eng_pile_build(&pp, p, rep, progress, NULL, err, sizeof err);
  CHECK(st == ENG_OK, "%s built %s", name, st == ENG_OK ? "" : err);
  if (st != ENG_OK) exit(1);
  printf("# %s: N = %zu, packing %.4f, particle %.3f, bulk %.4f g/cm^3, P = %.4f h, "
         "eps = %.4f, Omega_hat = %.3f, steps %ld\n",
         name, rep->n, rep->packing_fraction, rep->particle_density / 1000,
         rep->bulk_density / 1000, rep->shape.period / 3600, rep->shape.eps, rep->shape.omega_hat,
         rep->steps);
  double rho = packing == ENG_PACK_HCP ? 3340.0 : 3850.0;
  CHECK(fabs(rep->bulk_density / (rho * rep->packing_fraction) - 1) < 1e-12,
        "%s: bulk = particle density x packing", name);
  CHECK(fabs(rep->shape.period / pp.period - 1) < 0.01, "%s: settled period within 1 %% of P0",
        name);
}

static void hold_hour(eng_particles *p, const char *name)
{
  eng_pile_params pp;
  eng_pile_default(&pp, ENG_PACK_RCP);
  eng_config cfg;
  eng_config_default(&cfg);
  cfg.mat = pp.mat;
  cfg.h = eng_sim_default_h(&cfg.mat, p);
  cfg.gravity = ENG_GRAVITY_TREE;
  cfg.grav_every = pp.grav_every;
  eng_analysis_params ap;
  eng_analysis_default(&ap);
  char err[512];
  eng_shape s0;
  eng_shape_compute(p, NULL, p->n, &ap, &s0, err, sizeof err);
  eng_sim *sim;
  if (eng_sim_new(&sim, &cfg, p, err, sizeof err) != ENG_OK) {
    CHECK(0, "%s: sim: %s", name, err);
    return;
  }
  eng_status st = eng_sim_run(sim, (long)ceil(3600.0 / cfg.h), NULL, 0, NULL, err, sizeof err);
  CHECK(st == ENG_OK, "%s: one hour %s", name, st == ENG_OK ? "" : err);
  eng_outcome o;
  if (eng_outcome_compute(eng_sim_particles(sim), &ap, &o, err, sizeof err) == ENG_OK) {
    printf("# %s after 1 h: P = %.4f h (was %.4f), eps = %.4f (was %.4f)\n", name,
           o.shape[0].period / 3600, s0.period / 3600, o.shape[0].eps, s0.eps);
    CHECK(o.clumps.nclumps == 1, "%s: no particle lost", name);
    CHECK(fabs(o.shape[0].eps - s0.eps) < 0.01, "%s: eps change < 0.01", name);
    CHECK(fabs(o.shape[0].period / s0.period - 1) < 0.01, "%s: period change < 1 %%", name);
    eng_outcome_free(&o);
  }
  eng_sim_free(sim);
}

/* With arguments, runs only the named parts: hcp, rcp, hold (for running them one at a
 * time on a shared machine); meson runs all three. */
static int want(int argc, char **argv, const char *part)
{
  if (argc < 2) return 1;
  for (int k = 1; k < argc; k++) {
    if (strcmp(argv[k], part) == 0) return 1;
  }
  return 0;
}

int main(int argc, char **argv)
{
  check_traps();
  eng_particles p;
  eng_pile_report rep;
  if (want(argc, argv, "hcp")) {
    built(ENG_PACK_HCP, 40, &p, &rep, "HCP r = 40 m");
    CHECK(p.n == 10269, "HCP r = 40 m: N = 10,269 (lattice count, wholly inside)");
    eng_particles_free(&p);
    built(ENG_PACK_HCP, 60, &p, &rep, "HCP r = 60 m");
    CHECK(p.n == 2859, "HCP r = 60 m: N = 2,859 (lattice count, wholly inside)");
    eng_particles_free(&p);
  }
  if (want(argc, argv, "rcp")) {
    built(ENG_PACK_RCP, 40, &p, &rep, "RCP r = 40 m");
    CHECK(rep.packing_fraction >= 0.62, "RCP r = 40 m: packing %.4f >= 0.62", rep.packing_fraction);
    eng_particles_free(&p);
  }
  if (want(argc, argv, "hold")) {
    built(ENG_PACK_RCP, 40, &p, &rep, "RCP r = 40 m");
    hold_hour(&p, "RCP r = 40 m");
    eng_particles_free(&p);
  }
  return check_done();
}
