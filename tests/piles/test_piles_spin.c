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

/* spin_principal: the pile at rest is turned so that its axis of largest moment lies along
 * the spin axis (+z) before the rigid spin-up. A rigid rotation about a principal axis has
 * L = I w parallel to w, and about the largest moment it is a short-axis rotation: rotation
 * index +1 (docs/design.md 7). Settling below KE_rel = 1e-6 G M^2/R moves the spheres by far
 * less than their size, so the settled pile keeps both: index +1 and w within tumble_angle
 * (1 deg) of L. Without the turn the same pile (RCP r = 150 m, seed 2) is spun about +z
 * whatever its axes; seed 2's +z lies in the plane of its two smaller moments (index -1,
 * a long-axis rotation, stable only without dissipation), which is what the check of the
 * turned pile must differ from. The key says spin_principal=1 only when set. */
static void principal(void)
{
  double idx[2] = {0, 0};
  char keys[2][2048];
  for (int turn = 0; turn < 2; turn++) {
    eng_pile_params pp;
    eng_pile_default(&pp, ENG_PACK_RCP);
    pp.particle_radius = 150;
    pp.seed = 2;
    pp.spin_principal = turn;
    eng_pile_key(&pp, keys[turn], sizeof keys[turn]);
    eng_particles p;
    eng_pile_report rep;
    char err[256];
    eng_status st = eng_pile_build(&pp, &p, &rep, NULL, NULL, err, sizeof err);
    CHECK(st == ENG_OK, "spin_principal %d: built %s", turn, st == ENG_OK ? "" : err);
    if (st != ENG_OK) continue;
    idx[turn] = rep.shape.rot_index;
    double cz = fabs(rep.shape.axis[2][2]);
    check_note("spin_principal %d: N = %zu, rotation index %.4f, w-L angle %.3g deg, largest "
               "moment's axis %.3g deg from +z, moments %.6g %.6g %.6g",
               turn, rep.n, rep.shape.rot_index, rep.shape.spin_angle * 180 / M_PI,
               acos(fmin(1, cz)) * 180 / M_PI, rep.shape.moments[0], rep.shape.moments[1],
               rep.shape.moments[2]);
    if (turn) {
      eng_analysis_params ap;
      eng_analysis_default(&ap);
      CHECK(rep.shape.rot_index > 1 - ap.tumble_tol && rep.shape.spin_angle < ap.tumble_angle &&
                !rep.shape.tumbling,
            "turned: a short-axis principal rotation (index %.4f, w %.3g deg from L)",
            rep.shape.rot_index, rep.shape.spin_angle * 180 / M_PI);
    }
    eng_particles_free(&p);
  }
  CHECK(idx[0] < 0, "not turned, the same pile: spun about another axis (index %.4f)", idx[0]);
  CHECK(!strstr(keys[0], "spin_principal") && strstr(keys[1], " spin_principal=1"),
        "the pile key names spin_principal only when set");
}

int main(void)
{
  check_traps();
  principal();
  too_fast();
  hold(ENG_PACK_HCP, 150, "HCP r = 150 m");
  hold(ENG_PACK_RCP, 150, "RCP r = 150 m");
  return check_done();
}
