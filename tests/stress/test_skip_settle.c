/* The settled end criterion (engine/skip_settle.c) on synthetic sequences, one sample every
 * dt = 600 s, window W = 7200 s, tolerances 0.002, ke_frac 0.1.
 * - Constant values, ke dropping from its peak 1 to 0.05 at once: the first verdict
 *   SETTLED comes exactly when the samples first reach back a whole window, t = W.
 * - Decaying oscillation eps = 0.3 + A e^(-t/tau) cos(2 pi t/1800), A = 0.05,
 *   tau = 3600 s: sampled at phases 0, 2pi/3, 4pi/3 (cos 1, -1/2, -1/2) every period is in
 *   the window, so its range is at least 1.5 A e^(-t/tau): not settled before
 *   t_lo = tau ln(1.5 A/tol); the range is at most 2 A e^(-(t - W)/tau): settled by
 *   t_hi = W + tau ln(2 A/tol) + dt (one sample late at most).
 * - Step change at t_s = 19800 s (a sample time) of m, eps or p (each in turn) by 0.05, with the internal
 *   KE held at its peak before (so nothing settles before the step) and decaying after
 *   as e^(-(t - t_s)/1000 s): settled exactly at t_s + W, the first time the window
 *   starts at a post-step sample (the KE has decayed below 0.1 by t_s + 2303 s < t_s + W).
 * - t_min holds the verdict back; t_max gives TIMEOUT for a never-decaying oscillation;
 *   undecayed KE blocks SETTLED unless ke_floor is above it; bad samples and parameters
 *   are refused naming the field.
 * - eng_settle_internal_ke: two equal spheres at +-10 m on x spinning rigidly about z
 *   (w = 0.01 rad/s, spheres spinning with w too) have none (|ke| below 1e-12 of the
 *   rotational energy w.L/2: round-off); adding a breathing motion +-u along x (no change
 *   of L) gives exactly 2 (m u^2/2) = m u^2 (to 1e-12 relative). */
#include "st.h"

static eng_settle_params base(void)
{
  eng_settle_params p;
  eng_settle_default(&p);
  p.window = 7200;
  p.tol_m = p.tol_eps = p.tol_p = 0.002;
  p.ke_frac = 0.1;
  return p;
}

/* Feeds gen(t) every 600 s from t = 0 to t_end; returns the first time of `want` (or -1)
 * and fails the check if another non-RUNNING verdict comes first. */
typedef void (*gen_fn)(double t, eng_settle_sample *x, const void *u);

static double first(const eng_settle_params *par, gen_fn gen, const void *u, double t_end,
                    eng_settle_verdict want)
{
  eng_settle s;
  char err[256];
  if (eng_settle_init(&s, par, err, sizeof err)) { check_bail("init: %s", err); }
  for (double t = 0; t <= t_end; t += 600) {
    eng_settle_sample x;
    gen(t, &x, u);
    eng_settle_verdict v;
    if (eng_settle_feed(&s, &x, &v, err, sizeof err)) { check_bail("feed: %s", err); }
    if (v == want) return t;
    if (v != ENG_SETTLE_RUNNING) return -2;
  }
  return -1;
}

static void g_const(double t, eng_settle_sample *x, const void *u)
{
  (void)u;
  *x = (eng_settle_sample){t, 0.9, 0.2, 1.1, t == 0 ? 1.0 : 0.05};
}

static void g_osc(double t, eng_settle_sample *x, const void *u)
{
  double tau = *(const double *)u;
  double env = isinf(tau) ? 0.05 : 0.05 * exp(-t / tau);
  *x = (eng_settle_sample){t, 1.0, 0.3 + env * cos(2 * M_PI * t / 1800), 1.0, t == 0 ? 1.0 : 0.01};
}

static void g_step(double t, eng_settle_sample *x, const void *u)
{
  int which = *(const int *)u;
  double ts = 19800, d = t >= ts ? 0.05 : 0.0;
  *x = (eng_settle_sample){t, 1.0 - (which == 0 ? d : 0), 0.1 + (which == 1 ? d : 0),
                           1.2 + (which == 2 ? d : 0), t < ts ? 1.0 : 2.0 * exp(-(t - ts) / 1000)};
}

static void g_hot(double t, eng_settle_sample *x, const void *u)
{
  (void)u;
  *x = (eng_settle_sample){t, 1.0, 0.1, 1.0, 5.0};
}

int main(void)
{
  check_traps();
  eng_settle_params par = base();
  double t = first(&par, g_const, NULL, 50000, ENG_SETTLE_SETTLED);
  check(t == 7200, "constant: settled at t = %g s (W = 7200)", t);
  par.t_min = 12345;
  t = first(&par, g_const, NULL, 50000, ENG_SETTLE_SETTLED);
  check(t == 12600, "constant with t_min = 12345 s: settled at %g s (first sample after: 12600)",
        t);

  par = base();
  double tau = 3600;
  t = first(&par, g_osc, &tau, 100000, ENG_SETTLE_SETTLED);
  double t_lo = tau * log(1.5 * 0.05 / 0.002), t_hi = 7200 + tau * log(2 * 0.05 / 0.002) + 600;
  check(t >= t_lo && t <= t_hi, "decaying oscillation: settled at %g s, in [%.0f, %.0f]", t, t_lo,
        t_hi);
  par.tol_eps = 0.02; /* ten times looser: settles earlier by tau ln 10 at most... or the window */
  double t2 = first(&par, g_osc, &tau, 100000, ENG_SETTLE_SETTLED);
  check(t2 > 0 && t2 < t, "looser tolerance settles earlier (%g s < %g s)", t2, t);

  for (int which = 0; which < 3; which++) {
    par = base();
    t = first(&par, g_step, &which, 100000, ENG_SETTLE_SETTLED);
    check(t == 27000, "step in %s at 19800 s: settled at %g s (19800 + W = 27000)",
          which == 0   ? "M_lr/M0"
          : which == 1 ? "eps_lr"
                       : "P_lr/P0",
          t);
  }

  par = base();
  par.t_max = 30000;
  double inf = INFINITY;
  t = first(&par, g_osc, &inf, 100000, ENG_SETTLE_TIMEOUT);
  check(t == 30000, "undamped oscillation, t_max = 30000 s: TIMEOUT at %g s, never settled", t);

  par = base();
  t = first(&par, g_hot, NULL, 50000, ENG_SETTLE_SETTLED);
  check(t == -1, "constant values but undecayed KE: never settled (%g)", t);
  par.ke_floor = 10;
  t = first(&par, g_hot, NULL, 50000, ENG_SETTLE_SETTLED);
  check(t == 7200, "... unless below ke_floor = 10 J: settled at %g s", t);

  /* internal kinetic energy */
  {
    eng_particles q;
    st_alloc(&q, 2);
    double w = 0.01, u = 0.003;
    for (int i = 0; i < 2; i++) {
      double sg = i ? -1 : 1;
      q.x[i] = 10 * sg;
      q.s[i] = 2;
      q.m[i] = 5;
      q.vy[i] = w * q.x[i];
      q.wz[i] = w;
    }
    eng_analysis_params ap;
    eng_analysis_default(&ap);
    eng_shape sh;
    char e2[256];
    eng_shape_compute(&q, NULL, 2, &ap, &sh, e2, sizeof e2);
    double erot = 0.5 * (sh.w[0] * sh.L[0] + sh.w[1] * sh.L[1] + sh.w[2] * sh.L[2]);
    double k0 = eng_settle_internal_ke(&q, NULL, 2, &sh);
    check(erot > 0 && k0 < 1e-12 * erot, "rigid rotation: internal ke %.3g J (rotation %.3g J)", k0,
          erot);
    q.vx[0] = u;
    q.vx[1] = -u;
    eng_shape_compute(&q, NULL, 2, &ap, &sh, e2, sizeof e2);
    double k1 = eng_settle_internal_ke(&q, NULL, 2, &sh);
    check(fabs(k1 / (5 * u * u) - 1) < 1e-12, "breathing +-u: internal ke %.6g J (m u^2 = %.6g J)",
          k1, 5 * u * u);
    eng_particles_free(&q);
  }

  /* refusals */
  eng_settle s;
  char err[256] = "";
  par = base();
  eng_settle_init(&s, &par, err, sizeof err);
  eng_settle_verdict v;
  eng_settle_sample x = {100, 1, 0.1, 1, 0};
  eng_settle_feed(&s, &x, &v, err, sizeof err);
  eng_status st = eng_settle_feed(&s, &x, &v, err, sizeof err);
  check(st == ENG_ERR_CONFIG && strstr(err, "must increase"), "repeated time refused: %s", err);
  x.t = 200;
  x.eps = NAN;
  fedisableexcept(FE_INVALID);
  st = eng_settle_feed(&s, &x, &v, err, sizeof err);
  check(st == ENG_ERR_CONFIG && strstr(err, "eps"), "NaN eps refused: %s", err);
  check_traps();
  par.window = -1;
  st = eng_settle_init(&s, &par, err, sizeof err);
  check(st == ENG_ERR_CONFIG && strstr(err, "settle.window"), "negative window refused: %s", err);
  par = base();
  par.t_min = 10;
  par.t_max = 5;
  st = eng_settle_init(&s, &par, err, sizeof err);
  check(st == ENG_ERR_CONFIG && strstr(err, "settle.t_max"), "t_max < t_min refused: %s", err);
  return check_done();
}
