/* Head-on collision of two equal spheres.
 *
 * Oracle (docs/design.md section 7): the overlap x obeys mu x'' + C_N x' + k_N x = 0 with
 * x(0) = 0, x'(0) = v0 (mu = m/2). Its solution x = (v0/w) e^{-g t} sin(w t), g = C_N/(2 mu),
 * w = sqrt(k_N/mu - g^2), returns to x = 0 at t_c = pi/w with x' = -v0 e^{-g pi/w}. With
 * C_N = -2 ln(eps) sqrt(k_N mu/(pi^2 + ln^2 eps)) one finds g pi/w = -ln eps, so the
 * restitution is exactly eps and t_c = sqrt(mu (pi^2 + ln^2 eps)/k_N).
 * End-of-contact rule assumed by this oracle: the contact ends when the overlap returns to
 * zero (the dashpot may pull, F_N is not clipped at zero), which is the engine's rule.
 *
 * Measurement: the contact start and end are the zero crossings of the overlap, found by
 * linear interpolation between steps; restitution from the velocities after the contact
 * (no forces act then).
 *
 * Phase: a single collision carries an O(h) error that depends on where inside a step the
 * overlap returns to zero. Near the end the dashpot pulls (tension up to C_N e v_rel), and
 * the last in-contact evaluation applies it for a whole step h whatever the fraction of
 * that step really spent in contact: at most one step of tension, i.e. a relative error
 * C_N e v_rel h / (mu e v_rel) = 2 gamma h (4.6 % for eps = 0.1 at t_c/50; 0.4 % for
 * eps = 0.9). Every single collision is checked against that bound (+10 % for the O(h^2)
 * rest, + 1e-3 absolute). The tolerances (1 % on eps, 2 % on t_c at h = t_c/50)
 * are checked on the average over NPHASE collisions whose onsets are spread uniformly
 * over a step, where the phase error averages out; that average must shrink with every
 * halving of h. The duration error is O(h^2) and changes sign near t_c/50 for some eps,
 * so it is checked to fall at least 4x from t_c/25 to t_c/200 (second order gives 64x). */
#include "tc.h"

typedef struct {
  double e, tc;
} result;

static result collide(double eps, double h_frac, double phase)
{
  eng_particles p;
  tc_alloc(&p, 2);
  const double r = 1, m = 1, v0 = 1, k = 1e6;
  eng_config cfg;
  eng_config_default(&cfg);
  tc_material_normal_only(&cfg.mat, k, eps);
  double le = log(eps), tc = sqrt(0.5 * m * (M_PI * M_PI + le * le) / k);
  cfg.h = tc * h_frac;
  /* surfaces meet at step 10 + phase */
  double gap = 2 * v0 * (10 + phase) * cfg.h;
  for (int a = 0; a < 2; a++) {
    p.m[a] = m;
    p.s[a] = r;
    p.x[a] = (a ? 1 : -1) * (r + 0.5 * gap);
    p.vx[a] = (a ? -1 : 1) * v0;
  }
  eng_sim *sim = tc_new(&cfg, &p);
  const eng_particles *q = eng_sim_particles(sim);
  double t_prev = 0, x_prev = -gap, t_in = -1, t_out = -1;
  for (long s = 0; s < 100000 && t_out < 0; s++) {
    tc_run(sim, 1);
    double d = fabs(q->x[1] - q->x[0]), x = 2 * r - d, t = eng_sim_time(sim);
    if (t_in < 0 && x > 0) t_in = t_prev + (t - t_prev) * (-x_prev) / (x - x_prev);
    if (t_in >= 0 && x <= 0 && x_prev > 0) t_out = t_prev + (t - t_prev) * x_prev / (x_prev - x);
    t_prev = t;
    x_prev = x;
  }
  tc_run(sim, 5);
  size_t a = tc_find(q, 0), b = tc_find(q, 1);
  result res = {(q->vx[b] - q->vx[a]) / (2 * v0), (t_out - t_in) / tc};
  eng_sim_free(sim);
  eng_particles_free(&p);
  return res;
}

enum { NPHASE = 16 };

int main(void)
{
  check_traps();
  const double eps[3] = {0.1, 0.55, 0.9};
  const double frac[4] = {1.0 / 25, 1.0 / 50, 1.0 / 100, 1.0 / 200};
  for (int k = 0; k < 3; k++) {
    double ee[4], et[4], le = log(eps[k]), gw = -le / M_PI;
    for (int f = 0; f < 4; f++) {
      double se = 0, st = 0, worst = 0;
      for (int ph = 0; ph < NPHASE; ph++) {
        result r = collide(eps[k], frac[f], (ph + 0.5) / NPHASE);
        se += r.e / NPHASE;
        st += r.tc / NPHASE;
        worst = fmax(worst, fabs(r.e / eps[k] - 1));
      }
      ee[f] = fabs(se / eps[k] - 1);
      et[f] = fabs(st - 1);
      /* 2 gamma h = 2 (gamma/omega_d) pi h/t_c */
      double bound = 2 * gw * M_PI * frac[f];
      printf("# eps %.2f h = t_c/%.0f: <e> = %.6f (rel err %.2e), worst single %.2e "
             "(bound 2 gamma h = %.2e), <duration>/t_c = %.6f\n",
             eps[k], 1 / frac[f], se, ee[f], worst, bound, st);
      check(worst <= 1.1 * bound + 1e-3,
            "eps %.2f h = t_c/%.0f: every single collision within the phase bound", eps[k],
            1 / frac[f]);
    }
    check(ee[1] < 0.01, "eps %.2f: restitution within 1 %% at h = t_c/50 (%.2e)", eps[k], ee[1]);
    check(et[1] < 0.02, "eps %.2f: duration within 2 %% at h = t_c/50 (%.2e)", eps[k], et[1]);
    for (int f = 1; f < 4; f++) {
      check(ee[f] < ee[f - 1], "eps %.2f: restitution error shrinks t_c/%.0f -> t_c/%.0f", eps[k],
            1 / frac[f - 1], 1 / frac[f]);
      check(et[f] < 0.02, "eps %.2f: duration within 2 %% at t_c/%.0f", eps[k], 1 / frac[f]);
    }
    check(et[3] < et[0] / 4,
          "eps %.2f: duration error falls >= 4x from t_c/25 to t_c/200 "
          "(%.2e -> %.2e)",
          eps[k], et[0], et[3]);
  }
  return check_done();
}
