/* Bad input: q <= 0, V_inf < 0, e < 0, planet mass or radius <= 0, a start
 * inside periapse (and beyond an ellipse's apoapse), an unknown planet and a zero spin
 * axis are ENG_ERR_CONFIG with a message naming the job field. Also the good paths of
 * the set-up: t = 0 at the start, R(0) at d0 incoming, periapse at t_to_peri, presets,
 * and the spin-axis rotation (exact for +z; maps +z to the requested axis). */
#define _GNU_SOURCE
#include <fenv.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "../common/check.h"

static void expect_bad(const eng_encounter_spec *s, const char *field, const char *what)
{
  eng_encounter enc;
  char err[256] = "";
  eng_status st = eng_encounter_setup(s, &enc, err, sizeof err);
  CHECK(st == ENG_ERR_CONFIG, "%s: refused (status %d)", what, (int)st);
  CHECK(strstr(err, field) != NULL, "%s: the message names %s: \"%s\"", what, field, err);
  printf("# %s -> %s\n", what, err);
}

int main(void)
{
  check_traps();
  const double RE = ENG_EARTH_RADIUS;
  eng_encounter_spec s0, s;
  eng_encounter_spec_default(&s0);
  s0.q = 1.5 * RE;
  s0.v_inf = 5e3;

  s = s0;
  s.q = -1.0;
  expect_bad(&s, "encounter.q", "q = -1");
  s = s0;
  s.q = 0.0;
  expect_bad(&s, "encounter.q", "q = 0");
  s = s0;
  s.q = NAN;
  expect_bad(&s, "encounter.q", "q = NaN");
  s = s0;
  s.v_inf = -1.0;
  expect_bad(&s, "encounter.v_inf", "v_inf = -1");
  s = s0;
  s.use_e = 1;
  s.e = -0.1;
  expect_bad(&s, "encounter.e", "e = -0.1");
  s = s0;
  s.planet.mass = 0.0;
  expect_bad(&s, "planet.mass", "mass = 0");
  s = s0;
  s.planet.mass = -5.0;
  expect_bad(&s, "planet.mass", "mass < 0");
  s = s0;
  s.planet.radius = 0.0;
  expect_bad(&s, "planet.radius", "radius = 0");
  s = s0;
  s.start_distance = 1.0 * RE;
  expect_bad(&s, "encounter.start_distance", "start inside periapse");
  s = s0;
  s.start_distance = 1.5 * RE;
  expect_bad(&s, "encounter.start_distance", "start at periapse");
  s = s0;
  s.start_factor = 0.5;
  expect_bad(&s, "start_factor", "factor*d_limit < q");
  s = s0;
  s.d_limit = -1.0;
  expect_bad(&s, "encounter.d_limit", "d_limit < 0");
  s = s0;
  s.use_e = 1;
  s.e = 0.5; /* apoapse 4.5 R_E < 25 R_E */
  expect_bad(&s, "start_factor", "start beyond the ellipse's apoapse");

  eng_orbit o;
  char err[256] = "";
  CHECK(eng_orbit_from_vinf(&o, 1e14, -1.0, 0.0, 0.0, err, sizeof err) == ENG_ERR_CONFIG &&
            strstr(err, "encounter.q: must be > 0, got -1"),
        "from_vinf q=-1: \"%s\"", err);
  CHECK(eng_orbit_from_e(&o, 0.0, 1.0, 0.5, 0.0, err, sizeof err) == ENG_ERR_CONFIG &&
            strstr(err, "planet.gm"),
        "from_e gm=0: \"%s\"", err);
  eng_orbit_from_vinf(&o, 1e14, 1e7, 0.0, 0.0, err, sizeof err);
  double dt;
  CHECK(eng_orbit_time_to_peri(&o, 0.5e7, &dt, err, sizeof err) == ENG_ERR_CONFIG &&
            strstr(err, "r0"),
        "time_to_peri inside q: \"%s\"", err);
  eng_orbit bo = {1e14, 1e7, -1.0, 0.0};
  CHECK(eng_orbit_check(&bo, err, sizeof err) == ENG_ERR_CONFIG &&
            strstr(err, "orbit.e: must be >= 0, got -1"),
        "orbit_check e=-1: \"%s\"", err);
  bo.e = 0.5;
  bo.t_peri = INFINITY;
  CHECK(eng_orbit_check(&bo, err, sizeof err) == ENG_ERR_CONFIG && strstr(err, "orbit.t_peri"),
        "orbit_check t_peri=inf: \"%s\"", err);
  eng_planet pl;
  CHECK(eng_planet_preset("mars", &pl, err, sizeof err) == ENG_ERR_CONFIG &&
            strstr(err, "planet.name"),
        "preset mars: \"%s\"", err);
  CHECK(eng_planet_preset("jupiter", &pl, err, sizeof err) == ENG_OK && pl.mass == 1.898e27 &&
            pl.radius == 7.1492e7,
        "jupiter preset");
  printf("# GM used: earth %.6e, jupiter %.6e m^3/s^2 (G = %.5e)\n", ENG_G * ENG_EARTH_MASS,
         ENG_G * ENG_JUPITER_MASS, ENG_G);

  /* good path: start at 25 R_E at t = 0, incoming; periapse at t_to_peri */
  eng_encounter enc;
  CHECK(eng_encounter_setup(&s0, &enc, err, sizeof err) == ENG_OK, "setup: %s", err);
  double r0 = sqrt(enc.R0[0] * enc.R0[0] + enc.R0[1] * enc.R0[1] + enc.R0[2] * enc.R0[2]);
  CHECK(enc.t0 == 0.0 && fabs(r0 - 25.0 * RE) <= 1e-12 * r0 &&
            enc.R0[0] * enc.V0[0] + enc.R0[1] * enc.V0[1] < 0.0 && enc.R0[1] < 0.0,
        "start state: r0 = %.15g (want %.15g), incoming", r0, 25.0 * RE);
  double P[3];
  eng_orbit_state(&enc.orbit, enc.t_to_peri, P, NULL);
  CHECK(fabs(P[0] - s0.q) <= 1e-12 * s0.q && fabs(P[1]) <= 1e-12 * s0.q,
        "at periapse at t_to_peri");
  /* SL9: Jupiter, e = 0.997, q = 1.33 R_J */
  s = s0;
  s.planet = pl;
  s.q = 1.33 * pl.radius;
  s.use_e = 1;
  s.e = 0.997;
  s.d_limit = 2.5 * pl.radius;
  CHECK(eng_encounter_setup(&s, &enc, err, sizeof err) == ENG_OK, "SL9 setup: %s", err);

  /* spin orientation: a rigid rotation w = w0 z, r = (1, 0, 0), v = w x r = (0, w0, 0);
   * after orienting to axis u: w parallel to u, |v| unchanged, v = w x r still. */
  eng_particles p;
  double x[2] = {1, -1}, y[2] = {0, 0}, z[2] = {0, 0}, vx[2] = {0, 0}, vy[2] = {1, -1},
         vz[2] = {0, 0}, wx[2] = {0, 0}, wy[2] = {0, 0}, wz[2] = {1, 1}, m[2] = {1, 1};
  memset(&p, 0, sizeof p);
  p.n = 2;
  p.x = x;
  p.y = y;
  p.z = z;
  p.vx = vx;
  p.vy = vy;
  p.vz = vz;
  p.wx = wx;
  p.wy = wy;
  p.wz = wz;
  p.m = m;
  const double axes[3][3] = {{1, 2, 2}, {0, 0, -3}, {0, 0, 1}};
  for (int k = 0; k < 3; k++) {
    CHECK(eng_particles_orient_spin(&p, axes[k], err, sizeof err) == ENG_OK, "%s", err);
    double n = sqrt(axes[k][0] * axes[k][0] + axes[k][1] * axes[k][1] + axes[k][2] * axes[k][2]);
    double cw[3] = {wy[0] * z[0] - wz[0] * y[0], wz[0] * x[0] - wx[0] * z[0],
                    wx[0] * y[0] - wy[0] * x[0]}; /* w x r */
    CHECK(fabs(wx[0] - axes[k][0] / n) < 1e-15 && fabs(wy[0] - axes[k][1] / n) < 1e-15 &&
              fabs(wz[0] - axes[k][2] / n) < 1e-15,
          "axis %d: the spin is along the axis", k);
    CHECK(fabs(cw[0] - vx[0]) < 1e-15 && fabs(cw[1] - vy[0]) < 1e-15 && fabs(cw[2] - vz[0]) < 1e-15,
          "axis %d: v = w x r after the rotation", k);
    /* back to +z for the next case */
    double zp[3] = {0, 0, 1};
    eng_particles_orient_spin(&p, zp, err, sizeof err);
    x[0] = 1;
    y[0] = 0;
    z[0] = 0;
    x[1] = -1;
    y[1] = 0;
    z[1] = 0;
    vx[0] = 0;
    vy[0] = 1;
    vz[0] = 0;
    vx[1] = 0;
    vy[1] = -1;
    vz[1] = 0;
    wx[0] = wx[1] = 0;
    wy[0] = wy[1] = 0;
    wz[0] = wz[1] = 1;
  }
  const double zero[3] = {0, 0, 0};
  CHECK(eng_particles_orient_spin(&p, zero, err, sizeof err) == ENG_ERR_CONFIG &&
            strstr(err, "body.spin_axis"),
        "zero axis: \"%s\"", err);
  return check_done();
}
