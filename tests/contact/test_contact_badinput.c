/* Bad input: every checked field, set to a bad value on an otherwise valid
 * scene, must be refused by eng_sim_new with the expected status and a message naming
 * the field; never a silent run. */
#include "tc.h"

static eng_particles P;
static eng_config C;

static void reset(void)
{
  eng_particles_free(&P);
  tc_alloc(&P, 2);
  for (int a = 0; a < 2; a++) {
    P.m[a] = 1;
    P.s[a] = 1;
    P.x[a] = 3.0 * a;
  }
  eng_config_default(&C);
  C.mat.k_n = 1e6;
  C.mat.k_s = 2e5;
  C.h = eng_sim_default_h(&C.mat, &P);
}

static void expect(const char *what, eng_status want, const char *needle)
{
  char err[512] = "";
  eng_sim *sim = NULL;
  eng_status st = eng_sim_new(&sim, &C, &P, err, sizeof err);
  check(st == want && strstr(err, needle) != NULL && sim == NULL, "%s -> %s: \"%s\"", what,
        eng_status_name(st), err);
  eng_sim_free(sim);
  reset();
}

int main(void)
{
  check_traps();
  reset();
  char err[512];
  eng_sim *sim = NULL;
  check(eng_sim_new(&sim, &C, &P, err, sizeof err) == ENG_OK, "the base scene is valid");
  eng_sim_free(sim);
  reset();
  const double nan = strtod("nan", NULL), inf = strtod("inf", NULL);
  P.s[1] = 0;
  expect("zero radius", ENG_ERR_CONFIG, "radius s");
  P.s[1] = -1;
  expect("negative radius", ENG_ERR_CONFIG, "radius s");
  P.m[0] = 0;
  expect("zero mass", ENG_ERR_CONFIG, "mass m");
  P.m[0] = -2;
  expect("negative mass", ENG_ERR_CONFIG, "mass m");
  P.x[1] = nan;
  expect("NaN position", ENG_ERR_CONFIG, "x must be finite");
  P.vz[0] = inf;
  expect("Inf velocity", ENG_ERR_CONFIG, "vz must be finite");
  P.wy[0] = nan;
  expect("NaN spin", ENG_ERR_CONFIG, "wy must be finite");
  P.s[0] = inf;
  expect("Inf radius", ENG_ERR_CONFIG, "s must be finite");
  P.fixed[0] = 7;
  expect("fixed flag", ENG_ERR_CONFIG, "fixed");
  P.id[1] = P.id[0];
  expect("duplicate id", ENG_ERR_CONFIG, "id");
  P.n = 0;
  expect("no particles", ENG_ERR_CONFIG, "n must be >= 1");
  C.mat.k_n = 0;
  expect("zero k_n", ENG_ERR_CONFIG, "k_n");
  C.mat.k_n = -1;
  expect("negative k_n", ENG_ERR_CONFIG, "k_n");
  C.mat.k_n = nan;
  expect("NaN k_n", ENG_ERR_CONFIG, "k_n");
  C.mat.k_s = 0;
  expect("zero k_s", ENG_ERR_CONFIG, "k_s");
  C.mat.eps_n = 0;
  expect("eps_n = 0", ENG_ERR_CONFIG, "eps_n");
  C.mat.eps_n = 1.01;
  expect("eps_n > 1", ENG_ERR_CONFIG, "eps_n");
  C.mat.eps_s = -0.5;
  expect("eps_s < 0", ENG_ERR_CONFIG, "eps_s");
  C.mat.eps_s = nan;
  expect("eps_s NaN", ENG_ERR_CONFIG, "eps_s");
  C.mat.mu_s = -0.1;
  expect("negative mu_s", ENG_ERR_CONFIG, "mu_s");
  C.mat.mu_r = -0.1;
  expect("negative mu_r", ENG_ERR_CONFIG, "mu_r");
  C.mat.mu_t = inf;
  expect("Inf mu_t", ENG_ERR_CONFIG, "mu_t");
  C.mat.beta = -1;
  expect("negative beta", ENG_ERR_CONFIG, "beta");
  C.h = 0;
  expect("zero h", ENG_ERR_CONFIG, "cfg.h");
  C.h = -1e-3;
  expect("negative h", ENG_ERR_CONFIG, "cfg.h");
  C.h = nan;
  expect("NaN h", ENG_ERR_CONFIG, "cfg.h");
  C.g[1] = inf;
  expect("Inf g", ENG_ERR_CONFIG, "cfg.g[1]");
  C.central_pull = -1;
  expect("negative central pull", ENG_ERR_CONFIG, "central_pull");
  C.skin = -0.1;
  expect("negative skin", ENG_ERR_CONFIG, "skin");
  C.sort_every = -3;
  expect("negative sort_every", ENG_ERR_CONFIG, "sort_every");
  C.grav_every = 0;
  expect("grav_every 0", ENG_ERR_CONFIG, "grav_every");
  C.gravity = ENG_GRAVITY_DIRECT;
  C.G = 0;
  expect("G = 0 with gravity", ENG_ERR_CONFIG, "cfg.G");
  C.gravity = ENG_GRAVITY_TREE;
  C.theta = nan;
  expect("NaN theta", ENG_ERR_CONFIG, "theta");
  C.tide = 1;
  C.orbit.gm = 0;
  expect("tide with gm = 0", ENG_ERR_CONFIG, "orbit.gm");
  C.tide = 2;
  expect("tide flag", ENG_ERR_CONFIG, "tide");
  C.t0 = nan;
  expect("NaN t0", ENG_ERR_CONFIG, "t0");
  C.v_max = -1;
  expect("negative v_max", ENG_ERR_CONFIG, "v_max");
  /* h > t_c/10: refused with both numbers in the message */
  double tc = eng_contact_time(&C.mat, &P);
  C.h = tc / 9;
  char want[64];
  snprintf(want, sizeof want, "%.3g s exceeds t_contact/10 = %.3g s", C.h, tc / 10);
  expect("h > t_c/10", ENG_ERR_TIMESTEP, want);
  C.h = tc / 10.5;
  sim = NULL;
  check(eng_sim_new(&sim, &C, &P, err, sizeof err) == ENG_OK, "h = t_c/10.5 accepted");
  eng_sim_free(sim);
  reset();
  check(fabs(eng_sim_default_h(&C.mat, &P) * 30 / eng_contact_time(&C.mat, &P) - 1) < 1e-15,
        "default h = t_c/30");
  /* the guard: runaway overlap stops the run with the step and the ids */
  P.vx[0] = 3000; /* ~k/m: overlap far above 50 % within a few steps */
  sim = tc_new(&C, &P);
  eng_status st = eng_sim_run(sim, 1000, NULL, 0, NULL, err, sizeof err);
  check(st == ENG_ERR_NUMERICAL && strstr(err, "overlap") && strstr(err, "id 0"),
        "runaway overlap -> %s: \"%s\"", eng_status_name(st), err);
  eng_sim_free(sim);
  reset();
  C.v_max = 5;
  P.vx[0] = 10;
  sim = tc_new(&C, &P);
  st = eng_sim_run(sim, 1, NULL, 0, NULL, err, sizeof err);
  check(st == ENG_ERR_NUMERICAL && strstr(err, "v_max") && strstr(err, "id 0"),
        "speed guard -> %s: \"%s\"", eng_status_name(st), err);
  eng_sim_free(sim);
  eng_particles_free(&P);
  return check_done();
}
