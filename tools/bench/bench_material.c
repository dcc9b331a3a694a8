/* bench_material: the friction angle of the RCP material, measured without a tide.
 *
 * Test: the settled progenitor (no planet) is spun up in steps of d Omega_hat (0.02),
 * each a rigid increment of the spin about +z added to every particle (v += dw z x r,
 * w += dw z), then held for `hold` dynamical times t_dyn = 1/sqrt(G rho_bulk) with full
 * SSDEM and self-gravity (the project's default numerics: h = t_c/30, tree theta 0.7,
 * gravity every 20 steps). After each hold the body is analysed (FoF, docs/design.md section 7):
 * it has failed when a particle has left the largest remnant, when its elongation or
 * its oblateness 1 - c/a (equivalent-ellipsoid axes, smooth in the particle positions)
 * has moved by more than 0.02 from the first level's, or when its spin has fallen by more
 * than 1 % of the level during the hold: L is conserved, so the moment of inertia grew by
 * 1 %, the body yielded (the first sign of failure: the shape thresholds follow a level
 * or two later). The failure spin lies between the
 * last level held and the first failed; it is converted to a friction angle with
 * Holsapple's (2004, 2007) Drucker-Prager spin limit of a sphere (eng_theory_spin_limits,
 * as `rubble theory spin-limits`), by bisection in phi.
 * Omega_hat = |w| / sqrt(4 pi G rho_bulk / 3), rho_bulk the body's M / (4/3 pi R^3), the
 * theory's convention.
 * The rate check: --hold H and --hold 2H must give failure spins within 0.01 (one step
 * brackets it to 0.02, so equal brackets is what can be shown at this step).
 *
 * usage: bench_material [--radius 80[,60,...]] [--sets 0,1,2] [--step 0.02] [--hold 2]
 *                       [--start 0.6]
 * Sets: 0 = (mu_S, beta) (0.2, 0.3), the paper's 18 deg; 1 = (0.6, 0.5), 27 deg;
 * 2 = (1.0, 0.8), 32 deg. Last line:
 * bench material r80_s0_phi=... r80_s0_omega=... ... cpu_s=... */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "engine.h"

static const double SETS[3][3] = {{0.2, 0.3, 18}, {0.6, 0.5, 27}, {1.0, 0.8, 32}};

static double cpu(void)
{
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void die(const char *what, const char *err)
{
  fprintf(stderr, "bench_material: %s: %s\n", what, err);
  exit(1);
}

/* phi (deg) whose sphere spin limit omega_max is w (0 below the 1-deg limit, 90 above) */
static double phi_of(double w)
{
  double lo = 1, hi = 89, wmin, wmax;
  char err[256];
  for (int k = 0; k < 60; k++) {
    double mid = 0.5 * (lo + hi);
    if (eng_theory_spin_limits(mid, 1, 1, &wmin, &wmax, err, sizeof err)) die("theory", err);
    if (wmax < w)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

typedef struct state {
  double m_lr, eps, obl, omega;
  long lost;
} state;

static state analyse(const eng_particles *p, double m0, double wscale)
{
  eng_analysis_params ap;
  eng_analysis_default(&ap);
  ap.m0 = m0;
  eng_outcome o;
  char err[256];
  if (eng_outcome_compute(p, &ap, &o, err, sizeof err)) die("analysis", err);
  const eng_shape *s = &o.shape[0];
  state st = {o.m_lr_over_m0, 1 - 0.5 * (s->b_eq / s->a_eq + s->c_eq / s->a_eq),
              1 - s->c_eq / s->a_eq, 0, o.n_lost};
  st.omega = sqrt(s->w[0] * s->w[0] + s->w[1] * s->w[1] + s->w[2] * s->w[2]) / wscale;
  eng_outcome_free(&o);
  return st;
}

/* adds a rigid spin increment dw about +z through the centre of mass */
static void spin_up(eng_particles *p, double dw)
{
  double m = 0, c[3] = {0, 0, 0};
  for (size_t i = 0; i < p->n; i++) {
    m += p->m[i];
    c[0] += p->m[i] * p->x[i];
    c[1] += p->m[i] * p->y[i];
  }
  c[0] /= m;
  c[1] /= m;
  for (size_t i = 0; i < p->n; i++) {
    p->vx[i] -= dw * (p->y[i] - c[1]);
    p->vy[i] += dw * (p->x[i] - c[0]);
    p->wz[i] += dw;
  }
}

typedef struct result {
  size_t n;
  double held, failed, phi_lo, phi_hi, cpu_build, cpu_spin;
  const char *how;
} result;

static result measure(double r, int set, double start, double step, double hold)
{
  result res = {0};
  eng_pile_params pp;
  eng_pile_default(&pp, ENG_PACK_RCP);
  pp.particle_radius = r;
  pp.mat.mu_s = SETS[set][0];
  pp.mat.beta = SETS[set][1];
  double rho = 2470; /* the paper's bulk density: sets P0 for the start spin */
  double wscale0 = sqrt(4 * M_PI * ENG_G * rho / 3);
  pp.period = 2 * M_PI / (start * wscale0);
  eng_particles p;
  eng_pile_report rep;
  char err[512];
  double c0 = cpu();
  if (eng_pile_build(&pp, &p, &rep, NULL, NULL, err, sizeof err)) die("pile", err);
  res.cpu_build = cpu() - c0;
  res.n = p.n;
  double wscale = sqrt(4 * M_PI * ENG_G * rep.bulk_density / 3);
  double tdyn = 1 / sqrt(ENG_G * rep.bulk_density);

  eng_config cfg;
  eng_config_default(&cfg);
  cfg.mat = pp.mat;
  cfg.h = eng_sim_default_h(&cfg.mat, &p);
  cfg.gravity = ENG_GRAVITY_TREE;
  cfg.theta = 0.7;
  cfg.grav_every = 20;
  eng_sim *sim;
  if (eng_sim_new(&sim, &cfg, &p, err, sizeof err)) die("sim", err);
  long nhold = (long)(hold * tdyn / cfg.h);
  c0 = cpu();
  state ref = {0}, st = {0};
  double level = 0, last_held = 0;
  res.how = "held to 1.1";
  for (int k = 0;; k++) {
    st = analyse(eng_sim_particles(sim), rep.mass, wscale);
    if (k == 0) level = st.omega;
    double target = k == 0 ? level : level + step;
    if (k > 0) spin_up(eng_sim_particles_mut(sim), (target - st.omega) * wscale);
    level = target;
    if (eng_sim_run(sim, nhold, NULL, 0, NULL, err, sizeof err)) die("run", err);
    st = analyse(eng_sim_particles(sim), rep.mass, wscale);
    if (k == 0) ref = st;
    printf("  r %2.0f m set %d  Omega_hat %.3f (now %.3f)  M_lr/M0 %.4f  eps %.4f  1-c/a %.4f"
           "  lost %ld\n",
           r, set, level, st.omega, st.m_lr, st.eps, st.obl, st.lost);
    fflush(stdout);
    if (st.lost > 0) {
      res.how = "mass loss";
      break;
    }
    if (fabs(st.eps - ref.eps) > 0.02) {
      res.how = "elongation";
      break;
    }
    if (fabs(st.obl - ref.obl) > 0.02) {
      res.how = "flattening";
      break;
    }
    if (st.omega < 0.99 * level) {
      res.how = "spin fell";
      break;
    }
    last_held = level;
    if (level > 1.1) break;
  }
  res.cpu_spin = cpu() - c0;
  res.held = last_held;
  res.failed = level;
  res.phi_lo = last_held > 0 ? phi_of(last_held) : 0;
  res.phi_hi = phi_of(level);
  eng_sim_free(sim);
  eng_particles_free(&p);
  return res;
}

static int parse_list(const char *s, double *v, int max)
{
  int n = 0;
  char *end;
  while (*s && n < max) {
    v[n++] = strtod(s, &end);
    if (end == s) return -1;
    s = *end == ',' ? end + 1 : end;
  }
  return n;
}

int main(int argc, char **argv)
{
  double radii[4] = {80}, setsd[3] = {0, 1, 2}, step = 0.02, hold = 2, start = 0.6;
  int nr = 1, ns = 3;
  for (int a = 1; a < argc; a++) {
    const char *v = a + 1 < argc ? argv[a + 1] : NULL;
    if (!strcmp(argv[a], "--radius") && v)
      nr = parse_list(argv[++a], radii, 4);
    else if (!strcmp(argv[a], "--sets") && v)
      ns = parse_list(argv[++a], setsd, 3);
    else if (!strcmp(argv[a], "--step") && v)
      step = atof(argv[++a]);
    else if (!strcmp(argv[a], "--hold") && v)
      hold = atof(argv[++a]);
    else if (!strcmp(argv[a], "--start") && v)
      start = atof(argv[++a]);
    else {
      fprintf(stderr, "usage: bench_material [--radius 80,60,40] [--sets 0,1,2] [--step 0.02] "
                      "[--hold 2] [--start 0.6]\n");
      return 2;
    }
  }
  if (nr < 1 || ns < 1 || !(step > 0) || !(hold > 0) || !(start > 0)) {
    fprintf(stderr, "bench_material: bad option value\n");
    return 2;
  }
  printf("# spin-up to failure: step %.3f in Omega_hat, hold %.1f t_dyn, start %.2f\n", step, hold,
         start);
  result res[4][3];
  for (int i = 0; i < nr; i++)
    for (int j = 0; j < ns; j++) res[i][j] = measure(radii[i], (int)setsd[j], start, step, hold);
  printf("\n| r (m) | N | (mu_S, beta) | paper phi | held | failed | by | phi (deg) | build CPU s "
         "| spin-up CPU s |\n");
  printf("|---|---|---|---|---|---|---|---|---|---|\n");
  char line[4096];
  size_t len = (size_t)snprintf(line, sizeof line, "bench material");
  double total = 0;
  for (int i = 0; i < nr; i++)
    for (int j = 0; j < ns; j++) {
      const result *r = &res[i][j];
      int s = (int)setsd[j];
      printf("| %.0f | %zu | (%.1f, %.1f) | %.0f | %.2f | %.2f | %s | %.1f-%.1f | %.0f | %.0f |\n",
             radii[i], r->n, SETS[s][0], SETS[s][1], SETS[s][2], r->held, r->failed, r->how,
             r->phi_lo, r->phi_hi, r->cpu_build, r->cpu_spin);
      len += (size_t)snprintf(
          line + len, sizeof line - len, " r%.0f_s%d_phi=%.1f r%.0f_s%d_omega=%.2f", radii[i], s,
          0.5 * (r->phi_lo + r->phi_hi), radii[i], s, 0.5 * (r->held + r->failed));
      total += r->cpu_build + r->cpu_spin;
    }
  printf("%s cpu_s=%.0f\n", line, total);
  return 0;
}
