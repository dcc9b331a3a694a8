/* Head-on collision of unequal spheres: m = 1 and 3, radii 1 and 2.
 *
 * Momentum: the pair force enters particle a as +F and b as -F in the same step, so
 * m_a v_a + m_b v_b changes only by rounding, ~1e-16 per kick and particle: over the
 * ~150 kicks here the drift must stay below 1e-13 of the momentum scale m_a |v_a|.
 * Restitution: the normal oscillator only sees the reduced mass mu = m_a m_b/(m_a + m_b),
 * so the derivation of test 1 applies unchanged: e = eps_N (averaged over the step phase
 * as there, within 1 % at h = t_c/50, with t_c from mu). */
#include "tc.h"

static double run(double phase, double *pdrift)
{
  eng_particles p;
  tc_alloc(&p, 2);
  const double ma = 1, mb = 3, ra = 1, rb = 2, va = 1.5, vb = -0.5, k = 1e6, eps = 0.55;
  eng_config cfg;
  eng_config_default(&cfg);
  tc_material_normal_only(&cfg.mat, k, eps);
  double mu = ma * mb / (ma + mb), le = log(eps), tc = sqrt(mu * (M_PI * M_PI + le * le) / k);
  cfg.h = tc / 50;
  double gap = (va - vb) * (10 + phase) * cfg.h;
  p.m[0] = ma;
  p.s[0] = ra;
  p.x[0] = -ra - gap / 2;
  p.vx[0] = va;
  p.m[1] = mb;
  p.s[1] = rb;
  p.x[1] = rb + gap / 2;
  p.vx[1] = vb;
  p.y[0] = p.y[1] = 0.25; /* off the axes: rounding in all components */
  eng_sim *sim = tc_new(&cfg, &p);
  const eng_particles *q = eng_sim_particles(sim);
  double p0 = ma * va + mb * vb, drift = 0;
  for (int s = 0; s < 150; s++) {
    tc_run(sim, 1);
    double pt = q->m[0] * q->vx[0] + q->m[1] * q->vx[1];
    drift = fmax(drift, fabs(pt - p0) / (ma * fabs(va)));
  }
  size_t a = tc_find(q, 0), b = tc_find(q, 1);
  double e = (q->vx[b] - q->vx[a]) / (va - vb);
  *pdrift = fmax(*pdrift, drift);
  eng_sim_free(sim);
  eng_particles_free(&p);
  return e;
}

int main(void)
{
  check_traps();
  double drift = 0, sum = 0;
  enum { NPH = 16 };
  for (int ph = 0; ph < NPH; ph++) sum += run((ph + 0.5) / NPH, &drift) / NPH;
  printf("# <e> = %.6f, momentum drift %.2e\n", sum, drift);
  check(drift < 1e-13, "momentum conserved to round-off (%.2e of m_a v_a)", drift);
  check(fabs(sum / 0.55 - 1) < 0.01, "restitution eps_N = 0.55 within 1 %% (%.6f)", sum);
  return check_done();
}
