/* Self-gravity: parameter checks, the public pair kernel and the one-shot tree call. */
#include <math.h>
#include <stdio.h>
#include "engine.h"
#include "gravity_kernel.h"

eng_status eng_gravity_check(const eng_config *cfg, char *err, size_t errlen)
{
  if (cfg->gravity != ENG_GRAVITY_OFF && cfg->gravity != ENG_GRAVITY_TREE &&
      cfg->gravity != ENG_GRAVITY_DIRECT) {
    if (err)
      snprintf(err, errlen, "cfg.gravity: must be OFF, TREE or DIRECT, got %d", (int)cfg->gravity);
    return ENG_ERR_CONFIG;
  }
  if (cfg->gravity == ENG_GRAVITY_OFF) return ENG_OK;
  if (!(isfinite(cfg->G) && cfg->G > 0.0)) {
    if (err) snprintf(err, errlen, "cfg.G: must be > 0 and finite, got %g", cfg->G);
    return ENG_ERR_CONFIG;
  }
  if (cfg->gravity == ENG_GRAVITY_TREE &&
      (!isfinite(cfg->theta) || cfg->theta <= 0.0 || cfg->theta > 1.5)) {
    if (err)
      snprintf(err, errlen,
               "cfg.theta: the tree opening angle must be in (0, 1.5], "
               "got %g",
               cfg->theta);
    return ENG_ERR_CONFIG;
  }
  return ENG_OK;
}

void eng_gravity_kernel(double r2, double hs, double *fac, double *pot)
{
  eng_grav_pair(r2, hs, fac, pot);
}

eng_status eng_gravity_tree(const eng_particles *p, double G, double theta, double *ax, double *ay,
                            double *az, double *pot, char *err, size_t errlen)
{
  eng_tree *t;
  eng_status st = eng_tree_new(&t, err, errlen);
  if (st != ENG_OK) return st;
  st = eng_tree_build(t, p, err, errlen);
  if (st == ENG_OK) st = eng_tree_accel(t, p, G, theta, ax, ay, az, pot, err, errlen);
  eng_tree_free(t);
  return st;
}

eng_status eng_gravity_check_particles(const eng_particles *p, char *err, size_t errlen)
{
  for (size_t i = 0; i < p->n; i++) {
    const char *f = NULL;
    double v = 0.0;
    if (!isfinite(p->x[i])) {
      f = "x";
      v = p->x[i];
    } else if (!isfinite(p->y[i])) {
      f = "y";
      v = p->y[i];
    } else if (!isfinite(p->z[i])) {
      f = "z";
      v = p->z[i];
    } else if (!(isfinite(p->m[i]) && p->m[i] >= 0.0)) {
      f = "m (must be >= 0)";
      v = p->m[i];
    } else if (!(isfinite(p->s[i]) && p->s[i] > 0.0)) {
      f = "s (must be > 0)";
      v = p->s[i];
    }
    if (f) {
      if (err) snprintf(err, errlen, "gravity: particle %zu: %s = %g", i, f, v);
      return ENG_ERR_NUMERICAL;
    }
  }
  return ENG_OK;
}
