/* The slow-force module (eng_slow_*): what it evaluates and when it rebuilds.
 *
 * Expected, from the contract in eng_gravity.h:
 * - the first call builds; a call on unchanged particles refits and, the refitted
 *   tree being the same tree, gives bit-identical accelerations and potential;
 * - eng_slow_invalidate() makes the next call build;
 * - a refit whose walk costs W > W0 adds (W - W0)/W0 to the excess; after the
 *   particles are scrambled by ~3 radii the bench measures W/W0 ~ 3, an excess ~2,
 *   more than any sensible rebuild cost (< 1 walk), so the call after must rebuild;
 * - reproducibility: a run invalidated at state 6 and a fresh object started at state
 *   6 see the same states afterwards and must give bit-identical results and the same
 *   build/refit sequence (the policy depends only on states since the last build);
 * - DIRECT is eng_gravity_direct bit for bit; OFF with the tide is eng_tide_accel
 *   added to zero, bit for bit; OFF alone is zero with zero potential. */
#include "../common/check.h"

#define N 3000

static double ax[N], ay[N], az[N], bx[N], by[N], bz[N];

static int same(size_t n)
{
  return memcmp(ax, bx, n * sizeof *ax) == 0 && memcmp(ay, by, n * sizeof *ay) == 0 &&
         memcmp(az, bz, n * sizeof *az) == 0;
}

static eng_config cfg_of(eng_gravity_kind kind)
{
  eng_config c;
  memset(&c, 0, sizeof c);
  c.gravity = kind;
  c.G = ENG_G;
  c.theta = 0.5;
  c.grav_every = 1;
  return c;
}

/* State k of a deterministic drift: slow for most steps, a scramble at k = 9. */
static void state(eng_particles *p, const eng_particles *p0, int k)
{
  for (size_t i = 0; i < p->n; i++) {
    double ph = 0.37 * (double)i;
    double d = k < 9 ? 0.02 * k : 3.0;
    p->x[i] = p0->x[i] + d * p0->s[i] * sin(ph);
    p->y[i] = p0->y[i] + d * p0->s[i] * cos(1.3 * ph);
    p->z[i] = p0->z[i] + d * p0->s[i] * sin(0.7 * ph + 1.0);
  }
}

int main(void)
{
  check_traps();
  char err[256];
  eng_particles p0, p;
  check_uniform_ball(&p0, N, 1000.0, 1e13, 30.0, 5);
  check_uniform_ball(&p, N, 1000.0, 1e13, 30.0, 5);
  eng_config c = cfg_of(ENG_GRAVITY_TREE);
  eng_slow *s;
  eng_status st = eng_slow_new(&s, &c, N, err, sizeof err);
  CHECK(st == ENG_OK, "slow forces created (%s)", st == ENG_OK ? "ok" : err);
  eng_slow_stats ss;

  eng_slow_accel(s, &p, 0.0, ax, ay, az, err, sizeof err);
  double w1 = eng_slow_potential(s);
  eng_slow_get_stats(s, &ss);
  CHECK(ss.builds == 1 && ss.refits == 0, "first call builds");
  eng_slow_accel(s, &p, 0.0, bx, by, bz, err, sizeof err);
  eng_slow_get_stats(s, &ss);
  CHECK(ss.builds == 1 && ss.refits == 1 && same(N) && eng_slow_potential(s) == w1,
        "unchanged particles: refit, bit-identical result");
  CHECK(w1 < 0.0, "potential energy negative (%.3e J)", w1);
  eng_slow_invalidate(s);
  eng_slow_accel(s, &p, 0.0, bx, by, bz, err, sizeof err);
  eng_slow_get_stats(s, &ss);
  CHECK(ss.builds == 2 && same(N), "invalidate: the next call builds (same tree, same result)");

  /* scramble: excess ~2 walks after one refit -> the call after rebuilds */
  state(&p, &p0, 9);
  eng_slow_accel(s, &p, 0.0, ax, ay, az, err, sizeof err);
  eng_slow_get_stats(s, &ss);
  long b0 = ss.builds;
  CHECK(ss.refits == 2, "scrambled particles: refitted first (policy acts after a walk)");
  eng_slow_accel(s, &p, 0.0, ax, ay, az, err, sizeof err);
  eng_slow_get_stats(s, &ss);
  CHECK(ss.builds == b0 + 1, "after a costly refit the next call rebuilds (builds %ld -> %ld)", b0,
        ss.builds);
  eng_slow_free(s);

  /* reproducibility across an invalidation */
  eng_slow *s1, *s2;
  eng_slow_new(&s1, &c, N, err, sizeof err);
  eng_slow_new(&s2, &c, N, err, sizeof err);
  int ident = 1, same_seq = 1;
  long last1 = 0, last2 = 0;
  for (int k = 0; k < 12; k++) {
    state(&p, &p0, k < 9 ? k : 9);
    if (k == 6) eng_slow_invalidate(s1);
    eng_slow_accel(s1, &p, 0.0, ax, ay, az, err, sizeof err);
    eng_slow_get_stats(s1, &ss);
    int built1 = ss.builds != last1;
    last1 = ss.builds;
    if (k >= 6) {
      eng_slow_accel(s2, &p, 0.0, bx, by, bz, err, sizeof err);
      eng_slow_get_stats(s2, &ss);
      same_seq &= built1 == (ss.builds != last2);
      last2 = ss.builds;
      ident &= same(N) && eng_slow_potential(s1) == eng_slow_potential(s2);
    }
  }
  eng_slow_get_stats(s1, &ss);
  CHECK(ident, "restored at state 6: bit-identical accelerations and potential");
  CHECK(same_seq, "restored at state 6: the same build/refit sequence");
  eng_slow_stats s2s;
  eng_slow_get_stats(s2, &s2s);
  printf("# run 1: %ld builds, %ld refits; run 2 (from state 6): %ld builds, %ld refits\n",
         ss.builds, ss.refits, s2s.builds, s2s.refits);
  eng_slow_free(s1);
  eng_slow_free(s2);

  /* DIRECT and OFF(+tide) */
  c = cfg_of(ENG_GRAVITY_DIRECT);
  eng_slow_new(&s, &c, N, err, sizeof err);
  eng_slow_accel(s, &p, 0.0, ax, ay, az, err, sizeof err);
  double wd;
  eng_gravity_direct(&p, ENG_G, bx, by, bz, &wd, err, sizeof err);
  CHECK(same(N) && eng_slow_potential(s) == wd, "DIRECT is eng_gravity_direct bit for bit");
  eng_slow_free(s);

  c = cfg_of(ENG_GRAVITY_OFF);
  c.tide = 1;
  c.orbit.gm = 3.986e14;
  c.orbit.q = 1.1 * 6.378e6;
  c.orbit.e = 1.5;
  c.orbit.t_peri = 0.0;
  st = eng_slow_new(&s, &c, N, err, sizeof err);
  CHECK(st == ENG_OK, "tide-only slow forces created (%s)", st == ENG_OK ? "ok" : err);
  eng_slow_accel(s, &p, -3600.0, ax, ay, az, err, sizeof err);
  memset(bx, 0, sizeof bx);
  memset(by, 0, sizeof by);
  memset(bz, 0, sizeof bz);
  eng_tide_accel(&c.orbit, -3600.0, &p, bx, by, bz);
  CHECK(same(N) && eng_slow_potential(s) == 0.0, "OFF + tide is the tide alone, bit for bit");
  eng_slow_free(s);
  c.tide = 1;
  c.orbit.q = -1.0;
  st = eng_slow_new(&s, &c, N, err, sizeof err);
  CHECK(st == ENG_ERR_CONFIG && strstr(err, "orbit"), "bad orbit with the tide on: %s", err);

  c = cfg_of(ENG_GRAVITY_OFF);
  eng_slow_new(&s, &c, N, err, sizeof err);
  for (size_t i = 0; i < N; i++) ax[i] = 1.0;
  eng_slow_accel(s, &p, 0.0, ax, ay, az, err, sizeof err);
  int zero = 1;
  for (size_t i = 0; i < N; i++) zero &= ax[i] == 0.0 && ay[i] == 0.0 && az[i] == 0.0;
  CHECK(zero && eng_slow_potential(s) == 0.0, "OFF: zero accelerations and potential");
  eng_slow_free(s);
  check_particles_free(&p0);
  check_particles_free(&p);
  return check_done();
}
