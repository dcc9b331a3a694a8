/* Rolling and twisting friction: a sphere (r = 1, m = 1) resting on a
 * fixed sphere 1000x larger, under a uniform g of 1 m/s^2.
 *
 * Static limit. Tilt g by theta from the line of centres: locally the sphere sits on a
 * plane inclined by theta. At rest the forces balance with N = m g cos(theta) and a
 * friction force F = m g sin(theta) along the slope; the torque of F about the centre,
 * F l_p (l_p = r - x/2 ~ r, x = N/k_N = 1e-5 r), must be balanced by the rolling moment.
 * So rest needs F <= mu_S N, i.e. tan(theta) <= mu_S, and F l_p <= M_R,max = mu_R beta Rstar N,
 * i.e. tan(theta) <= mu_R beta Rstar/l_p ~ mu_R beta Rstar/r (Rstar = r R/(r + R) = 0.999 r):
 * rest iff tan(theta) <= min(mu_S, mu_R beta Rstar/r). Above it the sphere rolls (rolling
 * limit smaller) or slides (sliding limit smaller) with an acceleration of order 10 % of
 * the limit times g cos(theta), i.e. moves more than 0.3 r in 10 s; at rest it moves only
 * by the spring stretches (F/k_S, M/k_R: ~1e-5 r). Checked at 0.9 and 1.1 of the limit for
 * beta = 0.3 (limit mu_R beta = 0.315, rolling) and beta = 0.8 (limit mu_S = 0.6, sliding),
 * mu_S = 0.6, mu_R = 1.05: displacement < 1e-3 r at rest, > 0.1 r above.
 * The sphere starts in that static equilibrium, springs loaded (set through
 * eng_sim_restore: S = m g sin(theta)/k_S, theta_R = l_n F/k_R). (The sudden load from
 * unloaded springs, which crept in stick-slip under the earlier slip rule S = 0, is
 * test_contact_slider's; the Coulomb slider holds there too.)
 *
 * Spin. On top (theta = 0) with an initial spin w0 (1 rad/s about x: rolling; 1 rad/s about
 * the normal z: twisting). With mu_R = 1.05, mu_T = 1.3 (beta = 0.5) the moments up to
 * mu_R beta Rstar N and mu_T mu_S beta Rstar N decelerate the spin by ~1 rad/s^2 (I = 0.4): it
 * stops within ~2 s; |w| < 1e-3 w0 after 10 s. With mu_R = mu_T = 0 no moment acts about
 * the normal (the friction torque l_p n x F_T is normal to n), so the twist w_z is kept
 * (to 1e-4: the friction torque acts mostly during the 0.48 s slip phase, while the normal
 * has turned by < 1e-4 rad); the rolling spin is converted by friction into rolling without
 * slipping, conserving the angular momentum about the contact point, I w0 = (I + m r^2) w:
 * w = (2/7) w0 once the slip phase ends (v = mu_S g t = w0 r - 1.5 mu_S g t/0.6 at
 * t = 0.48 s), then kept: at t = 3 s rolling off the top of the big sphere has sped it up by
 * (5/7) g int alpha dt ~ 1e-3 of w r (alpha = distance/R), so within 1 %. */
#include "tc.h"

enum { STEPS_10S = 0 };

static eng_sim *scene(double theta, double beta, double mu_r, double mu_t, double w[3], int loaded)
{
  eng_particles p;
  tc_alloc(&p, 2);
  eng_config cfg;
  eng_config_default(&cfg);
  cfg.mat.k_n = 1e5;
  cfg.mat.k_s = 2.0 / 7.0 * 1e5;
  cfg.mat.mu_s = 0.6;
  cfg.mat.mu_r = mu_r;
  cfg.mat.mu_t = mu_t;
  cfg.mat.beta = beta;
  const double R = 1000, r = 1, m = 1, g = 1;
  p.s[0] = R;
  p.m[0] = 1e12;
  p.fixed[0] = 1;
  p.s[1] = r;
  p.m[1] = m;
  double x_eq = m * g * cos(theta) / cfg.mat.k_n;
  p.z[1] = R + r - x_eq; /* start at the static normal overlap */
  p.wx[1] = w[0];
  p.wy[1] = w[1];
  p.wz[1] = w[2];
  cfg.g[0] = g * sin(theta);
  cfg.g[2] = -g * cos(theta);
  cfg.h = eng_sim_default_h(&cfg.mat, &p);
  eng_sim *sim = tc_new(&cfg, &p);
  if (loaded) {
    /* pair frame a = id 0 (big, below) -> b = id 1: n = +z. F_T (force on a) = k_S S must be
     * +x m g sin(theta) so that b gets the up-slope -x; its torque on b, l_n n x F_T =
     * l_n F y, is balanced by the rolling moment -M_R on b: theta_R = l_n F/k_R y. */
    double d = p.z[1], lp = (R * R - r * r + d * d) / (2 * d), ln = d - lp;
    double F = m * g * sin(theta), b = beta * r * R / (r + R);
    eng_contact_rec rec = {0};
    rec.id_a = 0;
    rec.id_b = 1;
    rec.s[0] = F / cfg.mat.k_s;
    rec.theta_r[1] = ln * F / (cfg.mat.k_n * b * b);
    rec.n_old[2] = 1;
    memset(p.fx, 0, 2 * sizeof(double)); /* in equilibrium: no net force or torque */
    memset(p.fz, 0, 2 * sizeof(double));
    char err[256];
    eng_status st = eng_sim_restore(sim, &p, 0, 0, &rec, 1, err, sizeof err);
    if (st) { check_bail("restore: %s", err); }
  }
  eng_particles_free(&p);
  return sim;
}

static long steps_for(const eng_sim *sim, double t) { return (long)(t / eng_sim_config(sim)->h); }

static void statics(double beta)
{
  double R = 1000, r = 1, rstar = r * R / (r + R);
  double lim = fmin(0.6, 1.05 * beta * rstar / r);
  for (int side = 0; side < 2; side++) {
    double f = side ? 1.1 : 0.9, theta = atan(f * lim), w[3] = {0, 0, 0};
    eng_sim *sim = scene(theta, beta, 1.05, 1.3, w, 1);
    const eng_particles *q = eng_sim_particles(sim);
    size_t b = tc_find(q, 1);
    double x0 = q->x[b], y0 = q->y[b], z0 = q->z[b];
    tc_run(sim, steps_for(sim, 10));
    b = tc_find(q, 1);
    double d = sqrt((q->x[b] - x0) * (q->x[b] - x0) + (q->y[b] - y0) * (q->y[b] - y0) +
                    (q->z[b] - z0) * (q->z[b] - z0));
    printf("# beta %.1f tan(theta) = %.2f x limit %.4f: moved %.3e r in 10 s\n", beta, f, lim, d);
    if (side == 0)
      check(d < 1e-3, "beta %.1f: at rest below the limit (moved %.2e r)", beta, d);
    else
      check(d > 0.1, "beta %.1f: rolls or slides 10 %% above the limit (moved %.2e r)", beta, d);
    eng_sim_free(sim);
  }
}

static void spins(void)
{
  double w[3] = {1, 0, 1};
  eng_sim *sim = scene(0, 0.5, 1.05, 1.3, w, 0);
  const eng_particles *q = eng_sim_particles(sim);
  tc_run(sim, steps_for(sim, 10));
  size_t b = tc_find(q, 1);
  double wn = sqrt(q->wx[b] * q->wx[b] + q->wy[b] * q->wy[b] + q->wz[b] * q->wz[b]);
  check(wn < 1e-3, "mu_R, mu_T > 0: rolling and twisting stop (|w| = %.2e)", wn);
  eng_sim_free(sim);

  sim = scene(0, 0.5, 0, 0, w, 0);
  q = eng_sim_particles(sim);
  tc_run(sim, steps_for(sim, 3));
  b = tc_find(q, 1);
  printf("# mu_R = mu_T = 0: w = (%.6f, %.6f, %.9f)\n", q->wx[b], q->wy[b], q->wz[b]);
  check(fabs(q->wz[b] - 1) < 1e-4, "mu_T = 0: twist spin kept (w_z = %.9f)", q->wz[b]);
  check(fabs(q->wx[b] / (2.0 / 7.0) - 1) < 0.01,
        "mu_R = 0: rolling spin kept at 2/7 w0 after the slip phase (w_x = %.5f)", q->wx[b]);
  eng_sim_free(sim);
}

int main(void)
{
  check_traps();
  (void)STEPS_10S;
  statics(0.3);
  statics(0.8);
  spins();
  return check_done();
}
