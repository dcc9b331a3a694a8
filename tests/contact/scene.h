/* A small dense scene shared by the determinism, restore and skin tests: spheres dropped
 * in a loose lattice onto a floor of fixed spheres under g, with the full material, so
 * that contacts start, slide, roll and end, and particles get re-sorted. */
#ifndef RUBBLE_TC_SCENE_H
#define RUBBLE_TC_SCENE_H
#include "tc.h"

static void scene_pile(eng_particles *p, eng_config *cfg, int nx, int nz, double skin)
{
  size_t nfloor = (size_t)(4 * nx) * (size_t)(4 * nx), nfree = (size_t)(nx * nx * nz);
  tc_alloc(p, nfloor + nfree);
  eng_config_default(cfg);
  cfg->mat.k_n = 1e5;
  cfg->mat.k_s = 2.0 / 7.0 * 1e5;
  cfg->mat.mu_s = 0.6;
  cfg->mat.beta = 0.5;
  cfg->g[2] = -9.81;
  cfg->skin = skin;
  cfg->sort_every = 50;
  tc_rng_state = 42;
  size_t k = 0;
  for (int i = 0; i < 4 * nx; i++)
    for (int j = 0; j < 4 * nx; j++, k++) {
      p->x[k] = 0.5 * (i - 2 * nx);
      p->y[k] = 0.5 * (j - 2 * nx);
      p->z[k] = 0;
      p->s[k] = 0.3;
      p->m[k] = 1;
      p->fixed[k] = 1;
    }
  for (int i = 0; i < nx; i++)
    for (int j = 0; j < nx; j++)
      for (int l = 0; l < nz; l++, k++) {
        p->s[k] = 0.2 + 0.05 * tc_uniform();
        p->m[k] = p->s[k] * p->s[k] * p->s[k] / 0.008;
        p->x[k] = 0.45 * (i - nx / 2) + 0.02 * tc_uniform();
        p->y[k] = 0.45 * (j - nx / 2) + 0.02 * tc_uniform();
        p->z[k] = 0.52 + 0.46 * l;
        p->vz[k] = -3;
        p->vx[k] = 0.5 * (tc_uniform() - 0.5);
        p->vy[k] = 0.5 * (tc_uniform() - 0.5);
        p->wz[k] = tc_uniform() - 0.5;
      }
  cfg->h = eng_sim_default_h(&cfg->mat, p);
}

/* bitwise equality of every state array, in id order independent of the sims' orders */
static int scene_same(const eng_particles *a, const eng_particles *b)
{
  if (a->n != b->n) return 0;
  for (size_t i = 0; i < a->n; i++) {
    if (a->id[i] != b->id[i]) return 0;
    const double va[] = {a->x[i],  a->y[i],  a->z[i],  a->vx[i], a->vy[i],
                         a->vz[i], a->wx[i], a->wy[i], a->wz[i]};
    const double vb[] = {b->x[i],  b->y[i],  b->z[i],  b->vx[i], b->vy[i],
                         b->vz[i], b->wx[i], b->wy[i], b->wz[i]};
    if (memcmp(va, vb, sizeof va) != 0) return 0;
  }
  return 1;
}
#endif
