/* Elastic gas: 1000 spheres (r = 1, m = 1, eps = 1, no friction) around
 * a fixed central sphere (r = 10) under a central pull of 0.05 m/s^2 (potential m c |r|;
 * the fixed sphere keeps everyone off the origin, where the pull is not smooth). The total
 * energy (kinetic + contact springs + pull potential) is conserved by the dynamics.
 * Leapfrog is second order: its energy error is bounded (no drift for a Hamiltonian
 * system) and scales as h^2, so halving h must shrink it about 4x. The gas is chaotic, so
 * the two runs follow different collisions. The error (E - E0)/E0 is sampled at the same
 * times in both runs and split into its fluctuation about a moving average over ~1.7 s
 * (the bounded modified-energy term of the contacts in progress, a self-averaging sum
 * over ~hundreds of contacts) and the moving average (what finished collisions leave
 * behind: a random walk of rare large terms, whose ratio between two chaotic runs is not a
 * stable statistic; printed, not checked). The fluctuation ratio is checked within
 * [3, 5.5] (4 for a second-order method; the band covers the spread of collision phases). Default suite: 3000 steps at h = t_c/20 against
 * 6000 at h/2; the slow suite (-DGAS_LONG) runs 1e5 steps. Bounded: the
 * largest error stays below 1e-3 (each collision leaves an O((w h)^2) ~ 1e-3 residual of
 * its own energy, of random sign, and one collision carries ~1e-3 of the total). */
#include "tc.h"

#ifdef GAS_LONG
enum { NSTEP = 100000 };
#else
enum { NSTEP = 3000 };
#endif

/* Samples (E - E0)/E0 at the same physical times for both step sizes (every `every`
 * steps), then splits it into the fluctuation about a centred moving average over
 * 2 W + 1 samples (~1.7 s, many contact durations: the bounded in-contact term of the
 * leapfrog's modified energy, O(h^2)) and that average itself (the slow accumulation of
 * what each collision leaves behind). */
enum { W = 25 };
static void stats(double frac, long nstep, long every, double *rms, double *fluct, double *drift,
                  double *emax)
{
  const size_t n = 1001;
  eng_particles p;
  tc_alloc(&p, n);
  tc_rng_state = 7;
  p.s[0] = 10;
  p.m[0] = 1;
  p.fixed[0] = 1;
  for (size_t i = 1; i < n; i++) {
    int bad;
    do {
      double r = 11 + 14 * tc_uniform(), ct = 2 * tc_uniform() - 1, ph = 2 * M_PI * tc_uniform();
      double st = sqrt(1 - ct * ct);
      p.x[i] = r * st * cos(ph);
      p.y[i] = r * st * sin(ph);
      p.z[i] = r * ct;
      bad = 0;
      for (size_t j = 1; j < i; j++) {
        double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
        bad |= dx * dx + dy * dy + dz * dz < 4;
      }
    } while (bad);
    p.s[i] = 1;
    p.m[i] = 1;
    p.vx[i] = tc_uniform() - 0.5;
    p.vy[i] = tc_uniform() - 0.5;
    p.vz[i] = tc_uniform() - 0.5;
  }
  eng_config cfg;
  eng_config_default(&cfg);
  tc_material_normal_only(&cfg.mat, 1e3, 1.0);
  cfg.central_pull = 0.05;
  cfg.h = eng_contact_time(&cfg.mat, &p) * frac;
  eng_sim *sim = tc_new(&cfg, &p);
  eng_energy e;
  eng_sim_energy(sim, &e);
  double e0 = e.total, s = 0, mx = 0;
  long ns = nstep / every;
  double *d = malloc((size_t)ns * sizeof *d);
  for (long k = 0; k < ns; k++) {
    tc_run(sim, every);
    eng_sim_energy(sim, &e);
    d[k] = (e.total - e0) / e0;
    s += d[k] * d[k];
    mx = fmax(mx, fabs(d[k]));
  }
  double sf = 0, sd = 0;
  long nf = 0;
  for (long k = W; k + W < ns; k++) {
    double avg = 0;
    for (long q = k - W; q <= k + W; q++) avg += d[q];
    avg /= 2 * W + 1;
    sf += (d[k] - avg) * (d[k] - avg);
    sd += avg * avg;
    nf++;
  }
  free(d);
  *rms = sqrt(s / (double)ns);
  *fluct = sqrt(sf / (double)nf);
  *drift = sqrt(sd / (double)nf);
  *emax = mx;
  eng_sim_free(sim);
  eng_particles_free(&p);
}

int main(void)
{
  check_traps();
  double r1, f1, d1, m1, r2, f2, d2, m2;
  stats(1.0 / 20, NSTEP, 10, &r1, &f1, &d1, &m1);
  stats(1.0 / 40, 2 * NSTEP, 20, &r2, &f2, &d2, &m2);
  printf("# h = t_c/20: rms %.3e, fluctuation %.3e, moving average %.3e, max %.3e\n", r1, f1, d1,
         m1);
  printf("# h = t_c/40: rms %.3e, fluctuation %.3e, moving average %.3e, max %.3e\n", r2, f2, d2,
         m2);
  printf("# ratios: rms %.3f, fluctuation %.3f, moving average %.3f\n", r1 / r2, f1 / f2, d1 / d2);
  check(m1 < 1e-3, "energy error bounded (max %.2e at h = t_c/20)", m1);
  check(f1 / f2 > 3 && f1 / f2 < 5.5, "about 4x smaller at h/2 (fluctuation ratio %.2f)", f1 / f2);
  return check_done();
}
