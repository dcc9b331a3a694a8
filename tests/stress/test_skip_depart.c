/* The departure skip (engine/skip_depart.c, eng_skip.h 3).
 *
 * 1. Against the sim, two-body. A sphere of m1 = 1e12 kg and a companion of m2 = 1e9 kg
 *    (two clumps, never touching; a soft material lets h be long) on a relative ellipse: started at apoapse r0 = 2000 m
 *    with 0.8 of the circular speed, so e = 1 - 0.8^2 = 0.36, periapse 941 m, period
 *    T = 2 pi sqrt(a^3/mu) ~ 4.3e4 s. The sim (direct gravity, h = T/4000) runs 0.7 T;
 *    eng_depart_skip carries the same start over the same k steps at once. The relative
 *    vector r2 - r1 of the skip is the exact conic, the sim's has the leapfrog's phase
 *    error ~ (w h)^2 w t ~ (2 pi/4000)^2 x 4.4 ~ 1e-5 of r: they must agree to 1e-4 r0
 *    (this caught the LR being moved before the others' conics were taken from it).
 *    Drifting the companion in a straight line instead (what a skip without the conic
 *    would do) misses by ~ r0: the test tells them apart. The LR's own position differs
 *    from the sim's by its reflex motion, m2/(m1 + m2) r ~ 1e-3 r0, which the skip
 *    neglects (documented): the skip drifts it at its start velocity -f1 v0 (f1 =
 *    m2/(m1 + m2)) where the sim's stays at -f1 r(t), so the two differ by
 *    f1 |r0 + v0 t - r(t)|, checked to 1 %.
 * 2. A rigid dumbbell (two touching spheres held by the central pull, spinning about z)
 *    carried over many turns: its contact survives the skip (record kept, turned), the
 *    separation is unchanged to 1e-9 of it and SSDEM runs on with a tiny overlap.
 * 3. eng_depart_clear on two-sphere set-ups: receding on a hyperbola: clear; the same
 *    velocity reversed (approaching, periapse inside the reach): blocked; the ellipse of
 *    test 1 (periapse beyond the reach): clear; an ellipse of periapse 50 m (inside the
 *    reach 1.1 (100 + 10) m), receding from apoapse: blocked when t_end is after its next
 *    periapse, clear when t_end is before the time it comes within reach.
 * 4. eng_settle_quiet: M and eps constant, ke decayed, P swinging by 3 % (a wobbling
 *    remnant): never SETTLED, but quiet from the first full window on; eps swinging
 *    instead: not quiet. */
#include "st.h"

static const double M1 = 1e12, M2 = 1e9, R0 = 2000;

/* m1 at the origin side, m2 at +r0 on x, relative velocity v along y, barycentre at rest */
static void pair(eng_particles *p, double r0, double vx, double vy)
{
  st_alloc(p, 2);
  double f1 = M2 / (M1 + M2), f2 = M1 / (M1 + M2);
  p->m[0] = M1;
  p->s[0] = 100;
  p->m[1] = M2;
  p->s[1] = 10;
  p->x[0] = -f1 * r0;
  p->x[1] = f2 * r0;
  p->vx[0] = -f1 * vx;
  p->vy[0] = -f1 * vy;
  p->vx[1] = f2 * vx;
  p->vy[1] = f2 * vy;
}

static void rel(const eng_particles *p, double r[3])
{
  size_t a = st_find(p, 0), b = st_find(p, 1);
  r[0] = p->x[b] - p->x[a];
  r[1] = p->y[b] - p->y[a];
  r[2] = p->z[b] - p->z[a];
}

static void test_two_body(void)
{
  double mu = ENG_G * (M1 + M2), vc = sqrt(mu / R0), e = 1 - 0.64;
  double a = R0 / (1 + e), T = 2 * M_PI * sqrt(a * a * a / mu);
  eng_particles p;
  pair(&p, R0, 0, 0.8 * vc);
  eng_config cfg;
  eng_config_default(&cfg);
  cfg.gravity = ENG_GRAVITY_DIRECT;
  /* a soft material, so that the config check (h <= t_c/10) allows h = T/4000: the
   * spheres never touch */
  cfg.mat.k_n = 1e3;
  cfg.mat.k_s = 2.0 / 7.0 * cfg.mat.k_n;
  cfg.h = T / 4000;
  char err[512];
  eng_sim *full = st_new(&cfg, &p), *skip = st_new(&cfg, &p);
  long sync = eng_sim_sync_interval(full), k = (long)(0.7 * 4000 / sync) * sync;
  long skipped = -1;
  eng_status st = eng_depart_skip(skip, (double)k * cfg.h + 0.5 * cfg.h, &skipped, err, sizeof err);
  check(st == ENG_OK && skipped == k, "two-body: skip status %s, %ld steps skipped (want %ld): %s",
        eng_status_name(st), skipped, k, st ? err : "");
  st = eng_sim_run(full, k, NULL, 0, NULL, err, sizeof err);
  if (st) { check_bail("two-body run: %s", err); }
  double rf[3], rs[3];
  rel(eng_sim_particles(full), rf);
  rel(eng_sim_particles(skip), rs);
  double d = sqrt(pow(rf[0] - rs[0], 2) + pow(rf[1] - rs[1], 2) + pow(rf[2] - rs[2], 2));
  check(
      d < 1e-4 * R0,
      "two-body: skip's relative position matches the sim's to %.3g m (%.2g of r0; tolerance 1e-4)",
      d, d / R0);
  /* the straight-line drift the conic replaces */
  double t = (double)k * cfg.h, rl[3] = {R0, 0.8 * vc * t, 0};
  double dl = sqrt(pow(rf[0] - rl[0], 2) + pow(rf[1] - rl[1], 2) + pow(rf[2] - rl[2], 2));
  check(dl > 0.3 * R0,
        "two-body: a straight drift would miss by %.3g m (> 0.3 r0): the test can fail", dl);
  const eng_particles *pf = eng_sim_particles(full), *ps = eng_sim_particles(skip);
  size_t i = st_find(pf, 0), j = st_find(ps, 0);
  double dlr =
      sqrt(pow(pf->x[i] - ps->x[j], 2) + pow(pf->y[i] - ps->y[j], 2) + pow(pf->z[i] - ps->z[j], 2));
  /* the skip drifts the LR at its start velocity -f1 v0; the sim's stays at -f1 r(t) */
  double f1 = M2 / (M1 + M2), ref = f1 * hypot(R0 - rf[0], 0.8 * vc * t - rf[1]);
  check(fabs(dlr - ref) < 1e-2 * ref,
        "two-body: LR position off by its neglected reflex motion only (%.4g m, predicted %.4g m)",
        dlr, ref);
  check(fabs(eng_sim_time(skip) - t) <= 1e-12 * t && eng_sim_step_count(skip) == k,
        "two-body: time %.9g s and step %ld after the skip (want %.9g, %ld)", eng_sim_time(skip),
        eng_sim_step_count(skip), t, k);
  eng_sim_free(full);
  eng_sim_free(skip);
  eng_particles_free(&p);
}

static void test_dumbbell(void)
{
  const double s = 40, rho = 3850, m = 4.0 / 3.0 * M_PI * s * s * s * rho;
  eng_particles p;
  st_alloc(&p, 2);
  for (int k = 0; k < 2; k++) {
    p.x[k] = (k ? 1 : -1) * s * 0.999;
    p.s[k] = s;
    p.m[k] = m;
  }
  eng_config cfg;
  eng_config_default(&cfg);
  cfg.central_pull = 0.01;
  cfg.h = eng_contact_time(&cfg.mat, &p) / 50;
  char err[512];
  eng_sim *sim = st_new(&cfg, &p);
  long sync = eng_sim_sync_interval(sim);
  eng_status st = eng_sim_run(sim, 50 * sync, NULL, 0, NULL, err, sizeof err); /* settle */
  if (st) { check_bail("dumbbell settle: %s", err); }
  /* spin it rigidly about z at 1e-3 rad/s (the sim re-sorts: set by id) */
  eng_particles *q = eng_sim_particles_mut(sim);
  for (size_t i = 0; i < 2; i++) {
    q->vx[i] = -1e-3 * q->y[i];
    q->vy[i] = 1e-3 * q->x[i];
    q->wz[i] = 1e-3;
  }
  st = eng_sim_run(sim, sync, NULL, 0, NULL, err, sizeof err);
  if (st) { check_bail("dumbbell spin: %s", err); }
  const eng_particles *sp = eng_sim_particles(sim);
  double d0 = hypot(hypot(sp->x[1] - sp->x[0], sp->y[1] - sp->y[0]), sp->z[1] - sp->z[0]);
  size_t c0 = eng_sim_contact_count(sim);
  long skipped = 0;
  double t_end = eng_sim_time(sim) + 3e4; /* ~5 turns */
  st = eng_depart_skip(sim, t_end, &skipped, err, sizeof err);
  sp = eng_sim_particles(sim);
  double d1 = hypot(hypot(sp->x[1] - sp->x[0], sp->y[1] - sp->y[0]), sp->z[1] - sp->z[0]);
  check(st == ENG_OK && skipped > 0 && fabs(d1 - d0) <= 1e-9 * d0 &&
            eng_sim_contact_count(sim) == c0 && c0 == 1,
        "dumbbell: skip status %s, %ld steps, separation %.12g -> %.12g m, contacts %zu -> %zu",
        eng_status_name(st), skipped, d0, d1, c0, eng_sim_contact_count(sim));
  eng_sim_reset_max_overlap(sim);
  st = eng_sim_run(sim, 10 * sync, NULL, 0, NULL, err, sizeof err);
  check(st == ENG_OK && eng_sim_contact_count(sim) == 1 && eng_sim_max_overlap(sim) < 0.01,
        "dumbbell: SSDEM runs on after the skip (status %s, %zu contact, max overlap %.3g)",
        eng_status_name(st), eng_sim_contact_count(sim), eng_sim_max_overlap(sim));
  eng_sim_free(sim);
  eng_particles_free(&p);
}

static int clear_of(double r0, double vx, double vy, double t_end)
{
  eng_particles p;
  pair(&p, r0, vx, vy);
  eng_clumps cl;
  char err[256];
  if (eng_clumps_find(&p, ENG_FOF_LINK, &cl, err, sizeof err)) { check_bail("clumps: %s", err); }
  int c = eng_depart_clear(&p, &cl, ENG_G, 0, t_end, NULL);
  eng_clumps_free(&cl);
  eng_particles_free(&p);
  return c;
}

static void test_clear(void)
{
  double mu = ENG_G * (M1 + M2), vesc = sqrt(2 * mu / R0), vc = sqrt(mu / R0);
  /* hyperbola: 1.5 v_esc, mostly radial with a little tangential speed */
  check(clear_of(R0, 1.5 * vesc, 0.1 * vesc, 1e9) == 1, "clear: receding on a hyperbola");
  check(clear_of(R0, -1.5 * vesc, 0.01 * vesc, 1e9) == 0,
        "clear: approaching, periapse inside the reach: blocked");
  check(clear_of(R0, 0, 0.8 * vc, 1e9) == 1,
        "clear: ellipse with periapse 941 m beyond the reach 121 m");
  /* periapse 50 m: from apoapse r0 the tangential speed v with r0 v^2 = 2 mu q/(r0 + q) */
  double q = 50, v = sqrt(2 * mu * q / (R0 * (R0 + q))), a = (R0 + q) / 2;
  double T = 2 * M_PI * sqrt(a * a * a / mu);
  check(clear_of(R0, 0, v, 0.6 * T) == 0,
        "clear: ellipse of periapse 50 m, end after its next periapse: blocked");
  check(clear_of(R0, 0, v, 0.3 * T) == 1,
        "clear: the same ellipse, end before it comes within reach (0.3 T)");
}

static void test_quiet(void)
{
  eng_settle_params par;
  eng_settle_default(&par);
  char err[256];
  for (int which = 0; which < 2; which++) {
    eng_settle s;
    eng_settle_init(&s, &par, err, sizeof err);
    int settled = 0;
    double t_quiet = -1;
    for (double t = 0; t <= 36000; t += 600) {
      double sw = 0.03 * sin(2 * M_PI * t / 36000);
      eng_settle_sample x = {t, 0.97, 0.73 + (which ? sw : 0), 1.65 * (1 + (which ? 0 : sw)),
                             t > 0 ? 0.01 : 1};
      eng_settle_verdict v;
      eng_settle_feed(&s, &x, &v, err, sizeof err);
      settled |= v == ENG_SETTLE_SETTLED;
      if (t_quiet < 0 && eng_settle_quiet(&s)) t_quiet = t;
    }
    if (which == 0)
      check(!settled && t_quiet == par.window,
            "quiet: P swinging 3 %%: settled %d, quiet from t = %g s (want never, %g s)", settled,
            t_quiet, par.window);
    else
      check(!settled && t_quiet < 0,
            "quiet: eps swinging: settled %d, quiet at %g s (want never, never)", settled, t_quiet);
  }
}

int main(void)
{
  check_traps();
  test_two_body();
  test_dumbbell();
  test_clear();
  test_quiet();
  return check_done();
}
