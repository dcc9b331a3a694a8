/* The approach skip's rigid rotator (engine/skip_approach.c).
 *
 * 1. Symmetric top, analytic. For principal moments A = A < C and L fixed, the
 *    torque-free motion is R(t) = Rot(L^, |L| t / A) Rot(e3, (A - C) w3 t / A), e3 the
 *    symmetry axis at t = 0 and w3 = w0.e3 (body-frame precession; its angular velocity
 *    |L|/A L^ + (A - C) w3/A e3 equals w0 = I^-1 L at t = 0). The rotator integrates the
 *    quaternion by RK4, so its error after a fixed time goes as max_angle^4: halving
 *    max_angle divides it by 16 (accepted 12 .. 20, the band of the leading term while
 *    the error is far above round-off), and at the default 1e-3 rad the error after
 *    ~3 rad of rotation is ~3 x (1e-3)^4 relative, so below 1e-9 of the body size.
 * 2. L is conserved exactly: I(t) w(t) = L by construction; the particles' L from the
 *    applied state equals L to round-off (1e-12 relative). The kinetic energy w.L/2 is
 *    conserved to the RK4 error (1e-9 relative at the default sub-step).
 * 3. Against full SSDEM. An octahedron of six touching spheres (centres at +-a on each
 *    axis, a = sqrt(2) s, each touching its four neighbours) held by the central pull
 *    (a field that exerts no torque on a body centred on the origin: its potential
 *    sum m c |r_i| is invariant under rotation) with masses 2 : 1.5 : 1 on the x, y, z
 *    pairs, so the principal moments differ (5 : 6 : 7 m0 a^2 + the spheres' own) and a
 *    spin off the principal axes tumbles. Settled first without spin, then given the
 *    rigid velocities of w0 = 1e-3 rad/s about (1, 0.4, 0.8) and integrated by the sim for
 *    1000 s (~1 rad). The sim's body is elastic: its particles leave the rigid motion only
 *    by the elastic strain of the load changes, of order delta = m_max (c + w^2 a)/k_N
 *    (contact stiffness k_N; the damped ring-down when the spin starts is of the same
 *    size), plus the leapfrog's phase error ~ (w h)^2 w t, negligible. So the rigid
 *    rotator must match the sim to within 10 delta (the factor covers the geometry: up to
 *    four contacts share a load). A rotation at the constant w0 (what a wrong rotator
 *    would do) leaves the sim by far more than 100 delta: the test can tell them apart.
 * 4. eng_approach_skip on that sim: jumps k steps (a multiple of the sync interval),
 *    the sim's particles equal the rigid prediction (round-off), the time is t + k h,
 *    the contact springs were accepted and 2000 more SSDEM steps stay bound with tiny
 *    overlaps (< 1 % of a radius). */
#include "st.h"

static void rot_axis(const double axis[3], double ang, double r[3][3])
{
  double n = sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  double x = axis[0] / n, y = axis[1] / n, z = axis[2] / n, c = cos(ang), s = sin(ang), C = 1 - c;
  double m[3][3] = {{c + x * x * C, x * y * C - z * s, x * z * C + y * s},
                    {y * x * C + z * s, c + y * y * C, y * z * C - x * s},
                    {z * x * C - y * s, z * y * C + x * s, c + z * z * C}};
  memcpy(r, m, sizeof m);
}

static void mul(double a[3][3], double b[3][3], double c[3][3])
{
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
}

/* 6 particles on a ring of radius 100 m in the x-y plane (6-fold symmetry: A = A) and 2 on
 * the z axis at +-50 m: a symmetric top with symmetry axis z. */
static void top(eng_particles *p)
{
  st_alloc(p, 8);
  for (int k = 0; k < 6; k++) {
    p->x[k] = 100 * cos(k * M_PI / 3);
    p->y[k] = 100 * sin(k * M_PI / 3);
  }
  p->z[6] = 50;
  p->z[7] = -50;
  for (int i = 0; i < 8; i++) p->s[i] = 10;
}

static double top_error(double max_angle, double T, eng_rigid *out)
{
  eng_particles p, q;
  top(&p);
  st_alloc(&q, 8);
  double w0[3] = {3e-3, 0, 1e-3};
  for (int i = 0; i < 8; i++) {
    double r[3] = {p.x[i], p.y[i], p.z[i]};
    p.vx[i] = w0[1] * r[2] - w0[2] * r[1];
    p.vy[i] = w0[2] * r[0] - w0[0] * r[2];
    p.vz[i] = w0[0] * r[1] - w0[1] * r[0];
    p.wx[i] = w0[0];
    p.wy[i] = w0[1];
    p.wz[i] = w0[2];
  }
  eng_rigid rb;
  char err[256];
  if (eng_rigid_init(&rb, &p, NULL, 0, err, sizeof err) != ENG_OK) { check_bail("init: %s", err); }
  rb.max_angle = max_angle;
  /* principal moments from the construction: A about x (= y), C about z */
  double ms = 0.4 * 100; /* 0.4 s^2 per unit mass */
  double A = 6 * ms + 3 * 100.0 * 100 + 2 * 50.0 * 50 + 2 * ms,
         C = 6 * ms + 6 * 100.0 * 100 + 2 * ms;
  double L[3] = {A * w0[0], A * w0[1], C * w0[2]};
  double Ln = sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]);
  eng_rigid_advance(&rb, T);
  eng_rigid_apply(&rb, &p, &q, NULL, 0);
  double e3[3] = {0, 0, 1}, R1[3][3], R2[3][3], R[3][3];
  rot_axis(L, Ln * T / A, R1);
  rot_axis(e3, (A - C) * w0[2] * T / A, R2);
  mul(R1, R2, R);
  double worst = 0;
  for (int i = 0; i < 8; i++) {
    double r[3] = {p.x[i], p.y[i], p.z[i]};
    for (int a = 0; a < 3; a++) {
      double xa = R[a][0] * r[0] + R[a][1] * r[1] + R[a][2] * r[2];
      double got = a == 0 ? q.x[i] : a == 1 ? q.y[i] : q.z[i];
      worst = fmax(worst, fabs(got - xa));
    }
  }
  if (out) *out = rb;
  eng_particles_free(&p);
  eng_particles_free(&q);
  return worst / 100.0;
}

static void test_top(void)
{
  double T = 1000; /* |w| ~ 3.2e-3: ~3 rad */
  double e1 = top_error(0.04, T, NULL), e2 = top_error(0.02, T, NULL);
  check(e2 > 0 && e1 / e2 > 12 && e1 / e2 < 20,
        "symmetric top: RK4 error ratio at max_angle 0.04/0.02 = %.3g (4th order: 16)", e1 / e2);
  eng_rigid rb;
  double e0 = top_error(1e-3, T, &rb);
  check(e0 < 1e-9, "symmetric top: relative position error at max_angle 1e-3 = %.3g (< 1e-9)", e0);
  double E0 = 0.5 * (rb.w0[0] * rb.L[0] + rb.w0[1] * rb.L[1] + rb.w0[2] * rb.L[2]);
  double E1 = 0.5 * (rb.w[0] * rb.L[0] + rb.w[1] * rb.L[1] + rb.w[2] * rb.L[2]);
  check(fabs(E1 / E0 - 1) < 1e-9, "symmetric top: rotational energy kept to %.3g (< 1e-9)",
        fabs(E1 / E0 - 1));
}

/* L of free particles about their centre of mass (spheres 0.4 m s^2). */
static void ang_mom(const eng_particles *p, double L[3])
{
  double m = 0, c[3] = {0, 0, 0}, v[3] = {0, 0, 0};
  for (size_t i = 0; i < p->n; i++) {
    m += p->m[i];
    c[0] += p->m[i] * p->x[i];
    c[1] += p->m[i] * p->y[i];
    c[2] += p->m[i] * p->z[i];
    v[0] += p->m[i] * p->vx[i];
    v[1] += p->m[i] * p->vy[i];
    v[2] += p->m[i] * p->vz[i];
  }
  for (int a = 0; a < 3; a++) {
    c[a] /= m;
    v[a] /= m;
    L[a] = 0;
  }
  for (size_t i = 0; i < p->n; i++) {
    double r[3] = {p->x[i] - c[0], p->y[i] - c[1], p->z[i] - c[2]};
    double u[3] = {p->vx[i] - v[0], p->vy[i] - v[1], p->vz[i] - v[2]};
    double is = 0.4 * p->m[i] * p->s[i] * p->s[i];
    L[0] += p->m[i] * (r[1] * u[2] - r[2] * u[1]) + is * p->wx[i];
    L[1] += p->m[i] * (r[2] * u[0] - r[0] * u[2]) + is * p->wy[i];
    L[2] += p->m[i] * (r[0] * u[1] - r[1] * u[0]) + is * p->wz[i];
  }
}

static void set_rigid_velocity(eng_particles *p, const double w[3])
{
  for (size_t i = 0; i < p->n; i++) {
    p->vx[i] = w[1] * p->z[i] - w[2] * p->y[i];
    p->vy[i] = w[2] * p->x[i] - w[0] * p->z[i];
    p->vz[i] = w[0] * p->y[i] - w[1] * p->x[i];
    p->wx[i] = w[0];
    p->wy[i] = w[1];
    p->wz[i] = w[2];
  }
}

static void test_ssdem(void)
{
  const double s = 40, rho = 3850, m0 = 4.0 / 3.0 * M_PI * s * s * s * rho, a = sqrt(2.0) * s;
  const double mass[3] = {2 * m0, 1.5 * m0, m0};
  eng_particles p;
  st_alloc(&p, 6);
  for (int k = 0; k < 6; k++) {
    int ax = k / 2;
    double sg = k % 2 ? -1 : 1;
    if (ax == 0) p.x[k] = sg * a;
    if (ax == 1) p.y[k] = sg * a;
    if (ax == 2) p.z[k] = sg * a;
    p.s[k] = s;
    p.m[k] = mass[ax];
  }
  eng_config cfg;
  eng_config_default(&cfg);
  const double c = 0.01, w = 1e-3;
  cfg.central_pull = c;
  cfg.h = eng_contact_time(&cfg.mat, &p) / 50;
  char err[512];
  /* settle without spin: 300 contact times, the ring-down (restitution 0.55 per contact
   * time) is gone */
  eng_sim *sim = st_new(&cfg, &p);
  eng_status st = eng_sim_run(sim, 15000, NULL, 0, NULL, err, sizeof err);
  if (st) { check_bail("settle: %s", err); }
  eng_particles q;
  st_alloc(&q, 6);
  const eng_particles *sp = eng_sim_particles(sim);
  for (int k = 0; k < 6; k++) {
    size_t i = st_find(sp, (uint64_t)k);
    q.x[k] = sp->x[i];
    q.y[k] = sp->y[i];
    q.z[k] = sp->z[i];
    q.m[k] = sp->m[i];
    q.s[k] = sp->s[i];
  }
  eng_sim_free(sim);
  double ax[3] = {1, 0.4, 0.8}, an = sqrt(1 + 0.16 + 0.64), w0[3];
  for (int k = 0; k < 3; k++) w0[k] = w * ax[k] / an;
  set_rigid_velocity(&q, w0);
  sim = st_new(&cfg, &q);
  const double T = 1000;
  long nsteps = (long)(T / cfg.h);
  st = eng_sim_run(sim, nsteps, NULL, 0, NULL, err, sizeof err);
  if (st) { check_bail("spin run: %s", err); }
  double t_run = nsteps * cfg.h;
  eng_rigid rb;
  if (eng_rigid_init(&rb, &q, NULL, 0, err, sizeof err) != ENG_OK) { check_bail("%s", err); }
  eng_rigid_advance(&rb, t_run);
  eng_particles r;
  st_alloc(&r, 6);
  for (int k = 0; k < 6; k++) {
    r.m[k] = q.m[k];
    r.s[k] = q.s[k];
  }
  eng_rigid_apply(&rb, &q, &r, NULL, 0);
  double delta = 2 * m0 * (c + w * w * a) / cfg.mat.k_n;
  double dev = 0, dev_const = 0, Rc[3][3];
  rot_axis(w0, w * t_run, Rc);
  sp = eng_sim_particles(sim);
  for (int k = 0; k < 6; k++) {
    size_t i = st_find(sp, (uint64_t)k);
    double d[3] = {sp->x[i] - r.x[k], sp->y[i] - r.y[k], sp->z[i] - r.z[k]};
    dev = fmax(dev, sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
    double r0[3] = {q.x[k], q.y[k], q.z[k]}, xc[3];
    for (int b = 0; b < 3; b++) xc[b] = Rc[b][0] * r0[0] + Rc[b][1] * r0[1] + Rc[b][2] * r0[2];
    double e[3] = {sp->x[i] - xc[0], sp->y[i] - xc[1], sp->z[i] - xc[2]};
    dev_const = fmax(dev_const, sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]));
  }
  check(dev < 10 * delta,
        "octahedron vs SSDEM after %.0f s: rigid rotator off by %.3g m (< 10 delta = %.3g m)",
        t_run, dev, 10 * delta);
  check(dev_const > 100 * delta,
        "octahedron: a constant-w0 rotation is off by %.3g m (> 100 delta = %.3g m)", dev_const,
        100 * delta);
  double L0[3], L1[3];
  ang_mom(&q, L0);
  ang_mom(&r, L1);
  double Ln = sqrt(L0[0] * L0[0] + L0[1] * L0[1] + L0[2] * L0[2]);
  double dL = sqrt(pow(L1[0] - L0[0], 2) + pow(L1[1] - L0[1], 2) + pow(L1[2] - L0[2], 2));
  check(dL < 1e-12 * Ln, "rigid rotator keeps L of the particles to %.3g relative (< 1e-12)",
        dL / Ln);

  /* 4. the one call for a scene, on this sim (at a sync point after the run) */
  long sync = eng_sim_sync_interval(sim);
  long steps_before = eng_sim_step_count(sim);
  if (steps_before % sync) {
    st = eng_sim_run(sim, sync - steps_before % sync, NULL, 0, NULL, err, sizeof err);
    if (st) { check_bail("%s", err); }
  }
  double t_a = eng_sim_time(sim);
  long step_a = eng_sim_step_count(sim);
  eng_particles before;
  st_alloc(&before, 6);
  sp = eng_sim_particles(sim);
  for (size_t i = 0; i < 6; i++) {
    before.x[i] = sp->x[i];
    before.y[i] = sp->y[i];
    before.z[i] = sp->z[i];
    before.vx[i] = sp->vx[i];
    before.vy[i] = sp->vy[i];
    before.vz[i] = sp->vz[i];
    before.wx[i] = sp->wx[i];
    before.wy[i] = sp->wy[i];
    before.wz[i] = sp->wz[i];
    before.fx[i] = sp->fx[i];
    before.fy[i] = sp->fy[i];
    before.fz[i] = sp->fz[i];
    before.tx[i] = sp->tx[i];
    before.ty[i] = sp->ty[i];
    before.tz[i] = sp->tz[i];
    before.m[i] = sp->m[i];
    before.s[i] = sp->s[i];
    before.id[i] = sp->id[i];
  }
  size_t nrec0 = eng_sim_contact_count(sim);
  long skipped = -1;
  double t_switch = t_a + 3.3 * sync * cfg.h;
  st = eng_approach_skip(sim, t_switch, &skipped, err, sizeof err);
  check(st == ENG_OK && skipped == 3 * sync,
        "approach skip: status %s, skipped %ld steps (3 sync intervals = %ld): %s",
        eng_status_name(st), skipped, 3 * sync, st ? err : "");
  check(eng_sim_step_count(sim) == step_a + skipped &&
            fabs(eng_sim_time(sim) - (t_a + skipped * cfg.h)) <= 1e-12 * eng_sim_time(sim),
        "approach skip: step %ld, t = %.9g s (expected %ld, %.9g s)", eng_sim_step_count(sim),
        eng_sim_time(sim), step_a + skipped, t_a + skipped * cfg.h);
  eng_rigid rb2;
  eng_rigid_init(&rb2, &before, NULL, 0, err, sizeof err);
  eng_rigid_advance(&rb2, skipped * cfg.h);
  eng_rigid_apply(&rb2, &before, &before, NULL, 0);
  sp = eng_sim_particles(sim);
  double dmax = 0;
  for (size_t k = 0; k < 6; k++) {
    size_t i = st_find(sp, before.id[k]);
    dmax = fmax(dmax, fabs(sp->x[i] - before.x[k]) + fabs(sp->y[i] - before.y[k]) +
                          fabs(sp->z[i] - before.z[k]));
  }
  check(dmax < 1e-9 * a, "approach skip: sim state is the rigid prediction (max |dx| = %.3g m)",
        dmax);
  check(eng_sim_contact_count(sim) == nrec0, "approach skip: %zu contacts kept (before %zu)",
        eng_sim_contact_count(sim), nrec0);
  eng_sim_reset_max_overlap(sim);
  st = eng_sim_run(sim, 2000, NULL, 0, NULL, err, sizeof err);
  check(st == ENG_OK && eng_sim_max_overlap(sim) < 0.01 && eng_sim_contact_count(sim) == nrec0,
        "after the skip, SSDEM runs on: status %s, max overlap %.3g of a radius, %zu contacts",
        eng_status_name(st), eng_sim_max_overlap(sim), eng_sim_contact_count(sim));
  eng_sim_free(sim);
  eng_particles_free(&p);
  eng_particles_free(&q);
  eng_particles_free(&r);
  eng_particles_free(&before);
}

int main(void)
{
  check_traps();
  test_top();
  test_ssdem();
  return check_done();
}
