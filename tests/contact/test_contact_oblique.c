/* Oblique collisions with friction.
 *
 * A) Sliding throughout. A sphere (r = 1, m = 1) hits a fixed sphere 1000x larger (locally
 * a plane, normal fixed to 1e-5 rad during the contact) with v = (3, 0, -1). The contact
 * point keeps sliding when the friction impulse cannot stop its tangential motion:
 * Delta u_t = (1 + m r^2/I) mu_S J_n/m = 3.5 mu_S (1 + e) v_n = 1.33 < 3 (mu_S = 0.2,
 * e = 0.9). Then F_T = mu_S F_c at every step, F_c = max(0, k_N x - C_N x') the
 * compressive normal force (the slider holds at its limit; here the dashpot alone also
 * exceeds it: eps_S = 0.1 gives C_S ~ 630 N s/m, C_S |u_t| > 1000 N > mu_S max F_c ~ 200 N,
 * so the spring stays at 0), so J_t = mu_S int F_c dt. The normal impulse is int F_N dt;
 * the two differ by the tension phase at the end of the contact (the dashpot pulls when
 * C_N |x'| > k_N x, F_c = 0 there): for a damped oscillator that phase carries a fraction
 * 2 (g/w0)^2 e/(1 + e) = 0.1 % of J_n at eps_N = 0.9 (g/w0 = 0.0335), so
 * J_t/J_n = mu_S (1 + 0.1 %). Tolerance 2 %. (Before the limits used |F_N|, the
 * tension phase counted with its sign reversed: 1 + 0.2 %.)
 * B) Sticking. With v = (0.3, 0, -1), eps_S = 0.9 and mu_S = 10 the tangential spring holds
 * the contact point. The stuck contact point is a tangential oscillator of effective mass
 * m/(1 + m r^2/I) = m/3.5 on k_S = (2/7) k_N, i.e. of frequency sqrt(k_N/m), the same as
 * the normal one: over the contact's half period its tangential velocity reverses,
 * u_t' = -exp(-pi g_t/w) u_t, where the dashpot C_S (built on the reduced mass m) gives
 * g_t/w = 3.5 sqrt(2/7) |ln eps_S| / sqrt(pi^2 + ln^2 eps_S) = 0.0625: u_t' = -0.82 u_t.
 * A sliding contact can only slow it (u_t' > 0, case A). So sticking is checked as
 * u_t' < -u_t/2 and u_t' > -u_t, case A as u_t' > 0. Rolling resistance is off (beta = 0)
 * in A and B, since the derivation assumes a freely turning sphere. (The slider does act in
 * the first and last steps, where |F_N| -> 0, so a "never slips" check would be false.)
 * C) Angular momentum. Two free unequal spheres with spins, off-centre impact, full model
 * (rolling and twisting on): pair forces are equal and opposite, torques l_p n x F_T and
 * l_n n x F_T plus +-M make sum (r x F) + tau = 0 exactly in exact arithmetic (l_p + l_n =
 * d), and a kick at fixed positions or a drift at fixed velocities leaves L unchanged, so
 * L about the centre of mass is conserved to rounding: 1e-12 relative. */
#include "tc.h"

/* returns the contact point's tangential velocity (x) after the collision */
static double impulse(double mu_s, double vx, double eps_s, double *jn, double *jt)
{
  eng_particles p;
  tc_alloc(&p, 2);
  eng_config cfg;
  eng_config_default(&cfg);
  eng_material_default(&cfg.mat);
  cfg.mat.k_n = 1e6;
  cfg.mat.k_s = 2.0 / 7.0 * 1e6;
  cfg.mat.eps_n = 0.9;
  cfg.mat.eps_s = eps_s;
  cfg.mat.mu_s = mu_s;
  cfg.mat.beta = 0; /* no rolling resistance: the derivation of B assumes a free spin */
  const double R = 1000, r = 1, m = 1;
  p.s[0] = R;
  p.m[0] = 1e9;
  p.fixed[0] = 1;
  p.s[1] = r;
  p.m[1] = m;
  cfg.h = eng_sim_default_h(&cfg.mat, &p);
  p.z[1] = R + r + 10.5 * cfg.h;
  p.vx[1] = vx;
  p.vz[1] = -1;
  eng_sim *sim = tc_new(&cfg, &p);
  tc_run(sim, 600); /* 20 steps of approach, ~31 in contact */
  const eng_particles *q = eng_sim_particles(sim);
  size_t b = tc_find(q, 1);
  *jn = m * (q->vz[b] + 1);
  *jt = m * hypot(q->vx[b] - vx, q->vy[b]);
  double ut = q->vx[b] - r * q->wy[b]; /* v + w x (-r z), x component */
  eng_sim_free(sim);
  eng_particles_free(&p);
  return ut;
}

static void angmom(void)
{
  eng_particles p;
  tc_alloc(&p, 2);
  eng_config cfg;
  eng_config_default(&cfg);
  cfg.mat.k_n = 1e6;
  cfg.mat.k_s = 2.0 / 7.0 * 1e6;
  cfg.mat.mu_s = 0.5;
  cfg.mat.beta = 0.5;
  p.s[0] = 1;
  p.m[0] = 1;
  p.s[1] = 1.5;
  p.m[1] = 2;
  p.x[0] = -1.2;
  p.y[0] = 0.3;
  p.z[0] = 0.1;
  p.x[1] = 1.25;
  p.y[1] = -0.4;
  p.z[1] = 0.2;
  p.vx[0] = 1;
  p.vy[0] = 0.2;
  p.vx[1] = -0.4;
  p.vz[1] = 0.1;
  p.wx[0] = 3;
  p.wy[0] = -2;
  p.wz[0] = 5;
  p.wx[1] = -1;
  p.wy[1] = 4;
  p.wz[1] = -2;
  cfg.h = eng_sim_default_h(&cfg.mat, &p);
  eng_sim *sim = tc_new(&cfg, &p);
  eng_energy e0, e;
  eng_sim_energy(sim, &e0);
  double L0 =
      sqrt(e0.l_com[0] * e0.l_com[0] + e0.l_com[1] * e0.l_com[1] + e0.l_com[2] * e0.l_com[2]);
  double worst = 0;
  size_t maxc = 0;
  for (int s = 0; s < 2000; s++) {
    tc_run(sim, 1);
    eng_sim_energy(sim, &e);
    if (e.contacts > maxc) maxc = e.contacts;
    double d = 0;
    for (int a = 0; a < 3; a++) d += (e.l_com[a] - e0.l_com[a]) * (e.l_com[a] - e0.l_com[a]);
    worst = fmax(worst, sqrt(d) / L0);
  }
  check(maxc == 1, "C: the spheres collided");
  check(worst < 1e-12, "C: angular momentum about the centre of mass conserved (%.2e)", worst);
  eng_sim_free(sim);
  eng_particles_free(&p);
}

int main(void)
{
  check_traps();
  double jn, jt;
  double ua = impulse(0.2, 3, 0.1, &jn, &jt);
  printf("# A: J_n = %.6f, J_t = %.6f, J_t/J_n = %.6f, u_t after %.4f\n", jn, jt, jt / jn, ua);
  check(jn > 1.8 && jn < 2.0, "A: normal impulse (1 + e) m v_n ~ 1.9 (%.4f)", jn);
  check(fabs(jt / jn / 0.2 - 1) < 0.02, "A: sliding J_t = mu_S J_n within 2 %%");
  check(ua > 0, "A: sliding contact point not reversed");
  double ub = impulse(10, 0.3, 0.9, &jn, &jt);
  printf("# B: u_t before 0.3, after %.4f; J_t/J_n = %.4f\n", ub, jt / jn);
  check(ub < -0.15 && ub > -0.3, "B: sticking contact point reverses its tangential velocity");
  angmom();
  return check_done();
}
