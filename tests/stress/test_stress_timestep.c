/* Time-step stability and the configuration check's t_c/10 rule.
 * 1. Leapfrog (kick-drift-kick) on a linear oscillator x'' = -w^2 x has the step
 *    map's eigenvalues lambda^2 - (2 - w^2 h^2) lambda + 1 = 0: |lambda| = 1 for w h <= 2,
 *    and for w h = 2.1 |lambda| = 1.88 per step. Two spheres (m = 1 kg, s = 1 m, eps_n = 1:
 *    no damping) held in contact by the central pull oscillate about their static overlap
 *    with w^2 = k_N/mu, mu = m/2, so the contact is a linear oscillator and
 *    t_c = pi/w. At w h = 1.9 (h = 0.60 t_c) the oscillation stays bounded: leapfrog's
 *    modified energy bounds the amplitude by 1/sqrt(1 - (w h/2)^2) = 3.2 times the
 *    initial one (checked: < 5x over 2000 steps); at w h = 2.1 (h = 0.67 t_c) it grows as
 *    1.88^n while in contact until the spheres fly apart (amplitude > 1e3 x within 2000
 *    steps; the overlap guard need not fire, the contacts are brief), and with a speed
 *    bound v_max = 1 m/s (initial speeds 7e-5 m/s; the growth is 1.88 per step only until
 *    the amplitude passes the static overlap, then each bounce adds energy) the guard
 *    stops the run within the 2000 steps over which w h = 1.9 stays at 3.2x. Both h are far above t_c/10,
 *    which eng_sim_new refuses, so the sim is created with masses 100 x larger (t_c 10 x
 *    longer) and the masses are then set to 1 kg between runs (allowed by eng_sim.h; the
 *    damping and inverse masses are derived from them at the next run; the stored force,
 *    used by the next opening kick, is set to the 1 kg value, zero at equilibrium).
 * 2. eng_config_check for the paper's particles (s = 40 m, 3.85 g/cm^3) at k_N = 3.9e9 and
 *    10x stiffer: h = t_c/10 passes, h = t_c/10 (1 + 1e-9) is ENG_ERR_TIMESTEP with a
 *    message giving h and t_c/10. The measured blow-up boundaries (tools/bench.sh
 *    stability) lie at 0.50 - 0.60 t_c, all refused. */
#include "st.h"

static eng_status oscillate(double wh, double v_max, double *growth, long *steps)
{
  eng_particles p;
  st_alloc(&p, 2);
  const double c = 1.0, k = 1e4;
  for (int i = 0; i < 2; i++) p.m[i] = 100;
  eng_config cfg;
  eng_config_default(&cfg);
  cfg.mat.k_n = k;
  cfg.mat.k_s = 2.0 / 7.0 * k;
  cfg.mat.eps_n = 1;
  cfg.central_pull = c;
  cfg.v_max = v_max;
  double w = sqrt(k / 0.5);
  cfg.h = wh / w;
  /* static overlap x_s = m c/k for m = 1; start there with a relative-velocity kick
   * giving amplitude A = 0.01 x_s */
  double xs = c / k, A = 0.01 * xs;
  p.x[0] = -(1 - xs / 2);
  p.x[1] = 1 - xs / 2;
  p.vx[0] = -A * w / 2;
  p.vx[1] = A * w / 2;
  eng_sim *sim = st_new(&cfg, &p);
  eng_particles *q = eng_sim_particles_mut(sim);
  /* the stored forces are those of the 100 kg spheres; at the 1 kg static overlap the
   * contact force k x_s balances the pull m c exactly, so the force on each is zero */
  for (int i = 0; i < 2; i++) {
    q->m[i] = 1;
    q->fx[i] = q->fy[i] = q->fz[i] = 0;
  }
  char err[512];
  double maxdev = 0;
  eng_status st = ENG_OK;
  long n = 0;
  for (; n < 2000 && st == ENG_OK; n++) {
    st = eng_sim_run(sim, 1, NULL, 0, NULL, err, sizeof err);
    const eng_particles *r = eng_sim_particles(sim);
    double ov = 2 - fabs(r->x[1] - r->x[0]);
    if (st == ENG_OK) maxdev = fmax(maxdev, fabs(ov - xs));
  }
  *growth = maxdev / A;
  *steps = n;
  eng_sim_free(sim);
  eng_particles_free(&p);
  return st;
}

int main(void)
{
  check_traps();
  double g;
  long n;
  eng_status st = oscillate(1.9, 0, &g, &n);
  check(st == ENG_OK && g < 5, "w h = 1.9: %s after %ld steps, amplitude %.3g x initial (< 5)",
        eng_status_name(st), n, g);
  st = oscillate(2.1, 0, &g, &n);
  check(st == ENG_ERR_NUMERICAL || g > 1e3,
        "w h = 2.1: %s after %ld steps, amplitude %.3g x initial (blown up: guard or > 1e3)",
        eng_status_name(st), n, g);

  st = oscillate(2.1, 1.0, &g, &n);
  check(st == ENG_ERR_NUMERICAL && n < 2000,
        "w h = 2.1 with v_max = 1 m/s: %s after %ld steps (guard within 2000)", eng_status_name(st),
        n);

  const double kn[2] = {3.9e9, 3.9e10};
  for (int a = 0; a < 2; a++) {
    eng_particles p;
    st_alloc(&p, 2);
    for (int i = 0; i < 2; i++) {
      p.s[i] = 40;
      p.m[i] = 4.0 / 3.0 * M_PI * 40 * 40 * 40 * 3850;
    }
    p.x[1] = 100;
    eng_config cfg;
    eng_config_default(&cfg);
    cfg.mat.k_n = kn[a];
    cfg.mat.k_s = 2.0 / 7.0 * kn[a];
    double tc = eng_contact_time(&cfg.mat, &p);
    char err[512] = "";
    cfg.h = tc / 10;
    eng_status s1 = eng_config_check(&cfg, &p, err, sizeof err);
    cfg.h = tc / 10 * (1 + 1e-9);
    eng_status s2 = eng_config_check(&cfg, &p, err, sizeof err);
    char want[64];
    snprintf(want, sizeof want, "%.3g s", tc / 10);
    check(s1 == ENG_OK && s2 == ENG_ERR_TIMESTEP && strstr(err, "t_contact/10") &&
              strstr(err, want),
          "k_N = %.2g: h = t_c/10 = %.4g s accepted, just above refused: %s", kn[a], tc / 10, err);
    eng_particles_free(&p);
  }
  return check_done();
}
