/* Spin-up (docs/design.md section 3.5): the packed pile is set in rigid rotation with period P0
 * about the spin axis through its centre of mass, the material is switched on, and it
 * settles under self-gravity until the kinetic energy in the co-rotating frame falls below
 * settle_frac G M^2/R. Step h = t_c/30 (the integrator's default), gravity by the tree
 * every grav_every steps, a drag (settle_drag) on the motion relative to the rigid
 * rotation only. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "engine.h"
#include "pile_internal.h"

/* v = R v for a rotation by angle (cos c, sin s) about the unit axis k (Rodrigues). */
static void rotate(double *x, double *y, double *z, const double k[3], double c, double s)
{
  double v[3] = {*x, *y, *z}, kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
  double kx[3] = {k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2], k[0] * v[1] - k[1] * v[0]};
  *x = v[0] * c + kx[0] * s + k[0] * kv * (1 - c);
  *y = v[1] * c + kx[1] * s + k[1] * kv * (1 - c);
  *z = v[2] * c + kx[2] * s + k[2] * kv * (1 - c);
}

/* spin_principal: turns the pile about its centre of mass so that its axis of largest
 * moment (of the sign nearer to the spin axis) lies along the spin axis. A rigid rotation
 * about it then has L = I w parallel to w: no free precession (a sphere's every axis is
 * principal, so this is ZM20's "spherical progenitor with a prograde rotation" for a pile
 * whose inertia is not quite a sphere's). */
static eng_status turn_principal(const eng_pile_params *pp, eng_particles *p, char *err,
                                 size_t errlen)
{
  eng_analysis_params ap;
  eng_analysis_default(&ap);
  eng_shape sh;
  eng_status st = eng_shape_compute(p, NULL, p->n, &ap, &sh, err, errlen);
  if (st != ENG_OK) return st;
  double n = sqrt(pp->spin_axis[0] * pp->spin_axis[0] + pp->spin_axis[1] * pp->spin_axis[1] +
                  pp->spin_axis[2] * pp->spin_axis[2]);
  double a[3] = {pp->spin_axis[0] / n, pp->spin_axis[1] / n, pp->spin_axis[2] / n};
  const double *e = sh.axis[2];
  double c = e[0] * a[0] + e[1] * a[1] + e[2] * a[2], sg = c < 0 ? -1 : 1;
  /* k = (sg e) x a: the turn from sg e to a, by the angle whose cosine is |c| */
  double k[3] = {sg * (e[1] * a[2] - e[2] * a[1]), sg * (e[2] * a[0] - e[0] * a[2]),
                 sg * (e[0] * a[1] - e[1] * a[0])};
  double s = sqrt(k[0] * k[0] + k[1] * k[1] + k[2] * k[2]);
  if (!(s > 0)) return ENG_OK; /* already along it */
  for (int i = 0; i < 3; i++) k[i] /= s;
  c = fabs(c);
  for (size_t i = 0; i < p->n; i++) {
    rotate(&p->x[i], &p->y[i], &p->z[i], k, c, s);
    rotate(&p->vx[i], &p->vy[i], &p->vz[i], k, c, s);
    rotate(&p->wx[i], &p->wy[i], &p->wz[i], k, c, s);
  }
  return ENG_OK;
}

static void set_rotation(const eng_pile_params *pp, eng_particles *p)
{
  eng_pile_recentre(p);
  double a = sqrt(pp->spin_axis[0] * pp->spin_axis[0] + pp->spin_axis[1] * pp->spin_axis[1] +
                  pp->spin_axis[2] * pp->spin_axis[2]);
  double W = pp->period > 0.0 ? 2.0 * M_PI / pp->period : 0.0;
  double w[3] = {W * pp->spin_axis[0] / a, W * pp->spin_axis[1] / a, W * pp->spin_axis[2] / a};
  for (size_t i = 0; i < p->n; i++) {
    p->vx[i] = w[1] * p->z[i] - w[2] * p->y[i];
    p->vy[i] = w[2] * p->x[i] - w[0] * p->z[i];
    p->vz[i] = w[0] * p->y[i] - w[1] * p->x[i];
    p->wx[i] = w[0];
    p->wy[i] = w[1];
    p->wz[i] = w[2];
  }
}

eng_status eng_pile_spinup(const eng_pile_params *pp, eng_particles *p, eng_pile_report *rep,
                           eng_pile_progress_fn cb, void *user, char *err, size_t errlen)
{
  eng_status st = eng_pile_check(pp, err, errlen);
  if (st != ENG_OK) return st;
  eng_pile_recentre(p);
  if (pp->spin_principal && (st = turn_principal(pp, p, err, errlen)) != ENG_OK) return st;
  set_rotation(pp, p);
  eng_config cfg;
  eng_config_default(&cfg);
  cfg.mat = pp->mat;
  cfg.h = eng_sim_default_h(&cfg.mat, p);
  cfg.gravity = ENG_GRAVITY_TREE;
  cfg.theta = pp->theta;
  cfg.grav_every = pp->grav_every;
  eng_sim *sim;
  st = eng_sim_new(&sim, &cfg, p, err, errlen);
  if (st != ENG_OK) return st;
  double mass = 0.0;
  for (size_t i = 0; i < p->n; i++) mass += p->m[i];
  double escale = ENG_G * mass * mass / pp->body_radius;
  eng_pile_settle_opts o = {"spin-up",
                            pp->settle_min,
                            pp->settle_max,
                            pp->settle_frac * escale,
                            pp->settle_drag,
                            10L * pp->grav_every,
                            0.0,
                            0};
  double t = 0.0, ke = 0.0;
  st = eng_pile_settle(sim, &o, cb, user, &t, &ke, err, errlen);
  if (st == ENG_ERR_PHYSICAL && err) { /* a spin the body cannot hold: say so */
    char why[512];
    snprintf(why, sizeof why, "%s", err);
    snprintf(err, errlen, "the body does not hold P0 = %.4g h: %s", pp->period / 3600, why);
  }
  if (st == ENG_OK) {
    eng_particles q;
    st = eng_pile_copy_by_id(eng_sim_particles(sim), &q, err, errlen);
    if (st == ENG_OK) {
      eng_particles_free(p);
      *p = q;
      eng_pile_recentre(p);
      long steps = rep->steps;
      double tc = rep->collapse_time;
      eng_pile_report_basic(pp, p, rep);
      rep->steps = steps + eng_sim_step_count(sim);
      rep->collapse_time = tc;
      rep->settle_time = t;
      rep->ke_rel = ke / escale;
      eng_analysis_params ap;
      eng_analysis_default(&ap);
      st = eng_shape_compute(p, NULL, p->n, &ap, &rep->shape, err, errlen);
    }
  }
  eng_sim_free(sim);
  return st;
}

eng_status eng_pile_build(const eng_pile_params *pp, eng_particles *out, eng_pile_report *rep,
                          eng_pile_progress_fn cb, void *user, char *err, size_t errlen)
{
  memset(rep, 0, sizeof *rep);
  eng_status st = pp->packing == ENG_PACK_HCP ? eng_pack_hcp(pp, out, err, errlen)
                                              : eng_pack_rcp(pp, out, rep, cb, user, err, errlen);
  if (st != ENG_OK) return st;
  st = eng_pile_spinup(pp, out, rep, cb, user, err, errlen);
  if (st != ENG_OK) eng_particles_free(out);
  return st;
}
