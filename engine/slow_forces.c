/* The slow force of the r-RESPA split (docs/design.md section 3.3): self-gravity (tree or
 * direct) plus the planet's tide (eng_kepler.h), evaluated by the integrator every K
 * steps.
 *
 * Rebuild or refit. A refit keeps the tree's topology and particle order and
 * recomputes positions, boxes and moments, so its moments are exact and the opening
 * rule still holds (same accuracy); only the cells spread out as particles drift, and
 * the walk's work grows. The policy is the classic amortisation: after each walk on a
 * refitted tree add its excess work over the walk right after the last build,
 * (W_k - W_0)/W_0, in units of one walk; once the sum passes ENG_SLOW_REBUILD_COST
 * (what a rebuild costs beyond a refit, in walks: measured by tools/bench.sh gravity)
 * the next call rebuilds. The work counts are exact functions of the particle states
 * since the last build, never of timings, so runs restored at a sync point (which
 * calls eng_slow_invalidate: rebuild) repeat bit for bit. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "engine.h"

/* (build - refit) / walk, measured by tools/bench.sh gravity at N = 1e4 and 1e5 on
 * this machine (Zen, AVX-512): (0.34 - 0.15)/6.9 ms and (4.6 - 1.8)/105 ms, ~0.03 */
#define ENG_SLOW_REBUILD_COST 0.03

struct eng_slow {
  eng_gravity_kind kind;
  double G, theta;
  int tide;
  eng_orbit orbit;
  eng_tree *tree;
  int need_build;
  double work0;  /* walk work right after the last build */
  double excess; /* accumulated excess work since, in walks */
  double pot;    /* W of the last call, J */
  long evals, builds, refits;
};

eng_status eng_slow_new(eng_slow **out, const eng_config *cfg, size_t n, char *err, size_t errlen)
{
  (void)n;
  *out = NULL;
  eng_status st = eng_gravity_check(cfg, err, errlen);
  if (st == ENG_OK && cfg->tide) st = eng_orbit_check(&cfg->orbit, err, errlen);
  if (st != ENG_OK) return st;
  eng_slow *s = calloc(1, sizeof *s);
  if (!s) {
    if (err) snprintf(err, errlen, "slow forces: out of memory");
    return ENG_ERR_NOMEM;
  }
  s->kind = cfg->gravity;
  s->G = cfg->G;
  s->theta = cfg->theta;
  s->tide = cfg->tide;
  s->orbit = cfg->orbit;
  s->need_build = 1;
  if (s->kind == ENG_GRAVITY_TREE) {
    st = eng_tree_new(&s->tree, err, errlen);
    if (st != ENG_OK) {
      free(s);
      return st;
    }
  }
  *out = s;
  return ENG_OK;
}

void eng_slow_free(eng_slow *s)
{
  if (!s) return;
  eng_tree_free(s->tree);
  free(s);
}

static eng_status tree_accel(eng_slow *s, const eng_particles *p, double *ax, double *ay,
                             double *az, char *err, size_t errlen)
{
  eng_tree_stats ts;
  eng_tree_get_stats(s->tree, &ts);
  int build = s->need_build || ts.n != p->n;
  eng_status st =
      build ? eng_tree_build(s->tree, p, err, errlen) : eng_tree_refit(s->tree, p, err, errlen);
  if (st != ENG_OK) return st;
  st = eng_tree_accel(s->tree, p, s->G, s->theta, ax, ay, az, &s->pot, err, errlen);
  if (st != ENG_OK) return st;
  double w = eng_tree_work(s->tree);
  if (build) {
    s->builds++;
    s->work0 = w;
    s->excess = 0.0;
    s->need_build = 0;
  } else {
    s->refits++;
    if (w > s->work0 && s->work0 > 0.0) s->excess += (w - s->work0) / s->work0;
    if (s->excess > ENG_SLOW_REBUILD_COST) s->need_build = 1;
  }
  return ENG_OK;
}

eng_status eng_slow_accel(eng_slow *s, const eng_particles *p, double t, double *ax, double *ay,
                          double *az, char *err, size_t errlen)
{
  eng_status st = ENG_OK;
  s->evals++;
  s->pot = 0.0;
  if (p->n == 0) return ENG_OK;
  switch (s->kind) {
  case ENG_GRAVITY_TREE: st = tree_accel(s, p, ax, ay, az, err, errlen); break;
  case ENG_GRAVITY_DIRECT:
    st = eng_gravity_direct(p, s->G, ax, ay, az, &s->pot, err, errlen);
    break;
  case ENG_GRAVITY_OFF:
    memset(ax, 0, p->n * sizeof *ax);
    memset(ay, 0, p->n * sizeof *ay);
    memset(az, 0, p->n * sizeof *az);
    break;
  }
  if (st != ENG_OK) return st;
  if (s->tide) eng_tide_accel(&s->orbit, t, p, ax, ay, az);
  return ENG_OK;
}

void eng_slow_invalidate(eng_slow *s) { s->need_build = 1; }

double eng_slow_potential(const eng_slow *s) { return s->pot; }

void eng_slow_get_stats(const eng_slow *s, eng_slow_stats *st)
{
  memset(st, 0, sizeof *st);
  st->evals = s->evals;
  st->builds = s->builds;
  st->refits = s->refits;
  if (s->tree) eng_tree_get_stats(s->tree, &st->tree);
}
