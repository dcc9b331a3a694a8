/* Settled end of run (docs/design.md section 3.7): a sliding-window test on the LR's mass,
 * elongation and spin plus the decay of its internal kinetic energy. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "engine.h"

void eng_settle_default(eng_settle_params *par)
{
  /* tolerances a tenth of the accuracy benchmark's 0.02, so that what still changes
   * after the stop stays well inside it */
  par->tol_m = 0.002;
  par->tol_eps = 0.002;
  par->tol_p = 0.002;
  par->window = 7200;
  par->ke_frac = 0.1;
  par->ke_floor = 0;
  par->t_min = 0;
  par->t_max = INFINITY;
}

static eng_status bad(char *err, size_t errlen, const char *field, const char *want, double got)
{
  if (err) snprintf(err, errlen, "%s: must be %s, got %g", field, want, got);
  return ENG_ERR_CONFIG;
}

eng_status eng_settle_init(eng_settle *s, const eng_settle_params *par, char *err, size_t errlen)
{
  const double tol[3] = {par->tol_m, par->tol_eps, par->tol_p};
  static const char *tname[3] = {"settle.tol_m", "settle.tol_eps", "settle.tol_p"};
  for (int k = 0; k < 3; k++)
    if (!(isfinite(tol[k]) && tol[k] > 0))
      return bad(err, errlen, tname[k], "finite and > 0", tol[k]);
  if (!(isfinite(par->window) && par->window > 0))
    return bad(err, errlen, "settle.window", "finite and > 0 s", par->window);
  if (!(isfinite(par->ke_frac) && par->ke_frac > 0 && par->ke_frac <= 1))
    return bad(err, errlen, "settle.ke_frac", "in (0, 1]", par->ke_frac);
  if (!(isfinite(par->ke_floor) && par->ke_floor >= 0))
    return bad(err, errlen, "settle.ke_floor", "finite and >= 0 J", par->ke_floor);
  if (!isfinite(par->t_min)) return bad(err, errlen, "settle.t_min", "finite", par->t_min);
  if (isnan(par->t_max) || par->t_max < par->t_min)
    return bad(err, errlen, "settle.t_max", ">= settle.t_min", par->t_max);
  memset(s, 0, sizeof *s);
  s->par = *par;
  return ENG_OK;
}

static const eng_settle_sample *nth(const eng_settle *s, size_t k) /* k = 0: oldest */
{
  return &s->buf[(s->head + ENG_SETTLE_CAP - s->count + k) % ENG_SETTLE_CAP];
}

/* The window test on the kept samples; x is the newest (already stored); the spin is
 * tested only when use_p. */
static int window_test(const eng_settle *s, const eng_settle_sample *x, int use_p)
{
  const eng_settle_params *P = &s->par;
  if (x->t < P->t_min || s->count < 2) return 0;
  double t_from = x->t - P->window;
  if (nth(s, 0)->t > t_from) return 0; /* the samples do not reach back a whole window */
  /* the window starts at the newest sample at or before t - window */
  size_t first = 0;
  while (first + 1 < s->count && nth(s, first + 1)->t <= t_from) first++;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t k = first; k < s->count; k++) {
    const eng_settle_sample *y = nth(s, k);
    const double v[3] = {y->m, y->eps, y->p};
    for (int a = 0; a < 3; a++) {
      lo[a] = fmin(lo[a], v[a]);
      hi[a] = fmax(hi[a], v[a]);
    }
  }
  if (hi[0] - lo[0] > P->tol_m || hi[1] - lo[1] > P->tol_eps || (use_p && hi[2] - lo[2] > P->tol_p))
    return 0;
  return x->ke <= P->ke_frac * s->ke_peak || x->ke <= P->ke_floor;
}

eng_status eng_settle_feed(eng_settle *s, const eng_settle_sample *x, eng_settle_verdict *verdict,
                           char *err, size_t errlen)
{
  *verdict = ENG_SETTLE_RUNNING;
  const double v[5] = {x->t, x->m, x->eps, x->p, x->ke};
  static const char *vname[5] = {"settle sample t", "settle sample m", "settle sample eps",
                                 "settle sample p", "settle sample ke"};
  for (int a = 0; a < 5; a++)
    if (!isfinite(v[a])) return bad(err, errlen, vname[a], "finite", v[a]);
  if (x->ke < 0) return bad(err, errlen, "settle sample ke", ">= 0 J", x->ke);
  if (s->count > 0) {
    double tl = nth(s, s->count - 1)->t;
    if (!(x->t > tl)) {
      if (err)
        snprintf(err, errlen, "settle sample t: must increase, got %.9g after %.9g", x->t, tl);
      return ENG_ERR_CONFIG;
    }
  }
  s->buf[s->head] = *x;
  s->head = (s->head + 1) % ENG_SETTLE_CAP;
  if (s->count < ENG_SETTLE_CAP) s->count++;
  s->ke_peak = fmax(s->ke_peak, x->ke);
  s->fed++;
  if (window_test(s, x, 1))
    *verdict = ENG_SETTLE_SETTLED;
  else if (x->t >= s->par.t_max)
    *verdict = ENG_SETTLE_TIMEOUT;
  return ENG_OK;
}

int eng_settle_quiet(const eng_settle *s)
{
  return s->count > 0 && window_test(s, nth(s, s->count - 1), 0);
}

double eng_settle_internal_ke(const eng_particles *p, const size_t *idx, size_t n,
                              const eng_shape *sh)
{
  /* Koenig: total KE = bulk translation + rotation w.L/2 (L = I w exactly for the shape's
   * w = I^-1 L) + the rest, which is what has to decay */
  double ke = 0;
  for (size_t k = 0; k < n; k++) {
    size_t i = idx ? idx[k] : k;
    double u[3] = {p->vx[i] - sh->vel[0], p->vy[i] - sh->vel[1], p->vz[i] - sh->vel[2]};
    double w2 = p->wx[i] * p->wx[i] + p->wy[i] * p->wy[i] + p->wz[i] * p->wz[i];
    ke += 0.5 * p->m[i] * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]) +
          0.2 * p->m[i] * p->s[i] * p->s[i] * w2;
  }
  ke -= 0.5 * (sh->w[0] * sh->L[0] + sh->w[1] * sh->L[1] + sh->w[2] * sh->L[2]);
  return ke > 0 ? ke : 0;
}
