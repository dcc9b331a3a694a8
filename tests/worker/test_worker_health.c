/* Numerical health of the progenitor (docs/design.md 3.6, wrk_pile_health in worker/pile.h):
 * the isolated check under the job's numerics gives finite, non-negative errors, the
 * angular-momentum error is within what round-off (direct gravity) or the tree's measured
 * force error allows, the result is deterministic (also through the health cache), and a
 * bad time step shows.
 *
 * Pile: the worker's own HCP pile of a 1 km body of 150 m spheres (135 particles, paper
 * material, P0 = 4.3 h), built into a temporary packings directory through wrk_pile_get
 * exactly as a job gets it. */
#define _GNU_SOURCE
#include <fenv.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "pile.h"
#include "../common/check.h"

/* The job's numerics as worker/scene.c setup_sim makes them (tide is switched off by the
 * health check itself). */
static void job_config(const wrk_job *job, const eng_particles *p, double spc,
                       eng_gravity_kind grav, eng_config *cfg)
{
  eng_config_default(cfg);
  cfg->mat = job->mat;
  cfg->h = eng_contact_time(&cfg->mat, p) / spc;
  cfg->skin = job->num.skin;
  cfg->gravity = grav;
  cfg->theta = job->num.theta;
  cfg->grav_every = job->num.gravity_every;
}

static double norm3(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* sum_i m_i |r_i - com| |a_i| over the particles of p (the largest torque the field a
 * could exert if every term pointed the same way), N m; and the same for the "lever" sum
 * of |L|'s terms, sum m |r||v| + sum I |w|, kg m^2/s. */
/* centre of mass and its velocity */
static void com(const eng_particles *p, double c[3], double vc[3])
{
  double m = 0;
  for (int a = 0; a < 3; a++) c[a] = vc[a] = 0;
  for (size_t i = 0; i < p->n; i++) {
    m += p->m[i];
    c[0] += p->m[i] * p->x[i];
    c[1] += p->m[i] * p->y[i];
    c[2] += p->m[i] * p->z[i];
    vc[0] += p->m[i] * p->vx[i];
    vc[1] += p->m[i] * p->vy[i];
    vc[2] += p->m[i] * p->vz[i];
  }
  for (int a = 0; a < 3; a++) {
    c[a] /= m;
    vc[a] /= m;
  }
}

static void sums(const eng_particles *p, const double *ax, const double *ay, const double *az,
                 double *torque, double *lever)
{
  double c[3], vc[3];
  com(p, c, vc);
  *torque = *lever = 0;
  for (size_t i = 0; i < p->n; i++) {
    double r[3] = {p->x[i] - c[0], p->y[i] - c[1], p->z[i] - c[2]};
    double v[3] = {p->vx[i] - vc[0], p->vy[i] - vc[1], p->vz[i] - vc[2]};
    double w[3] = {p->wx[i], p->wy[i], p->wz[i]};
    if (ax) {
      double a[3] = {ax[i], ay[i], az[i]};
      *torque += p->m[i] * norm3(r) * norm3(a);
    }
    *lever += p->m[i] * norm3(r) * norm3(v) + 0.4 * p->m[i] * p->s[i] * p->s[i] * norm3(w);
  }
}

static double angmom(const eng_particles *p)
{
  double c[3], vc[3], l[3] = {0, 0, 0};
  com(p, c, vc);
  for (size_t i = 0; i < p->n; i++) {
    double r[3] = {p->x[i] - c[0], p->y[i] - c[1], p->z[i] - c[2]};
    double v[3] = {p->vx[i] - vc[0], p->vy[i] - vc[1], p->vz[i] - vc[2]};
    double I = 0.4 * p->m[i] * p->s[i] * p->s[i];
    l[0] += p->m[i] * (r[1] * v[2] - r[2] * v[1]) + I * p->wx[i];
    l[1] += p->m[i] * (r[2] * v[0] - r[0] * v[2]) + I * p->wy[i];
    l[2] += p->m[i] * (r[0] * v[1] - r[1] * v[0]) + I * p->wz[i];
  }
  return norm3(l);
}

int main(void)
{
  feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
  char dir[] = "/tmp/rubble-test-health-XXXXXX";
  if (!mkdtemp(dir)) {
    perror("mkdtemp");
    return 1;
  }
  const char *text = "{\"encounter\":{\"q\":1.6,\"v_inf\":6},"
                     "\"body\":{\"packing\":\"hcp\",\"particle_radius\":150,\"radius\":1000}}";
  wrk_job job;
  wrk_errlist e;
  wrk_errlist_init(&e);
  if (wrk_job_parse(text, strlen(text), &job, &e) != 0) {
    printf("Bail out! job does not parse\n");
    return 1;
  }
  wrk_errlist_free(&e);
  eng_particles p;
  wrk_pile_info info;
  wrk_err kind;
  char err[1024];
  if (wrk_pile_get(&job, dir, &p, &info, NULL, NULL, &kind, err, sizeof err) != 0) {
    printf("Bail out! pile: %s\n", err);
    return 1;
  }
  CHECK(isnan(info.energy_err) && isnan(info.angmom_err) && info.health_steps == 0,
        "before the check energy_err and angmom_err are not known (NAN)");
  const double spc = job.num.steps_per_contact; /* 30 by default */

  /* 1. Default numerics (tree gravity, theta 0.5). Bound on the angular-momentum drift:
   * contact forces and torques conserve L exactly (equal and opposite forces along the
   * lever arms l_p + l_n = d, docs/design.md 7), leapfrog conserves it for any force that does; the
   * tree's forces are not pairwise antisymmetric, so L changes at most at the rate
   * tau = sum m_i |r_i| |a_tree,i - a_direct,i| (all error torques aligned). Over T = n h
   * |dL| <= T tau; tau is measured at t = 0 and the body moves by less than a particle
   * radius in T (rigid rotation by omega T ~ 0.1 rad, settled), so the errors keep their
   * size: a factor 2 covers their change. Round-off adds ~1e-13 (test 2), negligible. */
  eng_config cfg;
  job_config(&job, &p, spc, ENG_GRAVITY_TREE, &cfg);
  int rc = wrk_pile_health(&cfg, &p, WRK_HEALTH_STEPS, &info, err, sizeof err);
  CHECK(rc == 0, "health check runs (%s)", rc ? err : "ok");
  double *a = calloc(6 * p.n, sizeof *a);
  eng_gravity_tree(&p, cfg.G, cfg.theta, a, a + p.n, a + 2 * p.n, NULL, err, sizeof err);
  eng_gravity_direct(&p, cfg.G, a + 3 * p.n, a + 4 * p.n, a + 5 * p.n, NULL, err, sizeof err);
  for (size_t k = 0; k < 3 * p.n; k++) a[k] -= a[3 * p.n + k];
  double tau, lever;
  sums(&p, a, a + p.n, a + 2 * p.n, &tau, &lever);
  free(a);
  double l0 = angmom(&p), T = (double)info.health_steps * cfg.h;
  double bound_tree = 2 * T * tau / l0;
  printf("# tree: N = %zu, h = %.4g s, T = %.4g s, energy_err = %.3g, angmom_err = %.3g "
         "(bound %.3g), dissipated %.3g\n",
         p.n, cfg.h, T, info.energy_err, info.angmom_err, bound_tree, info.energy_dissipated_frac);
  CHECK(info.health_steps == WRK_HEALTH_STEPS, "%ld steps", info.health_steps);
  CHECK(isfinite(info.energy_err) && info.energy_err >= 0, "energy_err finite and >= 0: %g",
        info.energy_err);
  CHECK(isfinite(info.angmom_err) && info.angmom_err >= 0, "angmom_err finite and >= 0: %g",
        info.angmom_err);
  CHECK(isfinite(info.energy_dissipated_frac), "energy_dissipated_frac finite: %g",
        info.energy_dissipated_frac);
  CHECK(info.angmom_err <= bound_tree, "tree: angmom_err %.3g <= 2 T tau_tree/|L| = %.3g",
        info.angmom_err, bound_tree);

  /* 2. Determinism: the same pile and numerics give the same bits (a resumed job
   * recomputes the check and must report what the first attempt reported). */
  wrk_pile_info again = info;
  wrk_pile_health(&cfg, &p, WRK_HEALTH_STEPS, &again, err, sizeof err);
  CHECK(memcmp(&again.energy_err, &info.energy_err, sizeof(double)) == 0 &&
            memcmp(&again.angmom_err, &info.angmom_err, sizeof(double)) == 0,
        "deterministic: same energy_err and angmom_err bits on a second call");

  /* the health cache beside the pile: a miss computes and stores, a hit reads back the
   * same bits (cJSON prints doubles so that they round-trip) */
  int hit1 = -1, hit2 = -1;
  wrk_pile_info c1 = info, c2 = info;
  int rc1 = wrk_pile_health_cached(&cfg, &p, WRK_HEALTH_STEPS, dir, &c1, &hit1, NULL, NULL, err,
                                   sizeof err);
  int rc2 = wrk_pile_health_cached(&cfg, &p, WRK_HEALTH_STEPS, dir, &c2, &hit2, NULL, NULL, err,
                                   sizeof err);
  CHECK(rc1 == 0 && rc2 == 0 && hit1 == 0 && hit2 == 1, "health cache: miss, then hit");
  CHECK(memcmp(&c1.energy_err, &info.energy_err, sizeof(double)) == 0 &&
            memcmp(&c2.energy_err, &info.energy_err, sizeof(double)) == 0 &&
            memcmp(&c2.angmom_err, &info.angmom_err, sizeof(double)) == 0 &&
            memcmp(&c2.energy_dissipated_frac, &info.energy_dissipated_frac, sizeof(double)) == 0 &&
            c2.health_steps == info.health_steps,
        "health cache hit: the bits of a recomputation");

  /* 3. Direct gravity: every force is then pairwise, so only round-off moves L. Each
   * step adds a few ulp of every term of L's sum: |dL| <= n * 16 eps * lever, with
   * lever = sum m |r||v| + sum I |w| (16 ulp per step for the kick, drift and the sums). */
  job_config(&job, &p, spc, ENG_GRAVITY_DIRECT, &cfg);
  rc = wrk_pile_health(&cfg, &p, WRK_HEALTH_STEPS, &info, err, sizeof err);
  sums(&p, NULL, NULL, NULL, &tau, &lever);
  double bound_ro = (double)WRK_HEALTH_STEPS * 16 * DBL_EPSILON * lever / l0;
  printf("# direct: energy_err = %.3g, angmom_err = %.3g (bound %.3g), dissipated %.3g\n",
         info.energy_err, info.angmom_err, bound_ro, info.energy_dissipated_frac);
  CHECK(rc == 0 && info.angmom_err <= bound_ro, "direct: angmom_err %.3g <= round-off bound %.3g",
        info.angmom_err, bound_ro);
  /* the settled pile is quiescent: the integrator has almost nothing to get wrong, so the
   * energy error is tiny; the spring energy of the self-weight contacts is ~1e-4 |E_0|
   * (k x^2/2 with x = m g/k per contact, a few hundred contacts, |E_0| ~ 0.6 G M^2/R) and
   * only a fraction of it moves */
  CHECK(rc == 0 && info.energy_err < 1e-4, "direct, settled pile: energy_err %.3g < 1e-4",
        info.energy_err);

  /* 4. A bad time step shows. The settled pile hardly moves, so excite it: every particle
   * gets a random velocity of 0.05 m/s (xorshift, fixed seed; kinetic energy ~1e-3 |E_0|,
   * overlap swing ~0.1 m, far below the 3 % guard), and the contacts are made elastic
   * (eps_n = eps_s = 1) and frictionless (mu_S = mu_R = mu_T = 0) so that damping cannot
   * hide the integrator's error (a Coulomb slider dissipates mu_S F_N |u_t| at every
   * slipping contact: a steady loss far above the swing; the earlier slider, which fell to
   * the dashpot's force on slip, dissipated nothing at eps_S = 1). Kick-drift-kick
   * on a contact spring of frequency w keeps a shadow energy; the energy at synchronised
   * states swings about it with relative amplitude ~(w h)^2/4, w ~ pi/t_c: the swings, and
   * so the largest rise above the running minimum, scale as h^2, (50/10.5)^2 = 22.7 from
   * h = t_c/50 to t_c/10.5 (the largest h the config check allows is t_c/10). We require
   * a factor 5: the h^2 law with room for the nonlinear contact births and deaths of the
   * lattice. */
  uint64_t s = 88172645463325252ull;
  for (size_t i = 0; i < p.n; i++) {
    double u[3];
    for (int k = 0; k < 3; k++) {
      s ^= s << 13;
      s ^= s >> 7;
      s ^= s << 17;
      u[k] = (double)(s >> 11) / 9007199254740992.0 - 0.5;
    }
    double nu = norm3(u);
    p.vx[i] += 0.05 * u[0] / nu;
    p.vy[i] += 0.05 * u[1] / nu;
    p.vz[i] += 0.05 * u[2] / nu;
  }
  double err_h[2], spcs[2] = {50, 10.5};
  for (int k = 0; k < 2; k++) {
    job_config(&job, &p, spcs[k], ENG_GRAVITY_DIRECT, &cfg);
    cfg.mat.eps_n = cfg.mat.eps_s = 1;
    cfg.mat.mu_s = cfg.mat.mu_r = cfg.mat.mu_t = 0;
    /* the h law shows at every step's synchronised state; a K-block of 20 steps (the
     * default) spans 0.4 t_c here and samples the contact swing too coarsely */
    cfg.grav_every = 1;
    rc = wrk_pile_health(&cfg, &p, WRK_HEALTH_STEPS, &info, err, sizeof err);
    err_h[k] = rc == 0 ? info.energy_err : NAN;
    printf(
        "# excited, elastic, h = t_c/%g: energy_err = %.3g, angmom_err = %.3g, dissipated %.3g\n",
        spcs[k], info.energy_err, info.angmom_err, info.energy_dissipated_frac);
  }
  CHECK(err_h[1] > 5 * err_h[0], "h = t_c/10.5 gives energy_err %.3g > 5 x that of t_c/50 (%.3g)",
        err_h[1], err_h[0]);

  eng_particles_free(&p);
  wrk_job_free(&job);
  char cmd[200];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
  return check_done();
}
