/* Cold collapse of a uniform sphere through the integrator.
 *
 * A pressureless uniform ball at rest collapses homologously: every shell reaches the
 * centre at the free-fall time t_ff = sqrt(3 pi/(32 G rho)). With N points the
 * collapse is stopped by the Poisson density fluctuations (the core bounces at a
 * radius ~R N^-1/3, Aarseth, Lin & Papaloizou 1988) and the half-mass radius r50 has
 * its first minimum at t_ff to within a few percent: the check asks for 10 %.
 *
 * Why contacts do not matter here: N = 200 spheres of radius s = 2 m in R = 1 km
 * would fill a ball of only ~14 m, against the ~60-200 m bounce radius, so only a few
 * percent of the particles meet during the bounce (n sigma L ~ 1e-4 per m over a few
 * hundred m); the contacts are elastic (eps = 1) and frictionless (mu_S = mu_R = mu_T = 0)
 * so that the few that happen do not dissipate sub-clumps into a dense core (with the
 * Coulomb slider a sliding contact dissipates mu_S F_N |u_t| even at eps_S = 1: with the
 * default mu_S the core clumps and its minimum comes late; the earlier slider, which
 * dropped to the dashpot's force on slip, dissipated nothing at eps_S = 1); the softening length s = 2 m is far below
 * every collective scale. Contacts are still resolved: near the centre the infall
 * speed reaches sqrt(2 G M/r) ~ 10 m/s at r ~ 20 m; with h = 0.157 s/(6 v),
 * v = 2.9 R/t_ff, and t_c = 10 h, such an impact's overlap 10 m/s t_c/pi is ~0.3 s,
 * below the integrator's 50 % guard. A 30 m Verlet skin keeps neighbour rebuilds rare
 * at these speeds. Gravity is the tree (theta 0.5), every K = 10 steps (r-RESPA),
 * t_ff = 1000 s; the run stops at 1.2 t_ff (the minimum must come before). */
#include "../common/check.h"

#define NP 200

static int cmpd(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double r50(const eng_particles *p)
{
  double cx = 0, cy = 0, cz = 0, m = 0, r[NP];
  for (size_t i = 0; i < p->n; i++) {
    cx += p->m[i] * p->x[i];
    cy += p->m[i] * p->y[i];
    cz += p->m[i] * p->z[i];
    m += p->m[i];
  }
  cx /= m;
  cy /= m;
  cz /= m;
  for (size_t i = 0; i < p->n; i++) {
    double dx = p->x[i] - cx, dy = p->y[i] - cy, dz = p->z[i] - cz;
    r[i] = sqrt(dx * dx + dy * dy + dz * dz);
  }
  qsort(r, p->n, sizeof r[0], cmpd);
  return 0.5 * (r[p->n / 2 - 1] + r[p->n / 2]);
}

int main(void)
{
  check_traps();
  const double R = 1000.0, s = 2.0, t_ff = 1000.0, G = ENG_G;
  const double rho = 3.0 * M_PI / (32.0 * G * t_ff * t_ff);
  const double M = rho * 4.0 / 3.0 * M_PI * R * R * R;
  eng_particles p;
  check_uniform_ball(&p, NP, R, M, s, 2024);
  double v = 2.9 * R / t_ff, h = 0.157 * s / (6.0 * v), tc = 10.0 * h;
  eng_config c;
  eng_config_default(&c);
  c.mat.eps_n = 1.0;
  c.mat.eps_s = 1.0;
  c.mat.mu_s = 0.0;
  c.mat.mu_r = 0.0;
  c.mat.mu_t = 0.0;
  c.skin = 30.0;
  double mu = 0.5 * p.m[0], le = log(c.mat.eps_n);
  c.mat.k_n = mu * (M_PI * M_PI + le * le) / (tc * tc); /* docs/design.md section 7: t_c */
  c.mat.k_s = 2.0 / 7.0 * c.mat.k_n;
  c.h = h;
  c.gravity = ENG_GRAVITY_TREE;
  c.G = G;
  c.theta = 0.5;
  c.grav_every = 10;
  char err[256];
  eng_sim *sim;
  eng_status st = eng_sim_new(&sim, &c, &p, err, sizeof err);
  CHECK(st == ENG_OK, "sim created (%s)", st == ENG_OK ? "ok" : err);
  if (st != ENG_OK) return 1;
  double rmin = r50(eng_sim_particles(sim)), tmin = 0.0, r0 = rmin;
  while (eng_sim_time(sim) < 1.2 * t_ff) {
    st = eng_sim_run(sim, c.grav_every, NULL, 0, NULL, err, sizeof err);
    if (st != ENG_OK) break;
    double r = r50(eng_sim_particles(sim));
    if (r < rmin) {
      rmin = r;
      tmin = eng_sim_time(sim);
    }
  }
  CHECK(st == ENG_OK, "collapse integrated to 1.2 t_ff (%s)", st == ENG_OK ? "ok" : err);
  printf("# r50: %.0f m -> min %.1f m at t = %.3f t_ff (%ld steps, max overlap %.3f, "
         "%zu contacts now)\n",
         r0, rmin, tmin / t_ff, eng_sim_step_count(sim), eng_sim_max_overlap(sim),
         eng_sim_contact_count(sim));
  CHECK(fabs(tmin / t_ff - 1.0) < 0.1, "first maximum compression at %.3f t_ff, within 10 %%",
        tmin / t_ff);
  CHECK(rmin < 0.3 * r0, "the sphere did collapse (r50 %.0f -> %.0f m)", r0, rmin);
  eng_sim_free(sim);
  check_particles_free(&p);
  return check_done();
}
