/* The integrator's numerical guard (engine/integrate.c, owned by the contact engine;
 * tested here with the skips): a NaN, an overlap above 50 % of a radius and a particle
 * faster than cfg.v_max each stop eng_sim_run with ENG_ERR_NUMERICAL and a message that
 * names the step, the particle(s) and the probable cause.
 * Two unit spheres (m = 1 kg, s = 1 m):
 * - NaN injected into one velocity between runs: the next step's state is not finite,
 *   so the first step stops, naming "step 1" and that particle's id.
 * - Overlap: spheres placed with centres 0.8 m apart (overlap 1.2 radii, at rest): the first step's
 *   contact evaluation sees overlap 1.2 > 0.5. Dynamic: head-on at v_rel = 60 m/s with
 *   k_N = 1e3 N/m: undamped, the peak overlap would be v_rel sqrt(mu/k_N) = 1.34 radii;
 *   with eps_n = 0.55 the damping ratio is zeta = -ln(eps)/sqrt(pi^2 + ln^2 eps) = 0.187
 *   and the peak is at least exp(-zeta pi/2) ~ 0.75 of that, ~1.0 > 0.5: the guard must
 *   stop the run during the collision (before t_c = pi sqrt(mu/k)/sqrt(1 - zeta^2)).
 * - Runaway: v_max = 100 m/s and one isolated sphere at 150 m/s: step 1, its id, the
 *   bound in the message.
 * - Negative control: the same pair colliding at 1 m/s under v_max = 100 m/s runs clean. */
#include "st.h"

static eng_sim *pair(double gap, double v, double k_n, double v_max, eng_config *cfg)
{
  eng_particles p;
  st_alloc(&p, 2);
  p.x[0] = -1 - gap / 2;
  p.x[1] = 1 + gap / 2;
  p.vx[0] = v / 2;
  p.vx[1] = -v / 2;
  eng_config_default(cfg);
  cfg->mat.k_n = k_n;
  cfg->mat.k_s = 2.0 / 7.0 * k_n;
  cfg->v_max = v_max;
  cfg->h = eng_contact_time(&cfg->mat, &p) / 30;
  eng_sim *sim = st_new(cfg, &p);
  eng_particles_free(&p);
  return sim;
}

int main(void)
{
  check_traps();
  char err[512];
  eng_config cfg;
  /* NaN injection */
  {
    eng_sim *sim = pair(0.5, 0, 3.9e9, 0, &cfg);
    eng_particles *p = eng_sim_particles_mut(sim);
    size_t i = st_find(p, 1);
    fedisableexcept(FE_INVALID);
    p->vx[i] = NAN;
    err[0] = 0;
    eng_status st = eng_sim_run(sim, 10, NULL, 0, NULL, err, sizeof err);
    check_traps();
    check(st == ENG_ERR_NUMERICAL && strstr(err, "step 1") && strstr(err, "id 1") &&
              strstr(err, "non-finite") && strstr(err, "probable cause"),
          "NaN velocity: %s: %s", eng_status_name(st), err);
    eng_sim_free(sim);
  }
  /* static overlap above 50 % */
  {
    eng_sim *sim =
        pair(-1.2, 0, 3.9e9, 0, &cfg); /* centres 0.8 m apart: overlap 1.2 m = 1.2 radii */
    eng_status st = eng_sim_run(sim, 10, NULL, 0, NULL, err, sizeof err);
    check(st == ENG_ERR_NUMERICAL && strstr(err, "step 1") && strstr(err, "id 0") &&
              strstr(err, "id 1") && strstr(err, "50 %"),
          "placed overlap: %s: %s", eng_status_name(st), err);
    eng_sim_free(sim);
  }
  /* dynamic overlap above 50 % */
  {
    eng_sim *sim = pair(0.01, 60, 1e3, 0, &cfg);
    double tc = eng_contact_time(&cfg.mat, eng_sim_particles(sim));
    long n = (long)(0.01 / 60 / cfg.h) + (long)(tc / cfg.h) + 2;
    eng_status st = eng_sim_run(sim, n, NULL, 0, NULL, err, sizeof err);
    long at = eng_sim_step_count(sim);
    check(st == ENG_ERR_NUMERICAL && strstr(err, "50 %") && strstr(err, "id 0") && at < n,
          "head-on at 60 m/s, k_N = 1e3: %s at step %ld of %ld: %s", eng_status_name(st), at, n,
          err);
    eng_sim_free(sim);
  }
  /* runaway particle */
  {
    eng_particles p;
    st_alloc(&p, 2);
    p.x[1] = 10;
    p.vx[1] = 150;
    eng_config_default(&cfg);
    cfg.v_max = 100;
    cfg.h = eng_contact_time(&cfg.mat, &p) / 30;
    eng_sim *sim = st_new(&cfg, &p);
    eng_status st = eng_sim_run(sim, 10, NULL, 0, NULL, err, sizeof err);
    check(st == ENG_ERR_NUMERICAL && strstr(err, "step 1") && strstr(err, "id 1") &&
              strstr(err, "v_max"),
          "runaway at 150 m/s over v_max = 100: %s: %s", eng_status_name(st), err);
    eng_sim_free(sim);
    eng_particles_free(&p);
  }
  /* negative control */
  {
    eng_sim *sim = pair(0.001, 1, 3.9e9, 100, &cfg);
    double tc = eng_contact_time(&cfg.mat, eng_sim_particles(sim));
    long n = (long)(0.001 / cfg.h) + 3 * (long)(tc / cfg.h);
    eng_status st = eng_sim_run(sim, n, NULL, 0, NULL, err, sizeof err);
    check(st == ENG_OK, "gentle collision at 1 m/s runs clean: %s %s", eng_status_name(st),
          st ? err : "");
    eng_sim_free(sim);
  }
  return check_done();
}
