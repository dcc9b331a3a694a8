/* Bad input to the gravity code: every rejection names the field (theta <= 0
 * or > 1.5, G <= 0, NaN) and nothing is evaluated. Traps are on, so the checks must
 * also classify NaN without raising FE_INVALID. */
#include "../common/check.h"

static eng_config cfg_tree(void)
{
  eng_config c;
  memset(&c, 0, sizeof c);
  c.gravity = ENG_GRAVITY_TREE;
  c.G = ENG_G;
  c.theta = 0.5;
  c.grav_every = 1;
  return c;
}

static void expect_cfg(eng_config c, const char *field, const char *what)
{
  char err[256] = "";
  eng_slow *s = (eng_slow *)&s;
  eng_status st = eng_slow_new(&s, &c, 10, err, sizeof err);
  CHECK(st == ENG_ERR_CONFIG && s == NULL && strstr(err, field) != NULL,
        "%s rejected, message names '%s': %s", what, field, err);
}

int main(void)
{
  check_traps();
  eng_config c = cfg_tree();
  const double thetas[] = {0.0, -0.5, 1.6, NAN, INFINITY};
  const char *tn[] = {"theta = 0", "theta = -0.5", "theta = 1.6", "theta = NaN", "theta = inf"};
  for (int k = 0; k < 5; k++) {
    c = cfg_tree();
    c.theta = thetas[k];
    expect_cfg(c, "theta", tn[k]);
  }
  const double gs[] = {0.0, -1.0, NAN, INFINITY};
  const char *gn[] = {"G = 0", "G = -1", "G = NaN", "G = inf"};
  for (int k = 0; k < 4; k++) {
    c = cfg_tree();
    c.G = gs[k];
    expect_cfg(c, "G", gn[k]);
  }
  c = cfg_tree();
  c.gravity = ENG_GRAVITY_DIRECT;
  c.G = NAN;
  expect_cfg(c, "G", "direct, G = NaN");
  c = cfg_tree();
  c.gravity = (eng_gravity_kind)7;
  expect_cfg(c, "gravity", "gravity kind 7");

  char err[256];
  c = cfg_tree();
  CHECK(eng_gravity_check(&c, err, sizeof err) == ENG_OK, "theta 0.5, G = ENG_G accepted");
  c.theta = 1.5;
  CHECK(eng_gravity_check(&c, err, sizeof err) == ENG_OK, "theta = 1.5 (the limit) accepted");
  c.gravity = ENG_GRAVITY_OFF;
  c.G = NAN;
  c.theta = NAN;
  CHECK(eng_gravity_check(&c, err, sizeof err) == ENG_OK, "gravity off ignores G and theta");

  eng_particles p;
  check_uniform_ball(&p, 50, 100.0, 1e9, 1.0, 3);
  double ax[50], ay[50], az[50], w;
  eng_tree *t;
  eng_tree_new(&t, err, sizeof err);
  eng_tree_build(t, &p, err, sizeof err);
  eng_status st = eng_tree_accel(t, &p, ENG_G, NAN, ax, ay, az, &w, err, sizeof err);
  CHECK(st == ENG_ERR_CONFIG && strstr(err, "theta"), "tree accel, theta NaN: %s", err);
  st = eng_tree_accel(t, &p, -1.0, 0.5, ax, ay, az, &w, err, sizeof err);
  CHECK(st == ENG_ERR_CONFIG && strstr(err, "G"), "tree accel, G < 0: %s", err);
  st = eng_gravity_direct(&p, 0.0, ax, ay, az, &w, err, sizeof err);
  CHECK(st == ENG_ERR_CONFIG && strstr(err, "G"), "direct, G = 0: %s", err);

  struct {
    double *arr;
    double v;
    const char *name;
  } bad[] = {
      {p.x, NAN, "x"}, {p.z, INFINITY, "z"}, {p.m, -1.0, "m"}, {p.s, 0.0, "s"}, {p.s, NAN, "s"}};
  for (int k = 0; k < 5; k++) {
    double keep = bad[k].arr[7];
    bad[k].arr[7] = bad[k].v;
    st = eng_gravity_direct(&p, ENG_G, ax, ay, az, &w, err, sizeof err);
    int okd = st == ENG_ERR_NUMERICAL && strstr(err, "particle 7") && strstr(err, bad[k].name);
    st = eng_tree_build(t, &p, err, sizeof err);
    int okt = st == ENG_ERR_NUMERICAL && strstr(err, "particle 7") && strstr(err, bad[k].name);
    CHECK(okd && okt, "particle 7 %s = %g rejected by direct and tree: %s", bad[k].name, bad[k].v,
          err);
    bad[k].arr[7] = keep;
  }
  eng_tree_free(t);
  check_particles_free(&p);
  return check_done();
}
