/* The spring-dashpot-slider at its limits (tangential, rolling, twisting; docs/design.md section 7).
 *
 * A) One force evaluation, oracles exact to rounding. Two spheres (r = 1, m = 1) at rest
 * (u = 0, w = 0) with overlap x, so F_c = k_N x; a contact record loads the tangential
 * spring S (k_S |S| = 3 mu_S F_c), the rolling angle (k_R |theta_R| = 3 M_R,max) and the
 * twist (k_Tw |theta_T| = 3 M_T,max), each along a tangent or the normal.
 * - At the limit with u_t = 0: |F_T| = mu_S F_c, |M_R| = mu_R b F_c, |M_T| = mu_T mu_S b F_c
 *   (b = beta R*), each along its trial (the spring's own direction), and the springs
 *   truncated to the length that gives it: k_S |S| = mu_S F_c, k_R |theta_R| = M_R,max,
 *   k_Tw |theta_T| = M_T,max. A scaled value is within a few ulps of the limit: 1e-14.
 * - The dashpot alone above the limit: u_t with C_S |u_t| = 5 mu_S F_c: |F_T| = mu_S F_c
 *   along the trial k_S S + C_S u_t, and S = 0 exactly.
 * - Net tension: the pair separating with C_N u_n = 2 k_N x (the dashpot pulls harder than
 *   the spring pushes): F_c = 0, so F_T = 0, M_R = 0, M_T = 0 exactly and every spring 0.
 * B) No creep below the Coulomb limit, Coulomb sliding above it. A sphere (r = 1, m = 1)
 * on a fixed sphere 1e4 times larger (a plane to 1e-4 rad over the test's travel), under a
 * uniform g = 1 tilted by a from the normal, springs starting at zero (a sudden load: the
 * trial force overshoots to ~1.8 times its static value, past the limit at 0.9 of it).
 * Rolling is held (beta = 0.8, mu_R = 1.05: the rolling limit mu_R b F_c = 0.84 F_c r is
 * above the friction torque mu_S F_c l). At tan(a) = 0.9 mu_S the slider holds at its
 * limit through the overshoot and the spring unloads elastically: the sphere moves only
 * by the springs' stretch and the one slip of the overshoot, a few F/k_S ~ 1e-9 r
 * (k_N = 1e8), within the first 1000 steps: displacement < 1e-6 r over 1e5 steps, and
 * < 1e-9 r between step 1e4 and 1e5 (no creep; the earlier rule, S = 0 on slip, dropped
 * F_T to the dashpot's force and crept down the slope at every overshoot). At tan(a) = 1.1 mu_S it slides with the
 * Coulomb acceleration g (sin a - mu_S cos a): F_T = mu_S F_c exactly while slipping and
 * F_c = m g cos a once the normal transient has damped (eps_N = 0.55, ~10 t_c); the
 * leapfrog's error is O((h w)^2) of the spring modes, ~1e-2 of their amplitude, and they
 * average out; tolerance 2 %.
 * C) The same pair for rolling, at beta = 0.3 and 0.5 (mu_R = 1.05, mu_S = 1 so that the
 * tangential spring sticks). At 0.9 of tan(a) = mu_R b/l (l the sphere's lever to the
 * contact point) it stays: displacement < 1e-6 r (stretches M/k_R ~ 3e-8), none after
 * step 1e4. At 1.1 it rolls
 * without slipping with the rolling moment at its limit: m a = m g sin a - F,
 * I a/l = F l - mu_R b F_c, so a = (g sin a - mu_R b g cos a/l)/(1 + I/(m l^2)),
 * I = 0.4 m r^2; tolerance 2 %.
 * D) The tangent-plane projection. A sphere rolling and twisting round a fixed sphere
 * (R = 10, central pull 1 towards it, speed 1 m/s, spin 1 rad/s about the normal): the
 * normal turns continuously while the twist rotates S about it. After each carry S is
 * projected onto the tangent plane and only tangent vectors are added to it, so
 * |S.n| / |S| stays at round-off: < 1e-13 over 3e5 steps (without the projection it
 * drifts by second-order terms of each step's two rotations). */
#include "tc.h"
#include "sim_internal.h"

static const double KN = 1e8;

static void material(eng_config *cfg, double mu_s, double beta, double mu_r, double mu_t)
{
  eng_config_default(cfg);
  cfg->mat.k_n = KN;
  cfg->mat.k_s = 2.0 / 7.0 * KN;
  cfg->mat.mu_s = mu_s;
  cfg->mat.beta = beta;
  cfg->mat.mu_r = mu_r;
  cfg->mat.mu_t = mu_t;
}

static double norm3(const double *v) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* C_N, C_S of two unit masses (reduced mass 1/2; docs/design.md section 7) */
static double damp(double k, double eps)
{
  double le = log(eps);
  return -2 * le * sqrt(k * 0.5 / (M_PI * M_PI + le * le));
}
static double sim_cn(const eng_config *c) { return damp(c->mat.k_n, c->mat.eps_n); }
static double sim_cs(const eng_config *c) { return damp(c->mat.k_s, c->mat.eps_s); }

static int close_to(double a, double b) { return fabs(a - b) <= 1e-14 * fabs(b); }

/* ---- A) one force evaluation --------------------------------------------------------- */

/* two unit spheres on the z axis, overlap x, the record loaded as above; u_n and u_t
 * (along x) are the predicted velocity of id 1 relative to id 0 */
static eng_sim *pair(double x, double un, double utx, const eng_config *cfg)
{
  eng_particles p;
  tc_alloc(&p, 2);
  for (int k = 0; k < 2; k++) {
    p.s[k] = 1;
    p.m[k] = 1;
  }
  p.z[1] = 2 - x;
  eng_config c = *cfg;
  c.h = eng_sim_default_h(&c.mat, &p);
  eng_sim *sim = tc_new(&c, &p);
  double fc = KN * x, b = c.mat.beta * 0.5;
  eng_contact_rec rec = {0};
  rec.id_a = 0;
  rec.id_b = 1;
  rec.n_old[2] = 1;
  rec.s[0] = 3 * c.mat.mu_s * fc / c.mat.k_s;
  rec.theta_r[1] = 3 * c.mat.mu_r * b * fc / (KN * b * b);
  rec.theta_t = 3 * c.mat.mu_t * c.mat.mu_s * b * fc / (2 * c.mat.k_s * b * b);
  char err[256];
  if (eng_sim_restore(sim, &p, 0, 0, &rec, 1, err, sizeof err)) { check_bail("restore: %s", err); }
  eng_particles_free(&p);
  /* the kernel's records: predicted velocities set directly, spins zero */
  size_t i1 = tc_find(&sim->p, 1);
  for (size_t i = 0; i < 2; i++) {
    double *r = sim->kr + i * ENG_KR;
    memset(r, 0, ENG_KR * sizeof(double));
    r[ENG_KR_X] = sim->p.x[i];
    r[ENG_KR_Y] = sim->p.y[i];
    r[ENG_KR_Z] = sim->p.z[i];
    r[ENG_KR_S] = sim->p.s[i];
    r[ENG_KR_IM] = 1;
    if (i == i1) {
      r[ENG_KR_VX] = utx;
      r[ENG_KR_VZ] = un;
    }
  }
  eng_contact_forces(sim);
  return sim;
}

/* force on id 1 split into normal and tangential parts, its torque, the stored springs */
typedef struct pair_out {
  double ft[3], fn, tq[3];
  eng_contact_rec rec;
} pair_out;

static pair_out readout(const eng_sim *sim)
{
  pair_out o;
  size_t i = tc_find(&sim->p, 1);
  o.fn = sim->p.fz[i];
  o.ft[0] = sim->p.fx[i];
  o.ft[1] = sim->p.fy[i];
  o.ft[2] = 0;
  o.tq[0] = sim->p.tx[i];
  o.tq[1] = sim->p.ty[i];
  o.tq[2] = sim->p.tz[i];
  const eng_contact_rec *recs;
  size_t n = eng_sim_contacts(sim, &recs);
  if (n != 1) { check_bail("%zu contacts, expected 1", n); }
  o.rec = recs[0];
  return o;
}

static void at_limits(void)
{
  eng_config cfg;
  material(&cfg, 0.6, 0.5, 1.05, 1.3);
  const double x = 1.0 / 8192, b = 0.5 * 0.5; /* 2 - x exact */
  const double kr = KN * b * b, ktw = 2 * cfg.mat.k_s * b * b;

  eng_sim *sim = pair(x, 0, 0, &cfg);
  pair_out o = readout(sim);
  /* F_c as the kernel realised it (k_N times the overlap it computed from d) */
  const double fc = o.fn, lim = 0.6 * fc, mrmax = 1.05 * b * fc, mtmax = 1.3 * 0.6 * b * fc;
  check(fabs(fc / (KN * x) - 1) < 1e-10, "F_c = k_N x (%.17g)", fc);
  /* id 1 sits at +z: the pair frame is id 0 -> id 1, its M_R and M_T act on id 1 as -M;
   * F_T on id 1 is -k_S S (opposite to the loaded +x spring) */
  check(close_to(norm3(o.ft), lim), "u_t = 0: |F_T| = mu_S F_c (%.17g vs %.17g)", norm3(o.ft), lim);
  check(o.ft[0] < 0 && o.ft[1] == 0, "F_T along the spring (%.3g, %.3g)", o.ft[0], o.ft[1]);
  check(close_to(cfg.mat.k_s * norm3(o.rec.s), lim), "spring truncated: k_S |S| = mu_S F_c (%.17g)",
        cfg.mat.k_s * norm3(o.rec.s));
  check(close_to(kr * norm3(o.rec.theta_r), mrmax),
        "rolling angle truncated: k_R |theta_R| = mu_R b F_c (%.17g vs %.17g)",
        kr * norm3(o.rec.theta_r), mrmax);
  check(close_to(ktw * fabs(o.rec.theta_t), mtmax),
        "twist truncated: k_Tw |theta_T| = mu_T mu_S b F_c (%.17g vs %.17g)",
        ktw * fabs(o.rec.theta_t), mtmax);
  /* torque on id 1: l_n n x F_T (about y) minus M_R (about y) minus M_T (about z) */
  double ln = 1 - x / 2, tq_ft = -ln * o.ft[0];
  check(close_to(fabs(o.tq[2]), mtmax), "|M_T| = mu_T mu_S b F_c (%.17g)", fabs(o.tq[2]));
  check(close_to(fabs(o.tq[1] - tq_ft), mrmax), "|M_R| = mu_R b F_c (%.17g)",
        fabs(o.tq[1] - tq_ft));
  eng_sim_free(sim);

  /* dashpot alone above the limit: u_t along +x with C_S |u_t| = 5 mu_S F_c */
  double cs = sim_cs(&cfg);
  sim = pair(x, 0, 5 * lim / cs, &cfg);
  o = readout(sim);
  check(close_to(norm3(o.ft), lim), "dashpot over the limit: |F_T| = mu_S F_c (%.17g)",
        norm3(o.ft));
  check(norm3(o.rec.s) == 0, "dashpot over the limit: S = 0 (|S| = %g)", norm3(o.rec.s));
  eng_sim_free(sim);

  /* net tension: separating with C_N u_n = 2 k_N x */
  double cn = sim_cn(&cfg);
  sim = pair(x, 2 * fc / cn, 0, &cfg);
  o = readout(sim);
  check(o.fn < 0, "tension: the normal force pulls id 1 back (F_z = %.3g < 0)", o.fn);
  check(norm3(o.ft) == 0 && norm3(o.tq) == 0,
        "tension: no friction force or torque (|F_T| = %g, |tau| = %g)", norm3(o.ft), norm3(o.tq));
  check(norm3(o.rec.s) == 0 && norm3(o.rec.theta_r) == 0 && o.rec.theta_t == 0,
        "tension: springs released (%g %g %g)", norm3(o.rec.s), norm3(o.rec.theta_r),
        o.rec.theta_t);
  eng_sim_free(sim);
}

/* ---- B, C) a sphere on a slope ------------------------------------------------------- */

typedef struct slope {
  eng_sim *sim;
  double l, x; /* the sphere's lever to the contact point, overlap */
} slope;

static slope on_slope(double a, const eng_config *cfg)
{
  const double R = 1e4, r = 1, m = 1, g = 1;
  eng_particles p;
  tc_alloc(&p, 2);
  p.s[0] = R;
  p.m[0] = 1e12;
  p.fixed[0] = 1;
  p.z[0] = -R;
  p.s[1] = r;
  p.m[1] = m;
  double x = m * g * cos(a) / KN, d = R + r - x;
  p.z[1] = d - R; /* at the static normal overlap */
  eng_config c = *cfg;
  c.g[0] = g * sin(a);
  c.g[2] = -g * cos(a);
  c.h = eng_sim_default_h(&c.mat, &p);
  slope s = {tc_new(&c, &p), d - (R * R - r * r + d * d) / (2 * d), x};
  eng_particles_free(&p);
  return s;
}

/* runs n steps; returns the largest displacement of id 1 from its start, its x velocity
 * at steps n1 and n, and (creep) how far it moved between step 10000 and n */
static double travel(eng_sim *sim, long n, long n1, double *v1, double *v2, double *creep)
{
  const eng_particles *q = eng_sim_particles(sim);
  size_t b = tc_find(q, 1);
  double x0 = q->x[b], y0 = q->y[b], z0 = q->z[b], dmax = 0, c[3] = {0, 0, 0};
  for (long k = 0; k < n; k += 1000) {
    tc_run(sim, 1000);
    b = tc_find(q, 1);
    double dx = q->x[b] - x0, dy = q->y[b] - y0, dz = q->z[b] - z0;
    double dd = sqrt(dx * dx + dy * dy + dz * dz);
    if (dd > dmax) dmax = dd;
    if (getenv("SLIDER_TRACE")) printf("#   step %ld: moved %.3e\n", k + 1000, dd);
    if (k + 1000 == n1) *v1 = q->vx[b];
    if (k + 1000 == 10000) {
      c[0] = q->x[b];
      c[1] = q->y[b];
      c[2] = q->z[b];
    }
  }
  *v2 = q->vx[b];
  double e[3] = {q->x[b] - c[0], q->y[b] - c[1], q->z[b] - c[2]};
  *creep = norm3(e);
  return dmax;
}

static void sliding(void)
{
  const double mu = 0.2;
  eng_config cfg;
  material(&cfg, mu, 0.8, 1.05, 1.3);
  double v1 = 0, v2 = 0, creep = 0;
  slope s = on_slope(atan(0.9 * mu), &cfg);
  double d = travel(s.sim, 100000, 50000, &v1, &v2, &creep);
  check(d < 1e-6, "tan(a) = 0.9 mu_S, springs from zero: held (moved %.2e r)", d);
  check(creep < 1e-9, "tan(a) = 0.9 mu_S: no creep after the load (%.2e r)", creep);
  eng_sim_free(s.sim);

  double a = atan(1.1 * mu);
  s = on_slope(a, &cfg);
  double h = eng_sim_config(s.sim)->h;
  travel(s.sim, 100000, 50000, &v1, &v2, &creep);
  double acc = (v2 - v1) / (50000 * h), want = sin(a) - mu * cos(a);
  printf("# sliding: a = %.6e, Coulomb g (sin a - mu cos a) = %.6e\n", acc, want);
  check(fabs(acc / want - 1) < 0.02,
        "tan(a) = 1.1 mu_S: Coulomb acceleration within 2 %% "
        "(%.4f of it)",
        acc / want);
  eng_sim_free(s.sim);
}

static void rolling(double beta)
{
  const double mu_r = 1.05, R = 1e4, r = 1;
  eng_config cfg;
  material(&cfg, 1.0, beta, mu_r, 1.3);
  double b = beta * r * R / (r + R), v1 = 0, v2 = 0, creep = 0;
  /* the lever l depends on the overlap only through x/2 ~ 5e-8: take it at a = 0.3 */
  slope s = on_slope(0.3, &cfg);
  double l = s.l;
  eng_sim_free(s.sim);
  double lim = mu_r * b / l;
  s = on_slope(atan(0.9 * lim), &cfg);
  double d = travel(s.sim, 100000, 50000, &v1, &v2, &creep);
  check(d < 1e-6, "beta %.1f, tan(a) = 0.9 mu_R b/l: held (moved %.2e r)", beta, d);
  check(creep < 1e-9, "beta %.1f: no creep after the load (%.2e r)", beta, creep);
  eng_sim_free(s.sim);

  double a = atan(1.1 * lim);
  s = on_slope(a, &cfg);
  double h = eng_sim_config(s.sim)->h;
  travel(s.sim, 100000, 50000, &v1, &v2, &creep);
  double acc = (v2 - v1) / (50000 * h);
  double want = (sin(a) - mu_r * b * cos(a) / s.l) / (1 + 0.4 * r * r / (s.l * s.l));
  printf("# rolling beta %.1f: a = %.6e, expected %.6e\n", beta, acc, want);
  check(fabs(acc / want - 1) < 0.02,
        "beta %.1f, tan(a) = 1.1 mu_R b/l: rolls with the "
        "limit moment, acceleration within 2 %% (%.4f of it)",
        beta, acc / want);
  eng_sim_free(s.sim);
}

/* ---- D) tangent-plane projection ----------------------------------------------------- */

static void projection(void)
{
  eng_config cfg;
  material(&cfg, 0.3, 0.3, 1.05, 1.3);
  const double R = 10, r = 1;
  eng_particles p;
  tc_alloc(&p, 2);
  p.s[0] = R;
  p.m[0] = 1e12;
  p.fixed[0] = 1;
  p.s[1] = r;
  p.m[1] = 1;
  double x = 1.0 / KN;
  p.x[1] = R + r - x;
  p.vy[1] = 1; /* round the big sphere */
  p.wx[1] = 1; /* twisting about the normal (x at the start) */
  p.wz[1] = 1; /* rolling without slipping: w x (-r x) = -v */
  cfg.central_pull = 1;
  cfg.h = eng_sim_default_h(&cfg.mat, &p);
  eng_sim *sim = tc_new(&cfg, &p);
  eng_particles_free(&p);
  double worst = 0, smin = 1e300;
  long nc = 0;
  for (int k = 0; k < 3000; k++) {
    tc_run(sim, 100);
    const eng_contact_rec *rec;
    if (eng_sim_contacts(sim, &rec) != 1) continue;
    nc++;
    double sl = norm3(rec->s),
           sn = rec->s[0] * rec->n_old[0] + rec->s[1] * rec->n_old[1] + rec->s[2] * rec->n_old[2];
    if (sl < smin) smin = sl;
    if (sl > 0 && fabs(sn) / sl > worst) worst = fabs(sn) / sl;
  }
  const eng_particles *q = eng_sim_particles(sim);
  size_t b = tc_find(q, 1);
  double turned = atan2(q->y[b], q->x[b]);
  printf("# projection: normal turned %.3f rad, min |S| %.3e, max |S.n|/|S| %.3e\n", turned, smin,
         worst);
  check(nc == 3000 && smin > 0 && turned > 0.1,
        "the contact lasts, S is loaded and n turns (%ld samples, %.2f rad)", nc, turned);
  check(worst < 1e-13, "|S.n| / |S| stays at round-off (%.2e)", worst);
  eng_sim_free(sim);
}

int main(void)
{
  check_traps();
  at_limits();
  sliding();
  rolling(0.3);
  rolling(0.5);
  projection();
  return check_done();
}
