/* Approach as a rigid rotator (docs/design.md section 3.7; the estimates are in eng_skip.h):
 * the switch distance and time, and the torque-free rigid motion of a settled body. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "engine.h"

/* ---- the switch ------------------------------------------------------------------ */

void eng_body_size(const eng_particles *p, double *mass, double *radius)
{
  double m = 0, c[3] = {0, 0, 0};
  for (size_t i = 0; i < p->n; i++) {
    if (p->fixed[i]) continue;
    m += p->m[i];
    c[0] += p->m[i] * p->x[i];
    c[1] += p->m[i] * p->y[i];
    c[2] += p->m[i] * p->z[i];
  }
  double r = 0;
  if (m > 0) {
    for (int a = 0; a < 3; a++) c[a] /= m;
    for (size_t i = 0; i < p->n; i++) {
      if (p->fixed[i]) continue;
      double dx = p->x[i] - c[0], dy = p->y[i] - c[1], dz = p->z[i] - c[2];
      r = fmax(r, sqrt(dx * dx + dy * dy + dz * dz) + p->s[i]);
    }
  }
  if (mass) *mass = m;
  if (radius) *radius = r;
}

double eng_approach_ratio(double m_planet, double m_body, double r_body, double d)
{
  double x = r_body / d;
  return 2.0 * (m_planet / m_body) * x * x * x;
}

double eng_approach_switch_distance(double m_planet, double m_body, double r_body, double f,
                                    double k_dlimit, double d_limit)
{
  double d = 0;
  if (f > 0) d = r_body * cbrt(2.0 * m_planet / (f * m_body));
  if (k_dlimit > 0) d = fmax(d, k_dlimit * d_limit);
  return d;
}

eng_status eng_approach_switch_time(const eng_orbit *o, double d_switch, double *t_switch,
                                    char *err, size_t errlen)
{
  if (!(isfinite(d_switch) && d_switch > o->q)) {
    if (err)
      snprintf(err, errlen, "approach switch distance: must be > periapse q = %.6g m, got %.6g m",
               o->q, d_switch);
    return ENG_ERR_CONFIG;
  }
  double dt;
  eng_status st = eng_orbit_time_to_peri(o, d_switch, &dt, err, errlen);
  if (st) return st;
  *t_switch = o->t_peri - dt;
  return ENG_OK;
}

/* ---- small linear algebra ---------------------------------------------------------- */

static void cross(const double a[3], const double b[3], double c[3])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

/* m is a row-major 3x3 matrix (&R[0][0]). */
static void matvec(const double *m, const double v[3], double out[3])
{
  for (int a = 0; a < 3; a++) out[a] = m[3 * a] * v[0] + m[3 * a + 1] * v[1] + m[3 * a + 2] * v[2];
}

static void mattvec(const double *m, const double v[3], double out[3])
{
  for (int a = 0; a < 3; a++) out[a] = m[a] * v[0] + m[3 + a] * v[1] + m[6 + a] * v[2];
}

/* Inverse by cofactors; returns the determinant (0: singular, inv untouched). */
static double inverse3(double m[3][3], double inv[3][3])
{
  double c[3][3];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      c[i][j] = m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1];
    }
  double det = m[0][0] * c[0][0] + m[0][1] * c[0][1] + m[0][2] * c[0][2];
  if (!(fabs(det) > 0) || !isfinite(det)) return 0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) inv[i][j] = c[j][i] / det;
  return det;
}

static void quat_matrix(const double q[4], double r[3][3])
{
  double w = q[0], x = q[1], y = q[2], z = q[3];
  r[0][0] = 1 - 2 * (y * y + z * z);
  r[0][1] = 2 * (x * y - w * z);
  r[0][2] = 2 * (x * z + w * y);
  r[1][0] = 2 * (x * y + w * z);
  r[1][1] = 1 - 2 * (x * x + z * z);
  r[1][2] = 2 * (y * z - w * x);
  r[2][0] = 2 * (x * z - w * y);
  r[2][1] = 2 * (y * z + w * x);
  r[2][2] = 1 - 2 * (x * x + y * y);
}

/* ---- the rigid body ---------------------------------------------------------------- */

eng_status eng_rigid_init(eng_rigid *rb, const eng_particles *p, const size_t *idx, size_t n,
                          char *err, size_t errlen)
{
  memset(rb, 0, sizeof *rb);
  rb->q[0] = 1;
  rb->max_angle = 1e-3;
  if (!idx) n = p->n;
  double m = 0, c[3] = {0, 0, 0}, v[3] = {0, 0, 0};
  for (size_t k = 0; k < n; k++) {
    size_t i = idx ? idx[k] : k;
    if (p->fixed[i]) continue;
    m += p->m[i];
    c[0] += p->m[i] * p->x[i];
    c[1] += p->m[i] * p->y[i];
    c[2] += p->m[i] * p->z[i];
    v[0] += p->m[i] * p->vx[i];
    v[1] += p->m[i] * p->vy[i];
    v[2] += p->m[i] * p->vz[i];
  }
  if (!(m > 0) || !isfinite(m)) {
    if (err)
      snprintf(err, errlen,
               "rigid body: needs free particles of finite positive mass, got total %g kg", m);
    return ENG_ERR_CONFIG;
  }
  for (int a = 0; a < 3; a++) {
    rb->com[a] = c[a] / m;
    rb->vcom[a] = v[a] / m;
  }
  rb->mass = m;
  double I[3][3] = {{0}};
  for (size_t k = 0; k < n; k++) {
    size_t i = idx ? idx[k] : k;
    if (p->fixed[i]) continue;
    double r[3] = {p->x[i] - rb->com[0], p->y[i] - rb->com[1], p->z[i] - rb->com[2]};
    double u[3] = {p->vx[i] - rb->vcom[0], p->vy[i] - rb->vcom[1], p->vz[i] - rb->vcom[2]};
    double is = 0.4 * p->m[i] * p->s[i] * p->s[i];
    double r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        I[a][b] += p->m[i] * ((a == b ? 0.4 * p->s[i] * p->s[i] + r2 : 0.0) - r[a] * r[b]);
    double l[3];
    cross(r, u, l);
    rb->L[0] += p->m[i] * l[0] + is * p->wx[i];
    rb->L[1] += p->m[i] * l[1] + is * p->wy[i];
    rb->L[2] += p->m[i] * l[2] + is * p->wz[i];
  }
  double tr = I[0][0] + I[1][1] + I[2][2];
  double det = inverse3(I, rb->inv_i0);
  /* det of a positive definite I is at most (tr/3)^3; far below that it is singular
   * to rounding */
  if (!(det > 1e-12 * tr * tr * tr / 27) || !isfinite(rb->L[0] + rb->L[1] + rb->L[2])) {
    if (err)
      snprintf(err, errlen,
               "rigid body: inertia tensor singular or state not finite (det %g, trace %g kg m^2)",
               det, tr);
    return ENG_ERR_CONFIG;
  }
  matvec(&rb->inv_i0[0][0], rb->L, rb->w0);
  memcpy(rb->w, rb->w0, sizeof rb->w);
  return ENG_OK;
}

/* w = R I0^-1 R^T L for orientation q. */
static void omega_of(const eng_rigid *rb, const double q[4], double w[3])
{
  double r[3][3], lb[3], wb[3];
  quat_matrix(q, r);
  mattvec(&r[0][0], rb->L, lb);
  matvec(&rb->inv_i0[0][0], lb, wb);
  matvec(&r[0][0], wb, w);
}

/* dq/dt = (1/2) (0, w) (x) q, w in the lab frame. */
static void qdot(const eng_rigid *rb, const double q[4], double dq[4])
{
  double w[3];
  omega_of(rb, q, w);
  dq[0] = 0.5 * (-w[0] * q[1] - w[1] * q[2] - w[2] * q[3]);
  dq[1] = 0.5 * (w[0] * q[0] + w[1] * q[3] - w[2] * q[2]);
  dq[2] = 0.5 * (w[1] * q[0] + w[2] * q[1] - w[0] * q[3]);
  dq[3] = 0.5 * (w[2] * q[0] + w[0] * q[2] - w[1] * q[1]);
}

void eng_rigid_advance(eng_rigid *rb, double dt)
{
  if (!(dt > 0)) return;
  /* |w| = |I^-1 L| <= ||I0^-1||_F |L| at every orientation */
  double nf = 0;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) nf += rb->inv_i0[a][b] * rb->inv_i0[a][b];
  double wmax = sqrt(nf) * sqrt(rb->L[0] * rb->L[0] + rb->L[1] * rb->L[1] + rb->L[2] * rb->L[2]);
  double ma = rb->max_angle > 0 ? rb->max_angle : 1e-3;
  double ns = ceil(wmax * dt / ma);
  if (!(ns <= ENG_RIGID_MAX_SUBSTEPS)) {
    rb->stopped = 2;
    return;
  }
  long n = ns < 1 ? 1 : (long)ns;
  double hs = dt / (double)n;
  double *q = rb->q;
  for (long s = 0; s < n; s++) {
    if (rb->poll && s % ENG_POLL_EVERY == 0 && s > 0 &&
        rb->poll((double)s / (double)n, rb->poll_user)) {
      rb->stopped = 1;
      return;
    }
    double k1[4], k2[4], k3[4], k4[4], y[4];
    qdot(rb, q, k1);
    for (int a = 0; a < 4; a++) y[a] = q[a] + 0.5 * hs * k1[a];
    qdot(rb, y, k2);
    for (int a = 0; a < 4; a++) y[a] = q[a] + 0.5 * hs * k2[a];
    qdot(rb, y, k3);
    for (int a = 0; a < 4; a++) y[a] = q[a] + hs * k3[a];
    qdot(rb, y, k4);
    double nq = 0;
    for (int a = 0; a < 4; a++) {
      q[a] += hs / 6.0 * (k1[a] + 2 * k2[a] + 2 * k3[a] + k4[a]);
      nq += q[a] * q[a];
    }
    nq = 1.0 / sqrt(nq);
    for (int a = 0; a < 4; a++) q[a] *= nq;
  }
  rb->t += dt;
  omega_of(rb, q, rb->w);
}

void eng_rigid_matrix(const eng_rigid *rb, double r[3][3]) { quat_matrix(rb->q, r); }

void eng_rigid_apply(const eng_rigid *rb, const eng_particles *in, eng_particles *out,
                     const size_t *idx, size_t n)
{
  double R[3][3];
  quat_matrix(rb->q, R);
  double c[3];
  for (int a = 0; a < 3; a++) c[a] = rb->com[a] + rb->vcom[a] * rb->t;
  if (!idx) n = in->n;
  for (size_t k = 0; k < n; k++) {
    size_t i = idx ? idx[k] : k;
    if (in->fixed[i]) continue;
    double r0[3] = {in->x[i] - rb->com[0], in->y[i] - rb->com[1], in->z[i] - rb->com[2]};
    double w0r[3], u0[3], r[3], u[3], wr[3];
    cross(rb->w0, r0, w0r);
    u0[0] = in->vx[i] - rb->vcom[0] - w0r[0];
    u0[1] = in->vy[i] - rb->vcom[1] - w0r[1];
    u0[2] = in->vz[i] - rb->vcom[2] - w0r[2];
    double dw0[3] = {in->wx[i] - rb->w0[0], in->wy[i] - rb->w0[1], in->wz[i] - rb->w0[2]};
    double f0[3] = {in->fx[i], in->fy[i], in->fz[i]}, t0[3] = {in->tx[i], in->ty[i], in->tz[i]};
    double dw[3], f[3], tq[3];
    matvec(&R[0][0], r0, r);
    matvec(&R[0][0], u0, u);
    matvec(&R[0][0], dw0, dw);
    matvec(&R[0][0], f0, f);
    matvec(&R[0][0], t0, tq);
    cross(rb->w, r, wr);
    out->x[i] = c[0] + r[0];
    out->y[i] = c[1] + r[1];
    out->z[i] = c[2] + r[2];
    out->vx[i] = rb->vcom[0] + wr[0] + u[0];
    out->vy[i] = rb->vcom[1] + wr[1] + u[1];
    out->vz[i] = rb->vcom[2] + wr[2] + u[2];
    out->wx[i] = rb->w[0] + dw[0];
    out->wy[i] = rb->w[1] + dw[1];
    out->wz[i] = rb->w[2] + dw[2];
    out->fx[i] = f[0];
    out->fy[i] = f[1];
    out->fz[i] = f[2];
    out->tx[i] = tq[0];
    out->ty[i] = tq[1];
    out->tz[i] = tq[2];
  }
}

void eng_rigid_apply_records(const eng_rigid *rb, eng_contact_rec *recs, size_t n)
{
  double R[3][3];
  quat_matrix(rb->q, R);
  for (size_t k = 0; k < n; k++) {
    double v[3];
    matvec(&R[0][0], recs[k].s, v);
    memcpy(recs[k].s, v, sizeof v);
    matvec(&R[0][0], recs[k].theta_r, v);
    memcpy(recs[k].theta_r, v, sizeof v);
    matvec(&R[0][0], recs[k].n_old, v);
    memcpy(recs[k].n_old, v, sizeof v);
  }
}

eng_status eng_rigid_status(const eng_rigid *rb, const char *what, double dt, char *err,
                            size_t errlen)
{
  if (rb->stopped == 1) {
    if (err) snprintf(err, errlen, "%s: stopped on request", what);
    return ENG_STOPPED;
  }
  if (rb->stopped) {
    if (err)
      snprintf(err, errlen,
               "%s: rotating the body rigidly over %.4g s would take more than %.0e RK4 sub-steps "
               "of %g rad",
               what, dt, ENG_RIGID_MAX_SUBSTEPS, rb->max_angle > 0 ? rb->max_angle : 1e-3);
    return ENG_ERR_CONFIG;
  }
  return ENG_OK;
}

/* ---- the one call for a scene ------------------------------------------------------ */

eng_status eng_approach_skip(eng_sim *sim, double t_switch, long *skipped, char *err, size_t errlen)
{
  return eng_approach_skip_poll(sim, t_switch, NULL, NULL, skipped, err, errlen);
}

eng_status eng_approach_skip_poll(eng_sim *sim, double t_switch, eng_poll_fn poll, void *user,
                                  long *skipped, char *err, size_t errlen)
{
  *skipped = 0;
  if (!eng_sim_at_sync(sim)) {
    if (err)
      snprintf(err, errlen, "approach skip: the sim is not at a sync point (step %ld)",
               eng_sim_step_count(sim));
    return ENG_ERR_STATE;
  }
  double h = eng_sim_config(sim)->h, t = eng_sim_time(sim);
  long k = eng_sim_sync_steps_until(sim, t_switch);
  if (k == 0) return ENG_OK;
  eng_particles q;
  eng_status st = eng_particles_copy(eng_sim_particles(sim), &q, err, errlen);
  if (st) return st;
  const eng_contact_rec *rc;
  size_t nrec = eng_sim_contacts(sim, &rc);
  eng_contact_rec *recs = malloc((nrec ? nrec : 1) * sizeof *recs);
  if (!recs) {
    eng_particles_free(&q);
    if (err) snprintf(err, errlen, "approach skip: out of memory for %zu contact records", nrec);
    return ENG_ERR_NOMEM;
  }
  if (nrec) memcpy(recs, rc, nrec * sizeof *recs);
  eng_rigid rb;
  st = eng_rigid_init(&rb, &q, NULL, 0, err, errlen);
  if (st == ENG_OK) {
    rb.poll = poll;
    rb.poll_user = user;
    eng_rigid_advance(&rb, (double)k * h);
    st = eng_rigid_status(&rb, "approach skip", (double)k * h, err, errlen);
  }
  if (st == ENG_OK) {
    eng_rigid_apply(&rb, &q, &q, NULL, 0);
    eng_rigid_apply_records(&rb, recs, nrec);
    st = eng_sim_restore(sim, &q, t + (double)k * h, eng_sim_step_count(sim) + k, recs, nrec, err,
                         errlen);
    if (st == ENG_OK) *skipped = k;
  }
  free(recs);
  eng_particles_free(&q);
  return st;
}
