/* Settling a pile: run the sim until the motion relative to its rigid rotation has died
 * out. Shared by the RCP collapse and the spin-up. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "engine.h"
#include "pile_internal.h"

/* The rigid motion (V, w = I^-1 L about the centre of mass) of the whole set. */
static int rigid(const eng_particles *p, eng_shape *s)
{
  eng_analysis_params ap;
  eng_analysis_default(&ap);
  return eng_shape_compute(p, NULL, p->n, &ap, s, NULL, 0) == ENG_OK;
}

/* Over the particles within r_max of the centre of mass (r_max = 0: all). */
static double ke_relative(const eng_particles *p, const eng_shape *s, double r_max)
{
  const double *c = s->com, *V = s->vel, *w = s->w;
  double ke = 0.0, r2max = r_max > 0.0 ? r_max * r_max : INFINITY;
  for (size_t i = 0; i < p->n; i++) {
    double rx = p->x[i] - c[0], ry = p->y[i] - c[1], rz = p->z[i] - c[2];
    if (rx * rx + ry * ry + rz * rz > r2max) continue;
    double ux = p->vx[i] - V[0] - (w[1] * rz - w[2] * ry);
    double uy = p->vy[i] - V[1] - (w[2] * rx - w[0] * rz);
    double uz = p->vz[i] - V[2] - (w[0] * ry - w[1] * rx);
    double ox = p->wx[i] - w[0], oy = p->wy[i] - w[1], oz = p->wz[i] - w[2];
    ke += 0.5 * p->m[i] *
          (ux * ux + uy * uy + uz * uz + 0.4 * p->s[i] * p->s[i] * (ox * ox + oy * oy + oz * oz));
  }
  return ke;
}

double eng_pile_ke_corotating(const eng_particles *p)
{
  eng_shape s;
  if (p->n == 0 || !rigid(p, &s)) return 0.0;
  return ke_relative(p, &s, 0.0);
}

/* Scales the motion relative to the rigid rotation by f (a numerical settling drag). */
static void damp(eng_particles *p, const eng_shape *s, double f)
{
  const double *c = s->com, *V = s->vel, *w = s->w;
  for (size_t i = 0; i < p->n; i++) {
    double rx = p->x[i] - c[0], ry = p->y[i] - c[1], rz = p->z[i] - c[2];
    double gx = V[0] + w[1] * rz - w[2] * ry, gy = V[1] + w[2] * rx - w[0] * rz,
           gz = V[2] + w[0] * ry - w[1] * rx;
    p->vx[i] = gx + f * (p->vx[i] - gx);
    p->vy[i] = gy + f * (p->vy[i] - gy);
    p->vz[i] = gz + f * (p->vz[i] - gz);
    p->wx[i] = w[0] + f * (p->wx[i] - w[0]);
    p->wy[i] = w[1] + f * (p->wy[i] - w[1]);
    p->wz[i] = w[2] + f * (p->wz[i] - w[2]);
  }
}

typedef struct pile_poll {
  eng_pile_progress_fn cb;
  const char *stage;
  double fraction;
  void *user;
} pile_poll;

static int pile_step(const eng_sim *sim, void *user)
{
  (void)sim;
  const pile_poll *p = user;
  return p->cb(p->stage, p->fraction, p->user);
}

eng_status eng_pile_run(eng_sim *sim, long nsteps, const char *stage, double fraction,
                        eng_pile_progress_fn cb, void *user, char *err, size_t errlen)
{
  pile_poll p = {cb, stage, fraction, user};
  return eng_sim_run(sim, nsteps, cb ? pile_step : NULL, cb ? 1 : 0, &p, err, errlen);
}

eng_status eng_pile_settle(eng_sim *sim, const eng_pile_settle_opts *o, eng_pile_progress_fn cb,
                           void *user, double *t_used, double *ke_end, char *err, size_t errlen)
{
  double h = eng_sim_config(sim)->h, t_start = eng_sim_time(sim);
  double f = o->drag_time > 0.0 ? exp(-(double)o->chunk * h / o->drag_time) : 1.0;
  double ke = INFINITY;
  for (;;) {
    double t = eng_sim_time(sim) - t_start;
    eng_shape s;
    if (!rigid(eng_sim_particles(sim), &s)) {
      if (err) snprintf(err, errlen, "%s: cannot analyse the pile", o->stage);
      return ENG_ERR_NUMERICAL;
    }
    ke = ke_relative(eng_sim_particles(sim), &s, o->r_measure);
    if (t >= o->t_min && ke < o->ke_stop) break;
    if (t >= o->t_max) {
      if (o->accept_at_max) break;
      if (err)
        snprintf(err, errlen,
                 "still flowing after %.0f s of simulated time (%s): "
                 "kinetic energy in the co-rotating frame %.3g J, settled below %.3g J",
                 t, o->stage, ke, o->ke_stop);
      return ENG_ERR_PHYSICAL;
    }
    double frac = fmin(1.0, t / o->t_max);
    if (cb && cb(o->stage, frac, user)) return ENG_STOPPED;
    if (f < 1.0) damp(eng_sim_particles_mut(sim), &s, f);
    eng_status st = eng_pile_run(sim, o->chunk, o->stage, frac, cb, user, err, errlen);
    if (st != ENG_OK) return st;
  }
  if (t_used) *t_used = eng_sim_time(sim) - t_start;
  if (ke_end) *ke_end = ke;
  return ENG_OK;
}

typedef struct id_pos {
  uint64_t id;
  size_t i;
} id_pos;

static int id_pos_cmp(const void *a, const void *b)
{
  uint64_t x = ((const id_pos *)a)->id, y = ((const id_pos *)b)->id;
  return (x > y) - (x < y);
}

eng_status eng_pile_copy_by_id(const eng_particles *src, eng_particles *dst, char *err,
                               size_t errlen)
{
  size_t n = src->n;
  id_pos *ord = malloc((n ? n : 1) * sizeof *ord);
  if (!ord) {
    if (err) snprintf(err, errlen, "pile: out of memory");
    return ENG_ERR_NOMEM;
  }
  eng_status st = eng_particles_alloc(dst, n, err, errlen);
  if (st != ENG_OK) {
    free(ord);
    return st;
  }
  for (size_t i = 0; i < n; i++) {
    ord[i].id = src->id[i];
    ord[i].i = i;
  }
  qsort(ord, n, sizeof *ord, id_pos_cmp);
  const double *from[] = {src->x,  src->y,  src->z,  src->vx, src->vy, src->vz,
                          src->wx, src->wy, src->wz, src->fx, src->fy, src->fz,
                          src->tx, src->ty, src->tz, src->m,  src->s};
  double *to[] = {dst->x,  dst->y,  dst->z,  dst->vx, dst->vy, dst->vz, dst->wx, dst->wy, dst->wz,
                  dst->fx, dst->fy, dst->fz, dst->tx, dst->ty, dst->tz, dst->m,  dst->s};
  for (size_t k = 0; k < sizeof to / sizeof to[0]; k++) {
    for (size_t j = 0; j < n; j++) to[k][j] = from[k][ord[j].i];
  }
  for (size_t j = 0; j < n; j++) {
    dst->id[j] = src->id[ord[j].i];
    dst->fixed[j] = src->fixed[ord[j].i];
  }
  free(ord);
  return ENG_OK;
}
