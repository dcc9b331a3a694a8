/* Departure as free rigid bodies (docs/design.md section 3.7; the estimates are in eng_skip.h):
 * when the largest remnant has gone quiet far from the planet and every other clump is
 * leaving it, each clump is carried to the end of the run as a torque-free rigid body. */
#define _GNU_SOURCE /* M_PI */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "engine.h"

void eng_clump_state(const eng_particles *p, const eng_clumps *cl, size_t c, eng_clump_body *b)
{
  memset(b, 0, sizeof *b);
  for (size_t k = cl->start[c]; k < cl->start[c + 1]; k++) {
    size_t i = cl->member[k];
    double m = p->m[i];
    b->mass += m;
    b->com[0] += m * p->x[i];
    b->com[1] += m * p->y[i];
    b->com[2] += m * p->z[i];
    b->vel[0] += m * p->vx[i];
    b->vel[1] += m * p->vy[i];
    b->vel[2] += m * p->vz[i];
  }
  if (!(b->mass > 0)) return;
  for (int a = 0; a < 3; a++) {
    b->com[a] /= b->mass;
    b->vel[a] /= b->mass;
  }
  for (size_t k = cl->start[c]; k < cl->start[c + 1]; k++) {
    size_t i = cl->member[k];
    double dx = p->x[i] - b->com[0], dy = p->y[i] - b->com[1], dz = p->z[i] - b->com[2];
    b->radius = fmax(b->radius, sqrt(dx * dx + dy * dy + dz * dz) + p->s[i]);
  }
}

/* Centre-of-mass position and velocity of b relative to the LR. */
static void rel_state(const eng_clump_body *lr, const eng_clump_body *b, double r[3], double v[3])
{
  for (int a = 0; a < 3; a++) {
    r[a] = b->com[a] - lr->com[a];
    v[a] = b->vel[a] - lr->vel[a];
  }
}

/* The two-body conic of a clump about the LR from their relative state r, v at time t
 * (mu = G (M_lr + M_c)): elements in o, the orbit plane's axes P (to periapse), Q, W (along
 * r x v). 0 when the orbit is degenerate (radial, or not finite). */
static int rel_orbit(const double r[3], const double v[3], double mu, double t, eng_orbit *o,
                     double P[3], double Q[3], double W[3])
{
  double h[3] = {r[1] * v[2] - r[2] * v[1], r[2] * v[0] - r[0] * v[2], r[0] * v[1] - r[1] * v[0]};
  double hn = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
  double d = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  double vn = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(hn > 1e-9 * d * vn) || !isfinite(hn) || !(mu > 0)) return 0;
  double ev[3];
  for (int a = 0; a < 3; a++) W[a] = h[a] / hn;
  ev[0] = (v[1] * h[2] - v[2] * h[1]) / mu - r[0] / d;
  ev[1] = (v[2] * h[0] - v[0] * h[2]) / mu - r[1] / d;
  ev[2] = (v[0] * h[1] - v[1] * h[0]) / mu - r[2] / d;
  double e = sqrt(ev[0] * ev[0] + ev[1] * ev[1] + ev[2] * ev[2]);
  for (int a = 0; a < 3; a++) P[a] = e > 1e-12 ? ev[a] / e : r[a] / d;
  Q[0] = W[1] * P[2] - W[2] * P[1];
  Q[1] = W[2] * P[0] - W[0] * P[2];
  Q[2] = W[0] * P[1] - W[1] * P[0];
  o->gm = mu;
  o->e = e;
  o->q = hn * hn / (mu * (1 + e));
  /* time to periapse from the current distance (clamped onto the conic against rounding) */
  double r0 = fmax(d, o->q), dt;
  if (e < 1) r0 = fmin(r0, o->q * (1 + e) / (1 - e));
  if (eng_orbit_time_to_peri(o, r0, &dt, NULL, 0) != ENG_OK) return 0;
  double rv = r[0] * v[0] + r[1] * v[1] + r[2] * v[2];
  o->t_peri = rv >= 0 ? t - dt : t + dt;
  return 1;
}

/* The first time after t at which the conic o comes within distance rc of the LR
 * (INFINITY: never). */
static double time_within(const eng_orbit *o, double t, double rc)
{
  if (!(o->q < rc)) return INFINITY;
  double tp = o->t_peri, dt = 0;
  if (tp < t) { /* periapse passed: an ellipse comes round again, an open conic never */
    if (o->e >= 1) return INFINITY;
    double a = o->q / (1 - o->e), T = 2 * M_PI * sqrt(a * a * a / o->gm);
    tp += T * ceil((t - tp) / T);
  }
  double r0 = rc;
  if (o->e < 1) r0 = fmin(r0, o->q * (1 + o->e) / (1 - o->e));
  if (eng_orbit_time_to_peri(o, r0, &dt, NULL, 0) != ENG_OK) return t;
  return fmax(t, tp - dt);
}

int eng_depart_clear(const eng_particles *p, const eng_clumps *cl, double G, double t, double t_end,
                     size_t *blocker)
{
  if (blocker) *blocker = 0;
  if (cl->nclumps < 1) return 0;
  eng_clump_body lr, b;
  eng_clump_state(p, cl, 0, &lr);
  for (size_t c = 1; c < cl->nclumps; c++) {
    eng_clump_state(p, cl, c, &b);
    double r[3], v[3], P[3], Q[3], W[3];
    rel_state(&lr, &b, r, v);
    eng_orbit o;
    /* within the friends-of-friends link of the LR counts as reaching it */
    double rc = ENG_FOF_LINK * (lr.radius + b.radius);
    int ok = rel_orbit(r, v, G * (lr.mass + b.mass), t, &o, P, Q, W);
    if (!ok || time_within(&o, t, rc) <= t_end) {
      if (blocker) *blocker = c;
      return 0;
    }
  }
  return 1;
}

static void turn(const double r[3][3], double v[3])
{
  double o[3];
  for (int a = 0; a < 3; a++) o[a] = r[a][0] * v[0] + r[a][1] * v[1] + r[a][2] * v[2];
  memcpy(v, o, sizeof o);
}

/* The displacement dx and velocity change dv of clump c's centre of mass over [t, t + dt]:
 * the LR (its state lr at t, taken before any clump moved) drifts; another clump follows
 * its two-body conic about the LR (drifting with it), or drifts too when that conic is
 * degenerate. */
static void com_motion(const eng_particles *q, const eng_clumps *cl, size_t c,
                       const eng_clump_body *lr, double G, double t, double dt, double dx[3],
                       double dv[3])
{
  eng_clump_body b;
  eng_clump_state(q, cl, c, &b);
  double r[3], v[3], P[3], Q[3], W[3];
  rel_state(lr, &b, r, v);
  for (int a = 0; a < 3; a++) {
    dx[a] = b.vel[a] * dt;
    dv[a] = 0;
  }
  eng_orbit o;
  if (c == 0 || !rel_orbit(r, v, G * (lr->mass + b.mass), t, &o, P, Q, W)) return;
  double pos[3], vel[3];
  eng_orbit_state(&o, t + dt, pos, vel);
  for (int a = 0; a < 3; a++) {
    double r1 = pos[0] * P[a] + pos[1] * Q[a] + pos[2] * W[a];
    double v1 = vel[0] * P[a] + vel[1] * Q[a] + vel[2] * W[a];
    dx[a] = lr->vel[a] * dt + r1 - r[a];
    dv[a] = v1 - v[a];
  }
}

/* Carries clump c of q (state of time t) to t + dt as a rigid body in place; its rotation
 * goes to rot. A single particle only moves (a sphere's spin needs no orientation). */
static eng_status carry(eng_particles *q, const eng_clumps *cl, size_t c, const eng_clump_body *lr,
                        double G, double t, double dt, eng_poll_fn poll, void *user,
                        double rot[3][3], char *err, size_t errlen)
{
  size_t n = cl->start[c + 1] - cl->start[c];
  const size_t *mem = cl->member + cl->start[c];
  memset(rot, 0, 9 * sizeof(double));
  rot[0][0] = rot[1][1] = rot[2][2] = 1;
  double dx[3], dv[3], drift[3] = {0, 0, 0};
  com_motion(q, cl, c, lr, G, t, dt, dx, dv);
  size_t nf = 0;
  for (size_t k = 0; k < n; k++) nf += !q->fixed[mem[k]];
  if (nf == 0) return ENG_OK; /* a wall moves not */
  if (n > 1) {
    eng_rigid rb;
    eng_status st = eng_rigid_init(&rb, q, mem, n, err, errlen);
    if (st) return st;
    rb.poll = poll;
    rb.poll_user = user;
    eng_rigid_advance(&rb, dt);
    if ((st = eng_rigid_status(&rb, "departure skip", dt, err, errlen)) != ENG_OK) return st;
    eng_rigid_apply(&rb, q, q, mem, n);
    eng_rigid_matrix(&rb, rot);
    /* eng_rigid_apply drifted the centre of mass by v_c dt: the conic's motion instead */
    for (int a = 0; a < 3; a++) drift[a] = rb.vcom[a] * dt;
  }
  for (size_t k = 0; k < n; k++) {
    size_t i = mem[k];
    if (q->fixed[i]) continue;
    q->x[i] += dx[0] - drift[0];
    q->y[i] += dx[1] - drift[1];
    q->z[i] += dx[2] - drift[2];
    q->vx[i] += dv[0];
    q->vy[i] += dv[1];
    q->vz[i] += dv[2];
  }
  return ENG_OK;
}

/* The contact records of pairs inside one clump turned by its rotation; any other record
 * (there is none: touching spheres are friends) is dropped. Returns the records kept. */
static size_t turn_records(const eng_particles *q, const eng_clumps *cl, const double (*rot)[3][3],
                           eng_contact_rec *recs, size_t nrec, const eng_id_index *tab)
{
  size_t kept = 0;
  for (size_t k = 0; k < nrec; k++) {
    long a = eng_id_lookup(tab, q->n, recs[k].id_a), b = eng_id_lookup(tab, q->n, recs[k].id_b);
    if (a < 0 || b < 0 || cl->label[a] != cl->label[b]) continue;
    eng_contact_rec r = recs[k];
    const double(*R)[3] = rot[cl->label[a]];
    turn(R, r.s);
    turn(R, r.theta_r);
    turn(R, r.n_old);
    recs[kept++] = r;
  }
  return kept;
}

static eng_status nomem(char *err, size_t errlen, const char *what)
{
  if (err) snprintf(err, errlen, "departure skip: out of memory for %s", what);
  return ENG_ERR_NOMEM;
}

eng_status eng_depart_skip(eng_sim *sim, double t_end, long *skipped, char *err, size_t errlen)
{
  return eng_depart_skip_poll(sim, t_end, NULL, NULL, skipped, err, errlen);
}

eng_status eng_depart_skip_poll(eng_sim *sim, double t_end, eng_poll_fn poll, void *user,
                                long *skipped, char *err, size_t errlen)
{
  *skipped = 0;
  if (!eng_sim_at_sync(sim)) {
    if (err)
      snprintf(err, errlen, "departure skip: the sim is not at a sync point (step %ld)",
               eng_sim_step_count(sim));
    return ENG_ERR_STATE;
  }
  double t = eng_sim_time(sim);
  long k = eng_sim_sync_steps_until(sim, t_end);
  if (k == 0) return ENG_OK;
  double dt = (double)k * eng_sim_config(sim)->h;
  eng_particles q;
  eng_status st = eng_particles_copy(eng_sim_particles(sim), &q, err, errlen);
  if (st) return st;
  eng_clumps cl;
  st = eng_clumps_find(&q, ENG_FOF_LINK, &cl, err, errlen);
  if (st) {
    eng_particles_free(&q);
    return st;
  }
  const eng_contact_rec *rc;
  size_t nrec = eng_sim_contacts(sim, &rc);
  eng_contact_rec *recs = malloc((nrec ? nrec : 1) * sizeof *recs);
  double(*rot)[3][3] = malloc(cl.nclumps * sizeof *rot);
  eng_id_index *tab = eng_id_index_build(&q);
  if (!recs || !rot || !tab) st = nomem(err, errlen, "the clumps' rigid bodies");
  eng_clump_body lr;
  eng_clump_state(&q, &cl, 0, &lr);
  for (size_t c = 0; st == ENG_OK && c < cl.nclumps; c++) {
    if (poll && poll((double)c / (double)cl.nclumps, user)) {
      if (err) snprintf(err, errlen, "departure skip: stopped on request");
      st = ENG_STOPPED;
      break;
    }
    st = carry(&q, &cl, c, &lr, eng_sim_config(sim)->G, t, dt, poll, user, rot[c], err, errlen);
  }
  if (st == ENG_OK) {
    if (nrec) memcpy(recs, rc, nrec * sizeof *recs);
    size_t kept = turn_records(&q, &cl, (const double(*)[3][3])rot, recs, nrec, tab);
    st = eng_sim_restore(sim, &q, t + dt, eng_sim_step_count(sim) + k, recs, kept, err, errlen);
    if (st == ENG_OK) *skipped = k;
  }
  free(tab);
  free(rot);
  free(recs);
  eng_clumps_free(&cl);
  eng_particles_free(&q);
  return st;
}
