/* Paper-scale spheres at rest (r = 40 m, m = 1.03e9 kg, k_N = 3.9e9 N/m, full model): the
 * unused branches of the sliders must stay finite with traps on. A fresh rolling spring
 * has theta_R = 0 while M_R,max ~ 1e10 N m; the SIMD kernel evaluates every branch, and a
 * division by a 1e-300 floor there overflowed (found by the gravity cold-collapse test).
 * Scene: 17 spheres in a row on the x axis (so w_r = 0 and theta_R stays exactly 0),
 * pressed together by a central pull c = 1 m/s^2; 16 contacts fill two SIMD lanes groups.
 * Statics: the contact between the central sphere and its neighbour carries the pull of
 * the 8 spheres beyond it, 8 m c, so its overlap settles to x = 8 m c / k_N = 2.1 m (a
 * spring-dashpot settles to its static deflection); checked to 10 % after 6000 steps
 * (eps = 0.55 removes 45 % of the oscillation amplitude per half period; ~20 periods of
 * the slowest chain mode fit in 180 s). */
#include "tc.h"

int main(void)
{
  check_traps();
  enum { N = 17 };
  eng_particles p;
  tc_alloc(&p, N);
  const double r = 40, m = 4.0 / 3.0 * M_PI * r * r * r * 3850, c = 1;
  for (int a = 0; a < N; a++) {
    p.s[a] = r;
    p.m[a] = m;
    p.x[a] = 2 * r * (a - N / 2);
  }
  eng_config cfg;
  eng_config_default(&cfg);
  cfg.central_pull = c;
  cfg.h = 0.03;
  eng_sim *sim = tc_new(&cfg, &p);
  tc_run(sim, 6000);
  const eng_particles *q = eng_sim_particles(sim);
  size_t a = tc_find(q, N / 2), b = tc_find(q, N / 2 + 1);
  double x = 2 * r - fabs(q->x[b] - q->x[a]), want = 8 * m * c / cfg.mat.k_n;
  printf("# central overlap %.6e m, static %.6e m, contacts %zu\n", x, want,
         eng_sim_contact_count(sim));
  check(eng_sim_contact_count(sim) == N - 1, "all 16 contacts closed");
  check(fabs(x / want - 1) < 0.1, "static overlap 8 m c / k_N reached");
  eng_sim_free(sim);
  eng_particles_free(&p);
  return check_done();
}
