/* tools/bench.sh stability: where does the step blow up?
 *
 * Systems, paper particles (s = 40 m, 3.85 g/cm^3, eps = 0.55, default friction), for
 * k_N = 3.9e9 N/m and 10x stiffer:
 *  pair: two spheres pressed together by the central pull (c chosen so that the static
 *        overlap is 1e-3 s), with a small relative kick;
 *  pile: an HCP cluster (docs/design.md section 7 lattice, spheres whose centres lie within
 *        2.6 s of the origin) collapsing and settling under the same pull: every sphere
 *        has up to 12 contacts, so its stiffest mode is faster than a pair's.
 * h = x t_c for x = 0.05 .. 1.00 (t_c of the stiffest pair, eng_contact_time). Beyond
 * t_c/10 eng_sim_new refuses the step, so each sim is made with masses scaled up so that
 * h passes, and the masses are set back between runs (eng_sim_particles_mut; the forces
 * stored for the first kick are cleared: the start is unloaded). A run blows up when
 * the guard stops it (v_max = 100 x the free-fall speed sqrt(c R)) or its kinetic
 * energy after 4000 steps exceeds 100 x the work the pull can do, m c R. The boundary
 * is the first x that blows up; eng_config_check must refuse it (t_c/10 rule) with a
 * message naming t_contact/10.
 * Leapfrog theory for one undamped contact: unstable for w h > 2, w = pi/t_c, i.e.
 * x > 2/pi = 0.64; damping and many contacts lower it.
 * usage: bench_stability */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "engine.h"

static size_t build(int pile, eng_particles *p)
{
  const double s = 40, m = 4.0 / 3.0 * M_PI * s * s * s * 3850;
  double xs[2000], ys[2000], zs[2000];
  size_t n = 0;
  if (!pile) {
    xs[0] = -s;
    xs[1] = s;
    ys[0] = ys[1] = zs[0] = zs[1] = 0;
    n = 2;
  } else {
    const double dx = 2 * s, dy = sqrt(3.0) * s, dz = 2.0 / 3.0 * sqrt(6.0) * s;
    for (int k = -4; k <= 4; k++)
      for (int j = -4; j <= 4; j++)
        for (int i = -4; i <= 4; i++) {
          double x = i * dx + (((j + k) % 2 + 2) % 2) * dx / 2;
          double y = j * dy + ((k % 2 + 2) % 2) * dy / 3;
          double z = k * dz;
          if (x * x + y * y + z * z <= (2.6 * s) * (2.6 * s) && n < 2000) {
            xs[n] = x;
            ys[n] = y;
            zs[n] = z;
            n++;
          }
        }
  }
  char err[256];
  if (eng_particles_alloc(p, n, err, sizeof err) != ENG_OK) exit(1);
  p->n = n;
  double c[3] = {0, 0, 0};
  for (size_t i = 0; i < n; i++) {
    c[0] += xs[i];
    c[1] += ys[i];
    c[2] += zs[i];
  }
  for (size_t i = 0; i < n; i++) {
    p->x[i] = xs[i] - c[0] / (double)n;
    p->y[i] = ys[i] - c[1] / (double)n;
    p->z[i] = zs[i] - c[2] / (double)n;
    p->vx[i] = p->vy[i] = p->vz[i] = p->wx[i] = p->wy[i] = p->wz[i] = 0;
    p->fx[i] = p->fy[i] = p->fz[i] = p->tx[i] = p->ty[i] = p->tz[i] = 0;
    p->m[i] = m;
    p->s[i] = s;
    p->fixed[i] = 0;
    p->id[i] = i;
  }
  return n;
}

/* 1: blew up, 0: stable; *why says how. */
static int trial(int pile, double k_n, double x, char *why, size_t wl)
{
  eng_particles p;
  build(pile, &p);
  const double s = 40, m = p.m[0];
  eng_config cfg;
  eng_config_default(&cfg);
  cfg.mat.k_n = k_n;
  cfg.mat.k_s = 2.0 / 7.0 * k_n;
  double tc = eng_contact_time(&cfg.mat, &p);
  double c = 1e-3 * s * k_n / m; /* pair static overlap m c/k = 1e-3 s */
  double R = pile ? 2.6 * s + s : 2 * s;
  cfg.central_pull = c;
  cfg.v_max = 100 * sqrt(c * R);
  cfg.h = x * tc;
  if (!pile) {
    p.vx[0] = 1e-3 * sqrt(c * R);
    p.vx[1] = -p.vx[0];
  }
  double scale = x > 0.099 ? pow(x / 0.099, 2) : 1.0; /* t_c grows as sqrt(m) */
  for (size_t i = 0; i < p.n; i++) p.m[i] *= scale;
  char err[512];
  eng_sim *sim = NULL;
  eng_status st = eng_sim_new(&sim, &cfg, &p, err, sizeof err);
  if (st) {
    snprintf(why, wl, "setup: %.300s", err);
    eng_particles_free(&p);
    return -1;
  }
  eng_particles *q = eng_sim_particles_mut(sim);
  for (size_t i = 0; i < q->n; i++) {
    q->m[i] = m;
    q->fx[i] = q->fy[i] = q->fz[i] = q->tx[i] = q->ty[i] = q->tz[i] = 0;
  }
  st = eng_sim_run(sim, 4000, NULL, 0, NULL, err, sizeof err);
  int blown = 0;
  if (st == ENG_ERR_NUMERICAL) {
    blown = 1;
    snprintf(why, wl, "guard at step %ld: %.200s", eng_sim_step_count(sim), err);
  } else if (st) {
    blown = 1;
    snprintf(why, wl, "%s: %.200s", eng_status_name(st), err);
  } else {
    eng_energy e;
    eng_sim_energy(sim, &e);
    double bound = 100 * (double)p.n * m * c * R;
    blown = e.kin_trans + e.kin_rot > bound;
    snprintf(why, wl, "kinetic energy %.3g J after 4000 steps (bound %.3g J), max overlap %.3g",
             e.kin_trans + e.kin_rot, bound, eng_sim_max_overlap(sim));
  }
  eng_sim_free(sim);
  eng_particles_free(&p);
  return blown;
}

int main(void)
{
  const double kn[2] = {3.9e9, 3.9e10};
  int refused_all = 1;
  double worst = 1;
  printf("| system | k_N N/m | h/t_c | result | detail |\n|---|---|---|---|---|\n");
  double boundary[2][2];
  for (int pile = 0; pile < 2; pile++)
    for (int a = 0; a < 2; a++) {
      boundary[pile][a] = NAN;
      for (double x = 0.05; x <= 1.0001; x += 0.05) {
        char why[400];
        int b = trial(pile, kn[a], x, why, sizeof why);
        printf("| %s | %.2g | %.2f | %s | %s |\n", pile ? "pile" : "pair", kn[a], x,
               b > 0    ? "BLOWN"
               : b == 0 ? "stable"
                        : "error",
               why);
        if (b > 0) {
          boundary[pile][a] = x;
          break;
        }
      }
      /* the check must refuse the boundary step for the real masses */
      eng_particles p;
      build(pile, &p);
      eng_config cfg;
      eng_config_default(&cfg);
      cfg.mat.k_n = kn[a];
      cfg.mat.k_s = 2.0 / 7.0 * kn[a];
      double tc = eng_contact_time(&cfg.mat, &p);
      double xb = isnan(boundary[pile][a]) ? 1.0 : boundary[pile][a];
      cfg.h = xb * tc;
      char err[512] = "";
      eng_status st = eng_config_check(&cfg, &p, err, sizeof err);
      int refused = st == ENG_ERR_TIMESTEP && strstr(err, "t_contact/10") != NULL;
      refused_all &= refused;
      worst = fmin(worst, xb);
      printf("\n%s, k_N = %.2g: blows up at h = %.2f t_c (t_c = %.4g s); config check %s: %s\n\n",
             pile ? "pile" : "pair", kn[a], xb, tc, refused ? "refuses it" : "ACCEPTS IT", err);
      eng_particles_free(&p);
    }
  printf("bench stability pair_3.9e9=%.2f pair_3.9e10=%.2f pile_3.9e9=%.2f pile_3.9e10=%.2f "
         "min_boundary_tc=%.2f check_limit_tc=0.10 refused_all=%s\n",
         boundary[0][0], boundary[0][1], boundary[1][0], boundary[1][1], worst,
         refused_all ? "yes" : "no");
  return refused_all ? 0 : 1;
}
